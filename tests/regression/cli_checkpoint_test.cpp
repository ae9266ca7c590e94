// Checkpoints end to end: a run resumed from a checkpoint, after a kill or a stop (Ctrl-C,
// SIGTERM), repeats the uninterrupted run exactly; damaged checkpoints are refused; failures are
// explained and leave a checkpoint behind.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using thicken::test::fresh_dir;
using thicken::test::read_file;
using thicken::test::Result;
using thicken::test::run_cli;
using thicken::test::run_cli_with_fault;
using thicken::test::start_cli;
using thicken::test::wait_exit_code;

// Lubrication (CG solves with warm starts), friction with its events and spring slots, stress
// control: everything whose history a checkpoint must carry.
const char* kScene = R"(
[particles]
count = 150
volume_fraction = 0.5
size_ratio = 0.5
small_fraction = 0.5
seed = 3

[control]
mode = "stress"
shear_stress = 5.0

[terms.stokes_drag]
[terms.contact_spring]
normal_stiffness = 1000
[terms.lubrication]
[terms.friction]
mu = 1.0

[run]
strain = 0.2
output_interval = 0.01
average_from = 0.05
checkpoint_interval = 0.05
)";

nlohmann::json summary_of(const fs::path& dir) {
  return nlohmann::json::parse(read_file(dir / "summary.json"));
}

