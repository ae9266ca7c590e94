#include "thicken/io/sweep_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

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

}  // namespace
}  // namespace thicken
