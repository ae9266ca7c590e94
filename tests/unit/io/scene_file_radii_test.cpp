// The [particles] keys of radii that are not bidisperse: polydispersity, radii, radii_file and
// size_class_edges, and what each refuses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

#include "support/cli_runner.hpp"
#include "thicken/core/error.hpp"
#include "thicken/io/scene_file.hpp"

namespace thicken {
namespace {

std::string scene_with(const std::string& particles) {
  return "[particles]\nvolume_fraction = 0.4\n" + particles +
         "\n[control]\nmode = \"rate\"\nshear_rate = 1\n[terms.stokes_drag]\n[run]\nstrain = 1\n";
}

thicken::RunSetup parse(const std::string& text, const std::filesystem::path& base = {}) {
  return parse_scene(text, "test.toml", base);
}

// Passes when text is refused with an InputError whose message says `key = value`.
::testing::AssertionResult refused(const std::string& text, const std::string& key,
                                   const std::string& value,
                                   const std::filesystem::path& base = {}) {
  try {
    parse(text, base);
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.find(key + " = " + value) != std::string::npos)
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "message \"" << message << "\" lacks \"" << key << " = " << value << "\"";
  }
  return ::testing::AssertionFailure() << "the scene was accepted";
}

TEST(SceneFileRadii, ReadsPolydispersityAndEdges) {
  const thicken::RunSetup s =
      parse(scene_with("count = 100\npolydispersity = 0.2\nsize_class_edges = [0, 1, 5]"));
  const auto& g = std::get<GeneratedParticles>(s.scene.particles);
  EXPECT_EQ(g.polydispersity, 0.2);
  EXPECT_EQ(g.count, 100);
  EXPECT_EQ(s.scene.size_class_edges, (std::vector<double>{0, 1, 5}));
}

TEST(SceneFileRadii, GivenRadiiSetTheCount) {
  const thicken::RunSetup s = parse(scene_with("radii = [1, 2, 1.5]"));
  const auto& g = std::get<GeneratedParticles>(s.scene.particles);
  EXPECT_EQ(g.count, 3);
  EXPECT_EQ(g.radii, (std::vector<double>{1, 2, 1.5}));
}

TEST(SceneFileRadii, RefusesABadDistribution) {
  EXPECT_TRUE(
      refused(scene_with("count = 100\npolydispersity = 1"), "particles.polydispersity", "1"));
  EXPECT_TRUE(
      refused(scene_with("count = 100\npolydispersity = 0"), "particles.polydispersity", "0"));
  EXPECT_TRUE(refused(scene_with("count = 100\npolydispersity = -0.1"), "particles.polydispersity",
                      "-0.1"));
  EXPECT_TRUE(refused(scene_with("radii = [1, 0, 2]"), "particles.radii", "0"));
  EXPECT_TRUE(refused(scene_with("radii = [1, -2]"), "particles.radii", "-2"));
  EXPECT_TRUE(refused(scene_with("radii = []"), "particles.radii", "[]"));
  // Radii whose a^3 (the torque drag) or box would leave double's range.
  EXPECT_TRUE(refused(scene_with("radii = [1, 1e-120]"), "particles.radii", "1e-120"));
  EXPECT_TRUE(refused(scene_with("radii = [1, 1e103]"), "particles.radii", "1e103"));
  EXPECT_TRUE(refused(scene_with("count = 4\nradii = [1, 2]"), "particles.count", "4"));
  EXPECT_TRUE(
      refused(scene_with("polydispersity = 0.2\nradii = [1, 2]"), "particles.radii", "[1, 2]"));
  // A long array is shown by its start and its length, not whole.
  std::string many = "[1";
  for (int k = 0; k < 2000; ++k) many += ", 1.5";
  many += "]";
  try {
    parse(scene_with("polydispersity = 0.2\nradii = " + many));
    ADD_FAILURE() << "a radii array beside polydispersity was accepted";
  } catch (const thicken::InputError& e) {
    const std::string message = e.what();
    EXPECT_LT(message.size(), 600u) << message;
    EXPECT_NE(message.find("particles.radii = [1, 1.5, 1.5"), std::string::npos) << message;
    EXPECT_NE(message.find("(" + std::to_string(many.size()) + " characters)"), std::string::npos)
        << message;
  }
  EXPECT_TRUE(refused(scene_with("count = 100\npolydispersity = 0.2\nsize_ratio = 0.5"),
                      "particles.size_ratio", "0.5"));
  EXPECT_TRUE(refused(scene_with("count = 100\npolydispersity = 0.2\nsize_class_edges = [1]"),
                      "particles.size_class_edges", "[1]"));
  EXPECT_TRUE(refused(scene_with("count = 100\npolydispersity = 0.2\nsize_class_edges = []"),
                      "particles.size_class_edges", "[]"));
  EXPECT_TRUE(refused(scene_with("count = 100\npolydispersity = 0.2\nsize_class_edges = [2, 1]"),
                      "particles.size_class_edges", "[2, 1]"));
  EXPECT_TRUE(refused(
      scene_with("count = 100\npolydispersity = 0.2\nsize_class_edges = [0, 1, 2, 3, 4, 5]"),
      "particles.size_class_edges", "[0, 1, 2, 3, 4, 5]"));
}

TEST(SceneFileRadii, ReadsARadiiFileAndRefusesABadOne) {
  const std::filesystem::path d = test::fresh_dir("scene_file_radii");
  std::ofstream(d / "radii.txt") << "# radii in a\n1.0\n\n1.5  # a comment\n2\n";
  const thicken::RunSetup s = parse(scene_with("radii_file = \"radii.txt\""), d);
  const auto& g = std::get<GeneratedParticles>(s.scene.particles);
  EXPECT_EQ(g.radii, (std::vector<double>{1.0, 1.5, 2.0}));
  EXPECT_EQ(g.count, 3);
  EXPECT_EQ(g.radii_file, (d / "radii.txt").string());

  std::ofstream(d / "empty.txt") << "# nothing\n\n";
  EXPECT_TRUE(refused(scene_with("radii_file = \"empty.txt\""), "particles.radii_file",
                      "\"" + (d / "empty.txt").string() + "\"", d));
  std::ofstream(d / "negative.txt") << "1\n-0.5\n";
  EXPECT_TRUE(refused(scene_with("radii_file = \"negative.txt\""), "particles.radii_file",
                      "\"" + (d / "negative.txt").string() + "\", line 2 \"-0.5\"", d));
  std::ofstream(d / "words.txt") << "1\nbig\n";
  EXPECT_TRUE(refused(scene_with("radii_file = \"words.txt\""), "particles.radii_file",
                      "\"" + (d / "words.txt").string() + "\", line 2 \"big\"", d));
  EXPECT_TRUE(refused(scene_with("radii_file = \"absent.txt\""), "particles.radii_file",
                      "\"" + (d / "absent.txt").string() + "\"", d));
  std::ofstream(d / "tiny.txt") << "1\n1e-320\n";
  EXPECT_TRUE(refused(scene_with("radii_file = \"tiny.txt\""), "particles.radii_file",
                      "\"" + (d / "tiny.txt").string() + "\", line 2 \"1e-320\"", d));
  // A bad line is shown short and printable: no terminal control bytes, no megabyte messages.
  std::ofstream(d / "junk.txt") << "1\n\x1b[31m" << std::string(100000, 'x') << "\n";
  EXPECT_TRUE(refused(
      scene_with("radii_file = \"junk.txt\""), "particles.radii_file",
      "\"" + (d / "junk.txt").string() + "\", line 2 \"?[31m" + std::string(35, 'x') + "...\"", d));
  // A NUL in a path would end it early where the system reads it.
  EXPECT_TRUE(refused(scene_with("radii_file = \"radii.txt\\u0000x\""), "particles.radii_file",
                      "\"radii.txt\\u0000x\"", d));
}

}  // namespace
}  // namespace thicken