// timeseries.csv without its last column (wall_seconds): everything else must repeat exactly.
std::vector<std::string> rows_without_wall_seconds(const fs::path& dir) {
  std::vector<std::string> rows;
  std::stringstream s(read_file(dir / "timeseries.csv"));
  std::string line;
  while (std::getline(s, line)) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

// The summary without what depends on the wall clock or on the process.
nlohmann::json comparable(nlohmann::json s) {
  for (const char* k : {"wall_seconds", "time_split", "checkpoints"}) s.erase(k);
  s["initial_configuration"].erase("wall_seconds");
  s["force_balance"].erase("factorize_seconds");
  s["force_balance"].erase("solve_seconds");
  return s;
}

fs::path scene_in(const fs::path& dir) {
  const fs::path p = dir / "scene.toml";
  std::ofstream(p) << kScene;
  return p;
}

// The same scene sheared to strain 0.6: interrupted after its first checkpoint (at 0.05), it
// has 90 % of its work left, so the interruption cannot come after its end.
fs::path long_scene_in(const fs::path& dir) {
  std::string text = kScene;
  text.replace(text.find("strain = 0.2"), 12, "strain = 0.6");
  const fs::path p = dir / "long.toml";
  std::ofstream(p) << text;
  return p;
}

// Waits until the run in dir has written a checkpoint (at most a minute). It does not reap the
// process: wait_exit_code gives its real exit code afterwards.
void wait_for_checkpoint(const fs::path& dir) {
  for (int k = 0; k < 6000 && !fs::exists(dir / "checkpoint.bin"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

TEST(CliCheckpoint, AResumedRunRepeatsTheUninterruptedOneExactly) {
  const fs::path d = fresh_dir("ck_resume");
  const fs::path scene = scene_in(d);
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (d / "a").string()).exit_code, 0);
  // The directory as it was at the checkpoint before the last: outputs beyond it are cut back.
  fs::copy(d / "a", d / "b");
  fs::rename(d / "b" / "checkpoint.bin.previous", d / "b" / "checkpoint.bin");
  const Result r = run_cli("run -q --resume " + (d / "b").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resuming"), std::string::npos) << r.output;
  EXPECT_EQ(rows_without_wall_seconds(d / "b"), rows_without_wall_seconds(d / "a"));
  EXPECT_EQ(comparable(summary_of(d / "b")), comparable(summary_of(d / "a")));
  EXPECT_EQ(read_file(d / "b" / "final.xyz"), read_file(d / "a" / "final.xyz"));
  // A complete run has nothing left to do.
  const Result again = run_cli("run -q --resume " + (d / "b").string());
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.output.find("complete"), std::string::npos) << again.output;
  fs::remove_all(d);
}

TEST(CliCheckpoint, AResumeTakesItsRadiiFromTheCheckpointNotTheRadiiFile) {
  const fs::path d = fresh_dir("ck_radii_file");
  {
    std::ofstream radii(d / "radii.txt");
    for (int k = 0; k < 150; ++k) radii << (k % 2 ? "1.0\n" : "0.5\n");
  }
  std::string text = kScene;
  const std::string generator =
      "count = 150\nvolume_fraction = 0.5\nsize_ratio = 0.5\n"
      "small_fraction = 0.5\nseed = 3";
  text.replace(text.find(generator), generator.size(),
               "volume_fraction = 0.5\nradii_file = \"radii.txt\"\nseed = 3");
  std::ofstream(d / "scene.toml") << text;
  ASSERT_EQ(
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "a").string()).exit_code,
      0);
  fs::copy(d / "a", d / "b");
  fs::rename(d / "b" / "checkpoint.bin.previous", d / "b" / "checkpoint.bin");
  // The radii file is gone (or changed) since: the resume has every radius in its checkpoint.
  fs::remove(d / "radii.txt");
  const Result r = run_cli("run -q --resume " + (d / "b").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(rows_without_wall_seconds(d / "b"), rows_without_wall_seconds(d / "a"));
  EXPECT_EQ(read_file(d / "b" / "final.xyz"), read_file(d / "a" / "final.xyz"));
  fs::remove_all(d);
}

TEST(CliCheckpoint, RewriteSummaryRecomputesACompleteRunsSummaryAndRefusesAnUnfinishedRun) {
  const fs::path d = fresh_dir("ck_rewrite");
  const fs::path scene = scene_in(d);
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (d / "a").string()).exit_code, 0);
  fs::copy(d / "a", d / "b");  // for the unfinished run below
  const auto before = summary_of(d / "a");
  const std::string timeseries = read_file(d / "a" / "timeseries.csv");
  const std::string checkpoint = read_file(d / "a" / "checkpoint.bin");
  fs::remove(d / "a" / "summary.json");
  const Result r = run_cli("run -q --resume " + (d / "a").string() + " --rewrite-summary");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rewriting the summary"), std::string::npos) << r.output;
  const auto after = summary_of(d / "a");
  // The same analysis of the same samples; the outputs are left as they were.
  EXPECT_EQ(comparable(after), comparable(before));
  EXPECT_EQ(after["solver"], before["solver"]);
  EXPECT_EQ(read_file(d / "a" / "timeseries.csv"), timeseries);
  EXPECT_EQ(read_file(d / "a" / "checkpoint.bin"), checkpoint);
  // An unfinished run is refused, and named.
  fs::rename(d / "b" / "checkpoint.bin.previous", d / "b" / "checkpoint.bin");
  const Result refused = run_cli("run -q --resume " + (d / "b").string() + " --rewrite-summary");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--rewrite-summary"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("a complete run"), std::string::npos) << refused.output;
  fs::remove_all(d);
}

TEST(CliCheckpoint, AKilledRunResumesToTheUninterruptedResult) {
  const fs::path d = fresh_dir("ck_kill");
  const fs::path scene = long_scene_in(d);
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (d / "a").string()).exit_code, 0);
  const pid_t pid =
      start_cli("run " + scene.string() + " -q --out " + (d / "b").string(), d / "b.log");
  wait_for_checkpoint(d / "b");
  ::kill(pid, SIGKILL);
  ASSERT_EQ(wait_exit_code(pid), 128 + SIGKILL);
  ASSERT_FALSE(fs::exists(d / "b" / "summary.json"));
  const Result r = run_cli("run -q --resume " + (d / "b").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(rows_without_wall_seconds(d / "b"), rows_without_wall_seconds(d / "a"));
  EXPECT_EQ(comparable(summary_of(d / "b")), comparable(summary_of(d / "a")));
  fs::remove_all(d);
}

