// A stop request is seen at every output, not only between integrator steps: a dilute drag-only
// scene lets BDF take steps that span hundreds of outputs, and a stop asked for at the fourth
// poll must end the run within a few rows, writing no checkpoint of its own.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_runner.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/scene/initial_configuration.hpp"
#include "thicken/simulation/simulation.hpp"

namespace thicken {
namespace {

constexpr const char* kDilute = R"(
[particles]
count = 20
volume_fraction = 0.01
small_fraction = 1
[control]
mode = "rate"
shear_rate = 1
[terms.stokes_drag]
[run]
strain = 1
output_interval = 1e-4
)";

int rows_of(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  int rows = -1;  // the header
  for (std::string line; std::getline(in, line);) ++rows;
  return rows;
}

TEST(StopRequest, IsSeenAtEveryOutputWithinALongStep) {
  const RunSetup setup = parse_scene(kDilute, "dilute.toml");
  const auto dir = test::fresh_dir("stop_request");
  RunOptions options;
  options.output_directory = dir;
  int polls = 0;
  options.stop_requested = [&polls] { return ++polls > 3; };
  const auto summary = run_simulation(setup, make_initial_configuration(setup, nullptr), options);
  EXPECT_EQ(summary.status, RunStatus::stopped);
  // The first row (strain 0) and one per poll: at most five of the run's 10 001.
  EXPECT_LE(rows_of(dir / "timeseries.csv"), 5);
  EXPECT_GE(rows_of(dir / "timeseries.csv"), 2);
  // Stopped before its first periodic checkpoint (strain 0.1): a stop writes none of its own,
  // so there is nothing to resume, and the summary says so.
  EXPECT_FALSE(std::filesystem::exists(dir / "checkpoint.bin"));
  EXPECT_FALSE(summary.last_checkpoint_strain) << *summary.last_checkpoint_strain;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace thicken
