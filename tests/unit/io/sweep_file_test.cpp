#include "thicken/io/sweep_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "thicken/core/error.hpp"
#include "thicken/io/scene_file.hpp"

namespace thicken {
namespace {

namespace fs = std::filesystem;

class SweepFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("thicken_sweep_file_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "scene.toml") << default_scene_text();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of the InputError text gives, or "(accepted)".
  std::string error(const std::string& text) const {
    try {
      parse_sweep("base = \"scene.toml\"\n" + text, dir_ / "sweep.toml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  }

  fs::path dir_;
};

TEST_F(SweepFile, ProductOfTheListsTheLastFastest) {
  const SweepPlan plan = parse_sweep(
      "base = \"scene.toml\"\n[vary]\nxi = [0, 1]\nshear_rate = [0.5, 2]\n", dir_ / "sweep.toml");
  ASSERT_EQ(plan.runs.size(), 4u);
  EXPECT_EQ(plan.runs[0].name, "rate0.5_xi0");
  EXPECT_EQ(plan.runs[1].name, "rate0.5_xi1");
  EXPECT_EQ(plan.runs[3].name, "rate2_xi1");
  EXPECT_EQ(plan.directory, dir_ / "sweep");
}

TEST_F(SweepFile, RelativeStartAndRadiiFilesOfTheBaseAreMadeAbsolute) {
  // Run scenes are written into the sweep's scenes/ directory: paths relative to the base would
  // point there.
  std::ofstream(dir_ / "radii.txt") << "1\n1.2\n0.8\n";
  std::ofstream(dir_ / "radii_scene.toml")
      << "[particles]\nvolume_fraction = 0.1\nradii_file = \"radii.txt\"\n[control]\n"
         "mode = \"rate\"\nshear_rate = 1\n[terms.stokes_drag]\n[run]\nstrain = 1\n";
  const SweepPlan plan = parse_sweep("base = \"radii_scene.toml\"\n[vary]\nshear_rate = [1, 2]\n",
                                     dir_ / "sweep.toml");
  ASSERT_EQ(plan.runs.size(), 2u);
  const std::string absolute = (dir_ / "radii.txt").lexically_normal().string();
  EXPECT_NE(plan.runs[0].scene_text.find("radii_file = \"" + absolute + "\""), std::string::npos)
      << plan.runs[0].scene_text;
  // And the scene as the run reads it, from the scenes/ directory, finds the file.
  const RunSetup run = parse_scene(plan.runs[1].scene_text, "run.toml", dir_ / "sweep" / "scenes");
  EXPECT_EQ(std::get<GeneratedParticles>(run.scene.particles).radii,
            (std::vector<double>{1, 1.2, 0.8}));
}

// Found by review while writing the fuzz target (then replayed through it): an empty key under
// [vary] split into no parts, and setting it took back() of an empty vector.
TEST_F(SweepFile, KeysWithAnEmptyPartAreRefused) {
  for (const std::string key : {"\"\"", "\"run.\"", "\".strain\"", "\"run..strain\""}) {
    const std::string message = error("[vary]\n" + key + " = [1]\n");
    EXPECT_NE(message.find("sweep.toml: vary."), std::string::npos) << message;
    EXPECT_NE(message.find("= [1] is not allowed: a scene key or an alias, each part non-empty"),
              std::string::npos)
        << message;
  }
}

// Found by review while writing the fuzz target: a few short lists asked for any number of runs,
// each validated and held in memory (10^4 took 6 s under ASan, and the name check was quadratic).
TEST_F(SweepFile, MoreThanTenThousandRunsAreRefusedBeforeAnyIsMade) {
  const std::string ten = "[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]";
  const std::string message = error("[vary]\nseed = " + ten + "\n\"particles.count\" = " + ten +
                                    "\n\"integrator.max_steps\" = " + ten +
                                    "\n\"integrator.max_step\" = [1, 2, 3, 4, 5]\n" +
                                    "\"neighbours.skin\" = [0.1, 0.2, 0.3]\n");
  EXPECT_NE(message.find("sweep.toml: vary = more than 10000 runs is not allowed: at most 10000 "
                         "runs in one sweep file"),
            std::string::npos)
      << message;
}

// A composition started from its own configuration: each [[vary]] table may name its own base
// scene and a label for its runs' names; the sweep's base is then needed only by tables without.
TEST_F(SweepFile, AVaryTableMayNameItsOwnBaseAndLabel) {
  std::string other(default_scene_text());
  const auto at = other.find("count = 300");
  ASSERT_NE(at, std::string::npos);
  other.replace(at, 11, "count = 200");
  std::ofstream(dir_ / "other.toml") << other;
  const SweepPlan plan = parse_sweep(
      "[[vary]]\nbase = \"scene.toml\"\nname = \"a\"\nshear_stress = [1, 2]\n"
      "[[vary]]\nbase = \"other.toml\"\nname = \"b\"\nshear_stress = [1]\n",
      dir_ / "sweep.toml");
  ASSERT_EQ(plan.runs.size(), 3u);
  EXPECT_EQ(plan.runs[0].name, "a_stress1");
  EXPECT_EQ(plan.runs[1].name, "a_stress2");
  EXPECT_EQ(plan.runs[2].name, "b_stress1");
  EXPECT_NE(plan.runs[0].scene_text.find("count = 300"), std::string::npos);
  EXPECT_NE(plan.runs[2].scene_text.find("count = 200"), std::string::npos);
  // With the sweep's base, a table without its own uses it.
  const SweepPlan mixed = parse_sweep(
      "base = \"other.toml\"\n[[vary]]\nshear_stress = [1]\n"
      "[[vary]]\nbase = \"scene.toml\"\nname = \"a\"\nshear_stress = [1]\n",
      dir_ / "sweep.toml");
  ASSERT_EQ(mixed.runs.size(), 2u);
  EXPECT_NE(mixed.runs[0].scene_text.find("count = 200"), std::string::npos);
  EXPECT_EQ(mixed.runs[1].name, "a_stress1");
}

TEST_F(SweepFile, AVaryTablesBaseAndLabelAreChecked) {
  auto refused = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  auto parse = [this](const std::string& text) {
    try {
      parse_sweep(text, dir_ / "sweep.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_TRUE(refused(parse("[[vary]]\nshear_stress = [1]\n"),
                      "sweep.toml: base = (missing) is not allowed"));
  EXPECT_TRUE(refused(parse("[[vary]]\nbase = \"scene.toml\"\nshear_stress = [1]\n"
                            "[[vary]]\nseed = [2]\n"),
                      "unless every [[vary]] table names its own base"));
  EXPECT_TRUE(refused(parse("[[vary]]\nbase = 3\nshear_stress = [1]\n"),
                      "sweep.toml: vary.base = 3 is not allowed"));
  EXPECT_TRUE(refused(parse("[[vary]]\nbase = \"none.toml\"\nshear_stress = [1]\n"), "none.toml"));
  EXPECT_TRUE(refused(error("[[vary]]\nname = \"a/b\"\nshear_stress = [1]\n"),
                      "sweep.toml: vary.name = \"a/b\" is not allowed: a label"));
  // Two tables whose runs share a name are refused, as before.
  EXPECT_TRUE(refused(error("[[vary]]\nname = \"a\"\nshear_stress = [1]\n"
                            "[[vary]]\nname = \"a\"\nshear_stress = [1]\n"),
                      "a_stress1 is not allowed: each run once"));
  // So is a value repeated in one list, which the message names.
  EXPECT_TRUE(refused(error("[vary]\nshear_stress = [1, 1]\n"), "a value repeated in one list"));
}

}  // namespace
}  // namespace thicken