class CliStopSignal : public ::testing::TestWithParam<int> {};

// A stop writes no checkpoint of its own: the resume goes on from the last periodic one, where
// the uninterrupted run restarted too, and so repeats that run exactly.
TEST_P(CliStopSignal, StopsAndResumesToExactlyTheUninterruptedRun) {
  const int signal_number = GetParam();
  const fs::path d = fresh_dir("ck_signal" + std::to_string(signal_number));
  const fs::path scene = long_scene_in(d);
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (d / "a").string()).exit_code, 0);
  const pid_t pid =
      start_cli("run " + scene.string() + " -q --out " + (d / "b").string(), d / "b.log");
  wait_for_checkpoint(d / "b");
  ::kill(pid, signal_number);
  const int code = wait_exit_code(pid);
  const std::string log = read_file(d / "b.log");
  ASSERT_EQ(code, 128 + signal_number) << log;
  EXPECT_NE(log.find("resume with: thicken run --resume"), std::string::npos) << log;
  EXPECT_NE(log.find("repeats the uninterrupted run exactly"), std::string::npos) << log;
  const auto stopped = summary_of(d / "b");
  EXPECT_EQ(stopped["status"], "stopped");
  EXPECT_LT(stopped["final_strain"].get<double>(), 0.6);
  EXPECT_LE(stopped["checkpoints"]["last_strain"].get<double>(),
            stopped["final_strain"].get<double>());

  const Result r = run_cli("run -q --resume " + (d / "b").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(summary_of(d / "b")["status"], "complete");
  // One row per output, strains 0, 0.01, ..., 0.6: none lost, none twice.
  const auto rows = rows_without_wall_seconds(d / "b");
  ASSERT_EQ(rows.size(), 62u);
  for (std::size_t k = 1; k < rows.size(); ++k)
    EXPECT_NEAR(std::stod(rows[k]), 0.01 * static_cast<double>(k - 1), 1e-12) << rows[k];
  EXPECT_EQ(rows, rows_without_wall_seconds(d / "a"));
  EXPECT_EQ(comparable(summary_of(d / "b")), comparable(summary_of(d / "a")));
  EXPECT_EQ(read_file(d / "b" / "final.xyz"), read_file(d / "a" / "final.xyz"));
  fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, CliStopSignal, ::testing::Values(SIGINT, SIGTERM));

