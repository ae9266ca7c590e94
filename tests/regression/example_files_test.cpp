// Every scene and sweep file under examples/ is valid input (a broken example is a bug).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "thicken/io/scene_file.hpp"
#include "thicken/io/sweep_file.hpp"

namespace {

namespace fs = std::filesystem;

TEST(ExampleFiles, EveryExampleSceneAndSweepFileIsValid) {
  int scenes = 0, sweeps = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(THICKEN_SOURCE_DIR) / "examples")) {
    if (entry.path().extension() != ".toml") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    // A sweep file names its base scene.
    const bool is_sweep =
        text.str().find("\nbase = ") != std::string::npos || text.str().rfind("base = ", 0) == 0;
    try {
      if (is_sweep) {
        EXPECT_FALSE(thicken::read_sweep_file(entry.path()).runs.empty()) << entry.path();
        ++sweeps;
      } else {
        thicken::read_scene_file(entry.path());
        ++scenes;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": " << e.what();
    }
  }
  EXPECT_GE(scenes, 8);
  EXPECT_GE(sweeps, 2);
}

}  // namespace
