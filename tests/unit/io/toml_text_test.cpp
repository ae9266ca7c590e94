// The workarounds for toml++ 3.3's undefined behaviour (src/io/toml_text.cpp), found by fuzzing:
// through the scene and sweep readers, as a user meets them. Under scripts/sanitize.sh (toml++
// instrumented) each test aborts if the workaround is gone.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "thicken/core/error.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/io/sweep_file.hpp"

namespace thicken {
namespace {

namespace fs = std::filesystem;

std::string scene_error(const std::string& text) {
  try {
    parse_scene(text, "test.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// Found by fuzz/scene_file_fuzzer: toml++ 3.3's whitespace test reached TOML_UNREACHABLE on a
// character such as U+00E9 where a key or value may start, in a quoted key, or after a line-ending
// backslash in a multi-line string (toml++ issues #190, #295).
TEST(TomlText, CharactersToml33MishandlesAreASyntaxErrorAtTheirLineAndColumn) {
  EXPECT_NE(scene_error("\xC3\xA9 = 1\n")
                .find("test.toml, line 1, column 1: TOML syntax error: "
                      "the character U+00E9 is not supported"),
            std::string::npos)
      << scene_error("\xC3\xA9 = 1\n");
  const std::string quoted_key = "[run]\n\"\xCF\x86\" = 1\n";
  EXPECT_NE(
      scene_error(quoted_key).find("line 2, column 2: TOML syntax error: the character U+03C6"),
      std::string::npos)
      << scene_error(quoted_key);
  const std::string multiline = "s = \"\"\"\\\n\xC2\xA7\"\"\"\n";
  EXPECT_NE(
      scene_error(multiline).find("line 2, column 1: TOML syntax error: the character U+00A7"),
      std::string::npos)
      << scene_error(multiline);
}

TEST(TomlText, CommentsMayHoldAnyCharacter) {
  const std::string text = "# \xCF\x86 = 0.53, \xCF\x83 / \xCF\x83\xE2\x82\x80 \xE3\x80\x82 #\n" +
                           std::string(default_scene_text());
  EXPECT_EQ(to_json(parse_scene(text, "test.toml")),
            to_json(parse_scene(default_scene_text(), "test.toml")));
}

class TomlTextSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("thicken_toml_text_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "base.toml")
        << default_scene_text() << "contact_strains = [0.001, 0.05]\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  SweepPlan plan(const std::string& text) const { return parse_sweep(text, dir_ / "sweep.toml"); }

  fs::path dir_;
};

// Found by fuzz/sweep_file_fuzzer: toml++ 3.3's formatter converted log10 of a number below 0.1
// in an array (here contact_strains) to size_t, undefined for a negative value. Run scenes are
// now written by write_toml: the array comes back as written, and floats stay floats.
TEST_F(TomlTextSweep, RunScenesKeepArraysOfSmallNumbersAndFloats) {
  const SweepPlan p = plan("base = \"base.toml\"\n[vary]\nxi = [0.2]\n");
  ASSERT_EQ(p.runs.size(), 1u);
  const std::string& text = p.runs[0].scene_text;
  EXPECT_NE(text.find("contact_strains = [0.001, 0.05]"), std::string::npos) << text;
  EXPECT_NE(text.find("strain = 1.0"), std::string::npos) << text;
  EXPECT_NE(text.find("[terms.stokes_drag]"), std::string::npos) << text;
  const RunSetup run = parse_scene(text, "run.toml");
  EXPECT_EQ(run.output.contact_strains, (std::vector<double>{0.001, 0.05}));
  const RunSetup base = read_scene_file(dir_ / "base.toml");
  EXPECT_EQ(to_json(run)["run"], to_json(base)["run"]);
  EXPECT_EQ(to_json(run)["particles"]["small_fraction"], 0.2);
}

// The same formatter printed an array or table in an error message.
TEST_F(TomlTextSweep, ErrorsQuoteArraysAndTablesAsWritten) {
  try {
    plan("base = \"base.toml\"\njobs = [0.01, nan]\n[vary]\nxi = [0.2]\n");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("jobs = [0.01, nan] is not allowed"), std::string::npos)
        << e.what();
  }
  try {
    plan("base = \"base.toml\"\n[vary]\nxi = [0.2]\n[control]\nshear = [0.05]\n");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("control = { shear = [0.05] } is not allowed"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace thicken
