// summary.json as a typed record: one writer and one reader that agree, and older summaries read.
#include "thicken/io/run_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "thicken/core/error.hpp"

namespace thicken {
namespace {

RunSummary example() {
  RunSummary s;
  s.status = RunStatus::jammed;
  s.jammed = JamReport{1.5, 20.0, 1e-4, 2.0, std::numeric_limits<double>::infinity()};
  s.version = "0.1.0 test";
  s.scene = {{"control", {{"mode", "stress"}, {"shear_stress", 10.0}}},
             {"particles", {{"small_fraction", 0.2}, {"volume_fraction", 0.53}, {"seed", 4}}}};
  s.initial_configuration = {{"source", "generated"}};
  s.window_from = 0.5;
  s.window_to = std::numeric_limits<double>::infinity();
  s.window_samples = 51;
  s.means["eta_r"] = {42.5, 1.25};
  s.means["f"] = {0.5, kNotMeasured};
  s.steady = false;
  s.steady_checks["eta_r"] = {40.0, 45.0, 5.0, 1.0, false};
  s.solver.steps = 17;
  s.solver.restarts = 3;
  s.solver.root_evals = 9;
  s.method = "bdf";
  s.force_balance = ResistanceSolverStatistics{};
  s.force_balance->matrix_setups = 11;
  s.force_balance->factorizations = 2;
  s.linear_solver = "cg";
  s.neighbour_builds = 5;
  s.time_split.solve = 0.75;
  s.checkpoint_seconds = 0.125;
  s.integrator_and_outputs_seconds = 0.5;
  s.events = FrictionEventCounts{1, 2, 3, 4, 5};
  s.checkpoints_written = 2;
  s.last_checkpoint_strain = 1.0;
  s.checkpoint_interval = 0.5;
  s.final_strain = 1.5;
  s.final_time = 20.0;
  s.wall_seconds = 12.5;
  return s;
}

TEST(RunSummary, WhatIsWrittenReadsBackAndWritesTheSameDocument) {
  const nlohmann::json j = to_json(example());
  const RunSummary back = run_summary_from_json(j);
  EXPECT_EQ(to_json(back), j);
  EXPECT_EQ(back.status, RunStatus::jammed);
  ASSERT_TRUE(back.jammed);
  EXPECT_TRUE(std::isinf(back.jammed->eta_r_at_least));  // null in JSON: no strain at all
  EXPECT_TRUE(std::isinf(back.window_to));
  EXPECT_EQ(back.mean("eta_r"), 42.5);
  EXPECT_TRUE(std::isnan(back.means.at("f").sem));
  EXPECT_TRUE(std::isnan(back.mean("Z")));
  EXPECT_FALSE(back.steady);
  EXPECT_EQ(back.steady_checks.at("eta_r").drift, 5.0);
  EXPECT_EQ(back.force_balance->matrix_setups, 11);
  EXPECT_EQ(back.events->relayouts, 5);
  EXPECT_EQ(j["events"]["restarts"], 3);  // the integrator's, reported beside the events
  EXPECT_EQ(back.last_checkpoint_strain, 1.0);
  const RunComposition c = composition_of(back);
  EXPECT_EQ(c.small_fraction, 0.2);
  EXPECT_EQ(c.seed, 4.0);
  EXPECT_EQ(control_of(back).mode, "stress");
  EXPECT_EQ(control_of(back).value, 10.0);
}

TEST(RunSummary, AnOlderSummaryIsReadForWhatItHas) {
  // No steady_state, no checkpoints, the older solver counters and no composition in the scene.
  const nlohmann::json j = {{"status", "complete"},
                            {"scene", {{"control", {{"mode", "rate"}, {"shear_rate", 0.5}}}}},
                            {"eta_r", {{"mean", 3.0}, {"sem", nullptr}}},
                            {"force_balance", {{"factorizations", 7}, {"symbolic_analyses", 1}}},
                            {"wall_seconds", 2.0}};
  const RunSummary s = run_summary_from_json(j);
  EXPECT_EQ(s.status, RunStatus::complete);
  EXPECT_EQ(s.mean("eta_r"), 3.0);
  EXPECT_TRUE(std::isnan(s.means.at("eta_r").sem));
  EXPECT_FALSE(s.steady);  // not checked is not steady
  EXPECT_FALSE(s.last_checkpoint_strain);
  EXPECT_TRUE(std::isnan(composition_of(s).small_fraction));
  EXPECT_EQ(control_of(s).value, 0.5);
}

TEST(RunSummary, AFileOfTheWrongShapeIsAnInputError) {
  const auto path = std::filesystem::temp_directory_path() / "thicken_run_summary_test.json";
  for (const char* text : {"{\"status\": \"complete\", \"steady_state\": {\"steady\": 3}}",
                           "{\"status\": 1}", "not json", ""}) {
    std::ofstream(path) << text;
    EXPECT_THROW(read_run_summary(path), InputError) << text;
  }
  std::filesystem::remove(path);
  EXPECT_THROW(read_run_summary(path), InputError);  // missing
}

TEST(RunSummary, ADocumentWithoutAStatusIsNoSummary) {
  EXPECT_THROW(run_summary_from_json(nlohmann::json::object()), InputError);
  EXPECT_THROW(run_summary_from_json({{"status", "finished"}}), InputError);
  EXPECT_THROW(run_summary_from_json(nlohmann::json::array()), InputError);
}

}  // namespace
}  // namespace thicken