TEST(CliCheckpoint, ADamagedCheckpointIsRefusedAndNothingIsTouched) {
  const fs::path d = fresh_dir("ck_damaged");
  const fs::path scene = scene_in(d);
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (d / "a").string()).exit_code, 0);
  const fs::path ck = d / "a" / "checkpoint.bin";
  fs::rename(d / "a" / "checkpoint.bin.previous", ck);  // an unfinished run's checkpoint
  const std::string good = read_file(ck);
  const std::string timeseries = read_file(d / "a" / "timeseries.csv");

  std::string damaged = good;
  damaged[damaged.size() / 2] ^= 0x01;
  std::ofstream(ck, std::ios::binary) << damaged;
  Result r = run_cli("run -q --resume " + (d / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checksum"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("checkpoint.bin"), std::string::npos) << r.output;

  std::ofstream(ck, std::ios::binary | std::ios::trunc) << good.substr(0, good.size() - 100);
  r = run_cli("run -q --resume " + (d / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(d / "a" / "timeseries.csv"), timeseries);

  // A good checkpoint of another run (frictionless: other columns) is refused before anything
  // in the directory is touched: no table cut back, no checkpoint rotated (an unfinished one).
  std::string frictionless = kScene;
  frictionless.erase(frictionless.find("[terms.friction]"),
                     std::string("[terms.friction]\nmu = 1.0\n").size());
  std::ofstream(d / "other.toml") << frictionless;
  ASSERT_EQ(
      run_cli("run " + (d / "other.toml").string() + " -q --out " + (d / "o").string()).exit_code,
      0);
  fs::copy_file(d / "o" / "checkpoint.bin.previous", ck, fs::copy_options::overwrite_existing);
  const std::string foreign = read_file(ck);
  r = run_cli("run -q --resume " + (d / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("other columns"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(d / "a" / "timeseries.csv"), timeseries);
  EXPECT_EQ(read_file(ck), foreign);
  EXPECT_FALSE(fs::exists(d / "a" / "checkpoint.bin.previous"));

  // The good file resumes.
  std::ofstream(ck, std::ios::binary | std::ios::trunc) << good;
  EXPECT_EQ(run_cli("run -q --resume " + (d / "a").string()).exit_code, 0);
  fs::remove_all(d);
}

std::string with(std::string scene, const std::string& after, const std::string& text) {
  scene.insert(scene.find(after) + after.size(), text);
  return scene;
}

// A trajectory shorter than its checkpoint records (lost in a crash: only the checkpoint is
// synced) is refused, not padded with zero bytes up to the recorded length.
TEST(CliCheckpoint, AShortTrajectoryIsRefusedNotPadded) {
  const fs::path d = fresh_dir("ck_trajectory");
  std::ofstream(d / "scene.toml") << with(kScene, "checkpoint_interval = 0.05\n",
                                          "trajectory_interval = 0.05\n");
  ASSERT_EQ(
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "a").string()).exit_code,
      0);
  fs::rename(d / "a" / "checkpoint.bin.previous", d / "a" / "checkpoint.bin");
  fs::resize_file(d / "a" / "trajectory.xyz", 10);
  const Result r = run_cli("run -q --resume " + (d / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("trajectory.xyz is shorter"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(d / "a" / "trajectory.xyz"), 10u);
}

// A failure run: exit code 1, a message with what failed, where and what to try, a summary
// with status "failed" and a checkpoint of the last good state.
void expect_explained_failure(const fs::path& dir, const Result& r, const std::string& what,
                              const std::string& advice) {
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failed after strain"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("What to try"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(advice), std::string::npos) << r.output;
  const auto s = summary_of(dir);
  EXPECT_EQ(s["status"], "failed");
  EXPECT_NE(s["failure"]["error"].get<std::string>().find(what), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
}

TEST(CliFailure, TooMuchWorkIsExplainedAndCheckpointed) {
  const fs::path d = fresh_dir("fail_steps");
  std::ofstream(d / "scene.toml") << with(kScene, "[terms.friction]\nmu = 1.0\n",
                                          "[integrator]\nmax_steps = 3\n");
  const Result r =
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "a").string());
  expect_explained_failure(d / "a", r, "max_steps", "raise integrator.max_steps");
  fs::remove_all(d);
}

TEST(CliFailure, ANaNInTheRightHandSideIsExplainedAndTheLastGoodStateKept) {
  const fs::path d = fresh_dir("fail_nan");
  const fs::path scene = scene_in(d);
  const Result r = run_cli_with_fault("run " + scene.string() + " -q --out " + (d / "a").string(),
                                      "nan_rhs@0.07");
  expect_explained_failure(d / "a", r, "not finite", "stiffer");
  // The last good state is before the fault, and the run can resume from it (the fault is gone).
  const auto s = summary_of(d / "a");
  EXPECT_LT(s["failure"]["strain"].get<double>(), 0.07);
  EXPECT_GT(s["failure"]["strain"].get<double>(), 0.05);
  const Result resumed = run_cli("run -q --resume " + (d / "a").string());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(summary_of(d / "a")["status"], "complete");
  fs::remove_all(d);
}

TEST(CliFailure, TheShippingBinaryHasNoFaultHook) {
  const fs::path d = fresh_dir("no_fault_hook");
  const fs::path scene = scene_in(d);
  // The hook's value, and one the hook would refuse: the shipping `thicken` reads neither.
  for (const char* fault : {"nan_rhs@0.0", "not-a-fault"}) {
    const Result r = run_cli("run " + scene.string() + " -q --force --out " + (d / "a").string(),
                             std::string("THICKEN_FAULT=") + fault);
    EXPECT_EQ(r.exit_code, 0) << fault << "\n" << r.output;
    EXPECT_EQ(summary_of(d / "a")["status"], "complete") << fault;
  }
  fs::remove_all(d);
}

TEST(CliFailure, AFailedLinearSolveIsExplained) {
  const fs::path d = fresh_dir("fail_cg");
  std::ofstream(d / "scene.toml") << with(kScene, "[terms.friction]\nmu = 1.0\n",
                                          "[force_balance]\ncg_max_iterations = 1\n");
  const Result r =
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "a").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cg: no convergence"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cg_max_iterations"), std::string::npos) << r.output;
  fs::remove_all(d);
}

