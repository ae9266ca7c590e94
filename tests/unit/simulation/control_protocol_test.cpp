// Protocols ([[control.stage]]): the scene keys and their refusals, each stage's imposed value
// held over its strain (stress control balances to it exactly, rate control imposes it), the
// stage column and per-stage summaries, a one-stage protocol that is the plain run, and a run
// stopped mid-sequence that resumes to the uninterrupted run's every number.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/small_frictional_scene.hpp"
#include "thicken/core/error.hpp"
#include "thicken/io/flow_curve_file.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/run_in_directory.hpp"

namespace thicken {
namespace {

// The tests' small frictional scene (support/small_frictional_scene.hpp) under a protocol given
// by `control`.
std::string scene_with(const std::string& control, const std::string& run = "") {
  return test::small_frictional_scene_with(control, run);
}

const std::string kUpAndDown = R"(mode = "stress"
[[control.stage]]
shear_stress = [0.5, 50]
steps = 3
strain = 0.1
average_from = 0.04
[[control.stage]]
shear_stress = 5
strain = 0.12
)";

std::string refusal(const std::string& text) {
  try {
    parse_scene(text, "protocol.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

RunSummary run_into(const std::filesystem::path& dir, const RunSetup& setup, RunStart start,
                    RunOptions options = {}) {
  RunRequest request;
  if (start != RunStart::resume) request.setup = setup;
  request.directory = dir;
  request.start = start;
  std::ostringstream log;
  return run_in_directory(request, options, log).summary;
}

// Every column but the wall time, row by row.
std::vector<std::vector<std::string>> without_wall_time(const std::filesystem::path& csv) {
  const CsvTable table = read_csv(csv);
  const int wall = table.column("wall_seconds");
  std::vector<std::vector<std::string>> rows;
  for (auto row : table.rows) {
    if (wall >= 0) row.erase(row.begin() + wall);
    rows.push_back(row);
  }
  return rows;
}

TEST(ControlProtocol, LaysOutStepsAndLogRampsEndToEnd) {
  const RunSetup setup = parse_scene(scene_with(kUpAndDown), "protocol.toml");
  const auto& stages = setup.protocol.stages;
  ASSERT_EQ(stages.size(), 4u);
  const double expected[] = {0.5, 5.0, 50.0, 5.0};  // the ramp log-spaced, its ends exact
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(std::get<StressControl>(stages[k].control).shear_stress, expected[k],
                1e-12 * expected[k]);
    EXPECT_NEAR(stages[k].from, 0.1 * static_cast<double>(k), 1e-12);
  }
  EXPECT_EQ(std::get<StressControl>(stages[2].control).shear_stress, 50.0);
  EXPECT_NEAR(stages[3].to, 0.42, 1e-12);
  EXPECT_NEAR(stages[1].average_from, 0.14, 1e-12);  // 0.04 into the stage
  EXPECT_NEAR(stages[3].average_from, 0.36, 1e-12);  // the default: the stage's second half
  // The run: the stages' strain, its own window the last stage's, [control]'s value the first.
  EXPECT_NEAR(setup.strain, 0.42, 1e-12);
  EXPECT_NEAR(setup.average.from, 0.36, 1e-12);
  EXPECT_NEAR(setup.average.to, 0.42, 1e-12);
  EXPECT_EQ(std::get<StressControl>(setup.scene.control).shear_stress, 0.5);
  // A stage's end belongs to the next stage; its last row is its own.
  EXPECT_EQ(setup.protocol.stage_at(0.1), 1u);
  EXPECT_EQ(setup.protocol.stage_at(0.0999), 0u);
  EXPECT_EQ(setup.protocol.stage_of_row(0.1), 0u);
  EXPECT_EQ(setup.protocol.stage_of_row(0.11), 1u);
  EXPECT_EQ(setup.protocol.stage_at(5.0), 3u);
}

TEST(ControlProtocol, RefusesWhatAProtocolCannotMean) {
  const std::string stage = "mode = \"stress\"\n[[control.stage]]\n";
  EXPECT_NE(refusal(scene_with(stage + "shear_stress = 1\nstrain = 0.1\n", "strain = 1\n"))
                .find("run.strain = 1 is not allowed: absent with [[control.stage]]"),
            std::string::npos);
  EXPECT_NE(refusal(scene_with("mode = \"stress\"\nshear_stress = 2\n[[control.stage]]\n"
                               "shear_stress = 1\nstrain = 0.1\n"))
                .find("control.shear_stress = 2 is not allowed: absent with [[control.stage]]"),
            std::string::npos);
  EXPECT_NE(refusal(scene_with(stage + "shear_stress = 1\nsteps = 3\nstrain = 0.1\n"))
                .find("control.stage[1].steps = 3 is not allowed: absent for one value"),
            std::string::npos);
  EXPECT_NE(refusal(scene_with(stage + "shear_stress = [1, 2, 3]\nsteps = 3\nstrain = 0.1\n"))
                .find("control.stage[1].shear_stress = [1, 2, 3] is not allowed"),
            std::string::npos);
  EXPECT_NE(refusal(scene_with(stage + "shear_stress = [1, 10]\nstrain = 0.1\n"))
                .find("control.stage[1].steps = (missing)"),
            std::string::npos);
  EXPECT_NE(refusal(scene_with(stage + "shear_rate = 1\nstrain = 0.1\n"))
                .find("control.stage[1].shear_rate"),
            std::string::npos);
  EXPECT_NE(refusal(scene_with(stage + "shear_stress = 1\nstrain = 0.1\naverage_from = 0.1\n"))
                .find("control.stage[1].average_from = 0.1 is not allowed"),
            std::string::npos);
  EXPECT_NE(refusal(scene_with(stage + "shear_stress = 1\nstrain = 0.015\n" +
                               "[[control.stage]]\nshear_stress = 2\nstrain = 0.025\n"))
                .find("run.output_interval = 0.01 is not allowed: a whole fraction of every "
                      "stage's strain"),
            std::string::npos);
}

TEST(ControlProtocol, EachStageHoldsItsStressAndIsSummarisedOnItsOwn) {
  const RunSetup setup = parse_scene(scene_with(kUpAndDown), "protocol.toml");
  const auto dir = test::fresh_dir("protocol_stages");
  const RunSummary s = run_into(dir, setup, RunStart::fresh);
  ASSERT_EQ(s.status, RunStatus::complete);
  const CsvTable series = read_csv(dir / "timeseries.csv");
  const int strain = series.column("strain"), stage = series.column("stage"),
            sigma = series.column("sigma_xz");
  ASSERT_GE(stage, 0);
  ASSERT_EQ(series.rows.size(), 43u);
  for (std::size_t r = 0; r < series.rows.size(); ++r) {
    const double at = std::stod(series.rows[r][static_cast<std::size_t>(strain)]);
    const auto k =
        static_cast<std::size_t>(std::stod(series.rows[r][static_cast<std::size_t>(stage)]));
    EXPECT_EQ(k, setup.protocol.stage_of_row(at)) << "row at strain " << at;
    // Stress control balances sigma_xz to the stage's target at every output.
    const double target = std::get<StressControl>(setup.protocol.stages[k].control).shear_stress;
    EXPECT_NEAR(std::stod(series.rows[r][static_cast<std::size_t>(sigma)]), target, 1e-8 * target)
        << "row at strain " << at;
  }
  ASSERT_EQ(s.stages.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const StageSummary& st = s.stages[k];
    EXPECT_TRUE(st.complete);
    EXPECT_NEAR(st.mean("sigma_xz"), st.control_value, 1e-8 * st.control_value);
    // Rows from average_from to the stage's end: 0.04 of 0.1 gives 7, half of 0.12 gives 7.
    EXPECT_EQ(st.window_samples, 7u) << "stage " << k;
    EXPECT_GT(st.mean("eta_r"), 1.0);
  }
  // The run's own window is its last stage's, to the last digit, and so is the value a flow
  // curve gives it.
  EXPECT_EQ(s.mean("eta_r"), s.stages[3].mean("eta_r"));
  EXPECT_EQ(control_of(s).value, 5.0);
  EXPECT_EQ(s.window_samples, s.stages[3].window_samples);
  // stages.csv holds the same means, and the summary reads back.
  const CsvTable table = read_csv(dir / "stages.csv");
  ASSERT_EQ(table.rows.size(), 4u);
  EXPECT_EQ(std::stod(table.rows[2][static_cast<std::size_t>(table.column("eta_r"))]),
            s.stages[2].mean("eta_r"));
  const RunSummary again = read_run_summary(dir / "summary.json");
  ASSERT_EQ(again.stages.size(), 4u);
  EXPECT_EQ(again.stages[1].mean("f"), s.stages[1].mean("f"));
  EXPECT_EQ(again.stages[1].window_from, s.stages[1].window_from);
}

TEST(ControlProtocol, RateStagesImposeTheirRates) {
  const RunSetup setup = parse_scene(scene_with(R"(mode = "rate"
[[control.stage]]
shear_rate = [0.01, 1]
steps = 2
strain = 0.05
)"),
                                     "protocol.toml");
  const auto dir = test::fresh_dir("protocol_rates");
  const RunSummary s = run_into(dir, setup, RunStart::fresh);
  ASSERT_EQ(s.status, RunStatus::complete);
  ASSERT_EQ(s.stages.size(), 2u);
  EXPECT_NEAR(s.stages[0].mean("shear_rate"), 0.01, 1e-9);
  EXPECT_NEAR(s.stages[1].mean("shear_rate"), 1.0, 1e-9);
  // Time advances by strain / rate: the slow stage takes 100 times as long.
  EXPECT_NEAR(s.final_time, 0.05 / 0.01 + 0.05 / 1.0, 1e-6);
}

TEST(ControlProtocol, OneStageIsThePlainRun) {
  const RunSetup staged = parse_scene(
      scene_with("mode = \"stress\"\n[[control.stage]]\nshear_stress = 5\nstrain = 0.12\n"),
      "protocol.toml");
  const RunSetup plain = parse_scene(
      scene_with("mode = \"stress\"\nshear_stress = 5\n", "strain = 0.12\naverage_from = 0.06\n"),
      "plain.toml");
  const auto a = test::fresh_dir("protocol_one_stage"), b = test::fresh_dir("protocol_plain");
  const RunSummary with_stage = run_into(a, staged, RunStart::fresh);
  const RunSummary without = run_into(b, plain, RunStart::fresh);
  EXPECT_EQ(with_stage.mean("eta_r"), without.mean("eta_r"));
  EXPECT_EQ(with_stage.mean("f"), without.mean("f"));
  auto rows = without_wall_time(a / "timeseries.csv");
  const int stage = read_csv(a / "timeseries.csv").column("stage");
  ASSERT_GE(stage, 0);
  for (auto& row : rows) row.erase(row.begin() + stage);
  EXPECT_EQ(rows, without_wall_time(b / "timeseries.csv"));
}

TEST(ControlProtocol, AStoppedRunResumesMidSequenceExactly) {
  const RunSetup setup = parse_scene(scene_with(kUpAndDown), "protocol.toml");
  const auto whole = test::fresh_dir("protocol_whole"), parts = test::fresh_dir("protocol_parts");
  const RunSummary uninterrupted = run_into(whole, setup, RunStart::fresh);
  // Stopped in the third stage (50 sigma0), past its checkpoint at 0.25: the resume starts there.
  RunOptions stop;
  double done = 0.0;
  stop.progress_interval = 0.0;
  stop.progress = [&done](const Progress& p) { done = p.strain_done; };
  stop.stop_requested = [&done] { return done > 0.27; };
  const RunSummary stopped = run_into(parts, setup, RunStart::fresh, stop);
  ASSERT_EQ(stopped.status, RunStatus::stopped);
  ASSERT_TRUE(stopped.last_checkpoint_strain);
  EXPECT_NEAR(*stopped.last_checkpoint_strain, 0.25, 1e-9);
  ASSERT_LT(stopped.final_strain, 0.3);
  const RunSummary resumed = run_into(parts, setup, RunStart::resume);
  ASSERT_EQ(resumed.status, RunStatus::complete);
  EXPECT_EQ(without_wall_time(parts / "timeseries.csv"),
            without_wall_time(whole / "timeseries.csv"));
  ASSERT_EQ(resumed.stages.size(), uninterrupted.stages.size());
  for (std::size_t k = 0; k < resumed.stages.size(); ++k)
    EXPECT_EQ(resumed.stages[k].mean("eta_r"), uninterrupted.stages[k].mean("eta_r")) << k;
}

}  // namespace
}  // namespace thicken