TEST(CliFailure, AnOverlapBeyondTheBoundIsExplained) {
  const fs::path d = fresh_dir("fail_overlap");
  std::ofstream(d / "scene.toml") << with(kScene, "checkpoint_interval = 0.05\n",
                                          "max_overlap = 0.001\n");
  const Result r =
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "a").string());
  expect_explained_failure(d / "a", r, "exceeds run.max_overlap", "normal_stiffness");
  fs::remove_all(d);
}

TEST(CliFailure, AFullDiskIsReportedAsSuch) {
  const fs::path d = fresh_dir("fail_disk");
  const fs::path scene = scene_in(d);
  fs::create_directories(d / "a");
  fs::create_symlink("/dev/full", d / "a" / "timeseries.csv");
  const Result r = run_cli("run " + scene.string() + " -q --force --out " + (d / "a").string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("disk is full"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("timeseries.csv"), std::string::npos) << r.output;
  // It failed before its first checkpoint: the advice is to start again, not to resume.
  EXPECT_NE(r.output.find("start the run again with --force"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("then resume"), std::string::npos) << r.output;
  fs::remove_all(d);
}

TEST(CliFailure, AnUnwritableOutputDirectoryIsReportedAsSuch) {
  const fs::path d = fresh_dir("fail_unwritable");
  const fs::path scene = scene_in(d);
  // A path below a regular file can never be created, even by root.
  std::ofstream(d / "file") << "x";
  const Result r = run_cli("run " + scene.string() + " -q --out " + (d / "file" / "out").string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cannot create output directory"), std::string::npos) << r.output;
  if (::geteuid() != 0) {
    fs::create_directories(d / "ro");
    fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const Result ro = run_cli("run " + scene.string() + " -q --out " + (d / "ro" / "out").string());
    EXPECT_NE(ro.exit_code, 0) << ro.output;
    fs::permissions(d / "ro", fs::perms::owner_all);
  }
  fs::remove_all(d);
}

}  // namespace

namespace {

// Determinism: the same scene and seed give bit-identical outputs on the same build (the
// wall-clock column and timings aside), so a resumed run can be compared with an uninterrupted
// one at all.
TEST(CliDeterminism, TheSameSceneAndSeedGiveIdenticalOutputs) {
  const fs::path d = fresh_dir("determinism");
  const fs::path scene = scene_in(d);
  for (const char* out : {"a", "b"})
    ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (d / out).string()).exit_code, 0);
  EXPECT_EQ(rows_without_wall_seconds(d / "a"), rows_without_wall_seconds(d / "b"));
  EXPECT_EQ(comparable(summary_of(d / "a")), comparable(summary_of(d / "b")));
  EXPECT_EQ(read_file(d / "a" / "final.xyz"), read_file(d / "b" / "final.xyz"));
  // A different seed is a different run: the comparison can fail.
  std::string other = kScene;
  other.replace(other.find("seed = 3"), 8, "seed = 4");
  std::ofstream(d / "other.toml") << other;
  ASSERT_EQ(
      run_cli("run " + (d / "other.toml").string() + " -q --out " + (d / "c").string()).exit_code,
      0);
  EXPECT_NE(rows_without_wall_seconds(d / "a"), rows_without_wall_seconds(d / "c"));
  fs::remove_all(d);
}

}  // namespace
