// The `thicken run` command end to end on a tiny scene: outputs, refusals, exit codes.
#include <gtest/gtest.h>

#include "support/cli_runner.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using thicken::test::fresh_dir;
using thicken::test::Result;
using thicken::test::run_cli;

const char* kTinyScene = R"(
[particles]
count = 80
volume_fraction = 0.4
size_ratio = 0.5
small_fraction = 0.5
seed = 3

[control]
mode = "rate"
shear_rate = 1.0

[terms.stokes_drag]
[terms.contact_spring]
normal_stiffness = 1000

[run]
strain = 0.2
output_interval = 0.02
average_from = 0.1
average_to = 0.2
trajectory_interval = 0.1
)";

fs::path write_scene(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "scene.toml";
  std::ofstream(p) << text;
  return p;
}

TEST(CliRun, WritesTimeseriesSummaryFinalConfigurationAndTrajectory) {
  const fs::path dir = fresh_dir("outputs");
  const fs::path scene = write_scene(dir, kTinyScene);
  const Result r = run_cli("run " + scene.string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("results in"), std::string::npos);

  std::ifstream ts(dir / "out" / "timeseries.csv");
  std::string header;
  std::getline(ts, header);
  for (const char* col :
       {"strain", "time", "shear_rate", "sigma_xz", "sigma_xz_solvent", "sigma_xz_contact_normal",
        "eta_r", "N1", "N2", "pressure", "Z", "largest_overlap", "steps", "rhs_evals"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  int rows = 0;
  // The window's viscosity from the rows themselves: per output interval, the mean stress over
  // the strain per time, averaged over the intervals of [0.1, 0.2].
  std::vector<double> strain, time, sigma;
  for (std::string line; std::getline(ts, line);) {
    ++rows;
    std::stringstream cells(line);
    std::string c[4];
    for (auto& s : c) std::getline(cells, s, ',');
    if (std::stod(c[0]) < 0.1 - 1e-9) continue;
    strain.push_back(std::stod(c[0]));
    time.push_back(std::stod(c[1]));
    sigma.push_back(std::stod(c[3]));
  }
  EXPECT_EQ(rows, 11);  // strain 0, 0.02, ..., 0.2
  ASSERT_EQ(strain.size(), 6u);
  double eta_sum = 0.0;
  for (std::size_t k = 0; k + 1 < strain.size(); ++k)
    eta_sum +=
        0.5 * (sigma[k] + sigma[k + 1]) * (time[k + 1] - time[k]) / (strain[k + 1] - strain[k]);
  const double eta_rows = eta_sum / static_cast<double>(strain.size() - 1);

  nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  EXPECT_TRUE(summary["eta_r"]["sem"].is_number());
  const double eta = summary["eta_r"]["mean"].get<double>();
  EXPECT_NEAR(eta, eta_rows, 1e-6 * eta_rows);
  EXPECT_GT(eta, 1.0);  // contacts add to the solvent's 1
  EXPECT_GT(summary["solver"]["steps"].get<long>(), 0);
  EXPECT_GT(summary["solver"]["rhs_evals"].get<long>(), 0);
  EXPECT_TRUE(summary["wall_seconds"].is_number());
  EXPECT_TRUE(summary["version"].is_string());
  EXPECT_EQ(summary["scene"]["particles"]["count"], 80);
  EXPECT_NEAR(summary["final_strain"].get<double>(), 0.2, 1e-12);

  EXPECT_TRUE(fs::exists(dir / "out" / "final.xyz"));
  std::ifstream traj(dir / "out" / "trajectory.xyz");
  int frames = 0;
  for (std::string line; std::getline(traj, line);) frames += line.rfind("Lattice=", 0) == 0;
  EXPECT_EQ(frames, 3);  // strain 0, 0.1, 0.2
  fs::remove_all(dir);
}

TEST(CliRun, RestartsFromItsFinalConfiguration) {
  const fs::path dir = fresh_dir("restart");
  const fs::path scene = write_scene(dir, kTinyScene);
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (dir / "a").string()).exit_code, 0);
  std::string text = kTinyScene;
  const auto begin = text.find("[particles]"), end = text.find("[control]");
  text.replace(begin, end - begin, "[particles]\nfile = \"a/final.xyz\"\n\n");
  const fs::path scene2 = dir / "continue.toml";
  std::ofstream(scene2) << text;
  const Result r = run_cli("run " + scene2.string() + " -q --out " + (dir / "b").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "b" / "summary.json"));
  EXPECT_NEAR(summary["final_strain"].get<double>(), 0.4, 1e-12);
  // The file's composition is reported (the flow curve's xi and phi of a run from a file).
  const auto& start = summary["initial_configuration"];
  const double small = start["small_count"].get<double>(),
               large = start["large_count"].get<double>();
  EXPECT_EQ(small + large, 80.0);
  EXPECT_NEAR(start["small_fraction"].get<double>(), small / (small + 8.0 * large), 1e-12);
  EXPECT_NEAR(start["volume_fraction"].get<double>(), 0.4, 1e-9);

  // The same start with its second sphere moved onto the first is refused before any work.
  std::ifstream in(dir / "a" / "final.xyz");
  std::ostringstream damaged;
  std::string line, first;
  for (int k = 0; std::getline(in, line); ++k) {
    if (k == 2) first = line;
    damaged << (k == 3 ? first : line) << '\n';
  }
  in.close();
  std::ofstream(dir / "a" / "final.xyz") << damaged.str();
  const Result overlapping =
      run_cli("run " + scene2.string() + " -q --out " + (dir / "c").string());
  EXPECT_EQ(overlapping.exit_code, 2) << overlapping.output;
  EXPECT_NE(overlapping.output.find("particles.file"), std::string::npos) << overlapping.output;
  EXPECT_NE(overlapping.output.find("run.max_overlap"), std::string::npos) << overlapping.output;
  EXPECT_FALSE(fs::exists(dir / "c"));  // nothing left behind, not even the directory
  fs::remove_all(dir);
}

TEST(CliRun, PolydisperseScenesRunAndABadDistributionExitsWith2) {
  const fs::path dir = fresh_dir("polydisperse");
  const std::string bidisperse = "size_ratio = 0.5\nsmall_fraction = 0.5";
  std::string text = kTinyScene;
  text.replace(text.find(bidisperse), bidisperse.size(),
               "polydispersity = 0.2\nsize_class_edges = [0, 1, 10]");
  const fs::path scene = write_scene(dir, text);
  const Result r = run_cli("run " + scene.string() + " -q --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  const auto& start = summary["initial_configuration"];
  EXPECT_NEAR(start["polydispersity"].get<double>(), 0.2, 0.05);
  EXPECT_GT(start["large_count"].get<int>(), 10);  // radius >= 1: about half of them
  EXPECT_GT(start["small_count"].get<int>(), 10);
  EXPECT_EQ(summary["scene"]["particles"]["polydispersity"], 0.2);
  // The final configuration keeps each sphere's class for a run that continues from it.
  std::ifstream final_xyz(dir / "out" / "final.xyz");
  std::string line;
  int large = 0;
  for (int k = 0; std::getline(final_xyz, line); ++k) large += k >= 2 && line.rfind("1 ", 0) == 0;
  EXPECT_EQ(large, start["large_count"].get<int>());

  std::ofstream(dir / "empty.txt") << "# no radii\n";
  std::string bad = kTinyScene;
  bad.replace(bad.find("count = 80\n"), 11, "");
  bad.replace(bad.find(bidisperse), bidisperse.size(), "radii_file = \"empty.txt\"");
  const Result refused =
      run_cli("run " + write_scene(dir, bad).string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("particles.radii_file"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("holds none"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "bad"));
  fs::remove_all(dir);
}

TEST(CliRun, AStartThatCannotBeBuiltLeavesNoDirectory) {
  // phi = 0.73 of equal spheres: the relaxation cannot remove the overlaps (it gives up after
  // its sweeps, about a second).
  const fs::path dir = fresh_dir("unbuildable_start");
  std::string text = kTinyScene;
  const std::string particles =
      "count = 80\nvolume_fraction = 0.4\nsize_ratio = 0.5\nsmall_fraction = 0.5";
  text.replace(text.find(particles), particles.size(),
               "count = 300\nvolume_fraction = 0.73\nsmall_fraction = 1.0");
  const Result r =
      run_cli("run " + write_scene(dir, text).string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did not converge"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a directory holding only the lock was left";
  fs::remove_all(dir);
}

TEST(CliRun, ExistingOutputIsNeverOverwrittenUnlessForced) {
  const fs::path dir = fresh_dir("force");
  const fs::path scene = write_scene(dir, kTinyScene);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "timeseries.csv") << "precious\n";
  const Result refused = run_cli("run " + scene.string() + " --out " + out.string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  std::ifstream kept(out / "timeseries.csv");
  std::string line;
  std::getline(kept, line);
  EXPECT_EQ(line, "precious");
  // Forced, the earlier run's outputs go, even those the new run does not write; other files stay.
  std::ofstream(out / "summary.json.partial") << "old";
  std::ofstream(out / "contacts_3.csv") << "old";
  std::ofstream(out / "notes.txt") << "mine";
  std::string no_trajectory = kTinyScene;
  no_trajectory.erase(no_trajectory.find("trajectory_interval"));
  const fs::path plain = dir / "plain.toml";
  std::ofstream(plain) << no_trajectory;
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --force --out " + out.string()).exit_code, 0);
  EXPECT_TRUE(fs::exists(out / "trajectory.xyz"));
  const Result forced = run_cli("run " + plain.string() + " -q --force --out " + out.string());
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_FALSE(fs::exists(out / "trajectory.xyz"));
  EXPECT_FALSE(fs::exists(out / "summary.json.partial"));
  EXPECT_FALSE(fs::exists(out / "contacts_3.csv"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  fs::remove_all(dir);
}

TEST(CliRun, ForceReadsTheStartBeforeClearingTheDirectoryThatHoldsIt) {
  // A run continued into its own directory with --force: the old final.xyz is its start, and was
  // once deleted before it was read.
  const fs::path dir = fresh_dir("force_own_start");
  const fs::path scene = write_scene(dir, kTinyScene);
  ASSERT_EQ(run_cli("run " + scene.string() + " -q --out " + (dir / "a").string()).exit_code, 0);
  std::string text = kTinyScene;
  const auto begin = text.find("[particles]"), end = text.find("[control]");
  text.replace(begin, end - begin, "[particles]\nfile = \"a/final.xyz\"\n\n");
  const fs::path again = dir / "again.toml";
  std::ofstream(again) << text;
  const Result r = run_cli("run " + again.string() + " -q --force --out " + (dir / "a").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "a" / "summary.json"));
  EXPECT_NEAR(summary["final_strain"].get<double>(), 0.4, 1e-12);  // 0.2 on from the first run
  fs::remove_all(dir);
}

TEST(CliRun, ResumeOrStartTellsAChangedRadiiFileFromTheSameScene) {
  // The scene text names the radii file, not its radii: a run of the same text after the file
  // changed is another run, and must not be taken for the complete one.
  const fs::path dir = fresh_dir("radii_file_changed");
  std::string radii;
  for (int k = 0; k < 80; ++k) radii += (k % 2 ? "1.1\n" : "0.9\n");
  std::ofstream(dir / "radii.txt") << radii;
  const std::string bidisperse =
      "count = 80\nvolume_fraction = 0.4\nsize_ratio = 0.5\nsmall_fraction = 0.5";
  std::string text = kTinyScene;
  text.replace(text.find(bidisperse), bidisperse.size(),
               "volume_fraction = 0.4\nradii_file = \"radii.txt\"");
  const fs::path scene = write_scene(dir, text);
  const std::string command =
      "run " + scene.string() + " -q --resume-or-start --out " + (dir / "out").string();
  ASSERT_EQ(run_cli(command).exit_code, 0);
  const Result same = run_cli(command);
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_EQ(same.output.find("afresh"), std::string::npos) << same.output;  // complete: kept
  std::ofstream(dir / "radii.txt") << "0.8\n" << radii.substr(4);
  const Result changed = run_cli(command);
  EXPECT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_NE(changed.output.find("afresh: its checkpoint's radii are not the scene's"),
            std::string::npos)
      << changed.output;
  std::ifstream final_xyz(dir / "out" / "final.xyz");
  std::string line;
  std::getline(final_xyz, line);
  std::getline(final_xyz, line);
  std::getline(final_xyz, line);  // the first sphere
  EXPECT_EQ(line.substr(line.rfind(' ') + 1), "0.8") << line;
  fs::remove_all(dir);
}

TEST(CliRun, BadSceneIsRefusedWithTheKeyAndExitCode2BeforeAnyOutput) {
  const fs::path dir = fresh_dir("bad");
  std::string text = kTinyScene;
  text.replace(text.find("volume_fraction = 0.4"), 21, "volume_fraction = 1.2");
  const fs::path scene = write_scene(dir, text);
  const Result r = run_cli("run " + scene.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("particles.volume_fraction"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1.2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const Result missing =
      run_cli("run " + (dir / "nope.toml").string() + " --out " + (dir / "o").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("nope.toml"), std::string::npos) << missing.output;
  // Misused command lines name what is wrong, with exit code 2.
  const Result empty_out = run_cli("run " + scene.string() + " --out \"\"");
  EXPECT_EQ(empty_out.exit_code, 2) << empty_out.output;
  EXPECT_NE(empty_out.output.find("--out = \"\""), std::string::npos) << empty_out.output;
  const Result unknown = run_cli("frobnicate");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("\"frobnicate\" is not a subcommand"), std::string::npos)
      << unknown.output;
  // A directory given as the start file is named as such.
  std::string from_dir = kTinyScene;
  const auto begin = from_dir.find("[particles]"), end = from_dir.find("[control]");
  from_dir.replace(begin, end - begin, "[particles]\nfile = \"" + dir.string() + "\"\n\n");
  const Result directory =
      run_cli("run " + write_scene(dir, from_dir).string() + " --out " + (dir / "d").string());
  EXPECT_EQ(directory.exit_code, 2) << directory.output;
  EXPECT_NE(directory.output.find("(this is a directory)"), std::string::npos) << directory.output;
  EXPECT_FALSE(fs::exists(dir / "d"));
  fs::remove_all(dir);
}

TEST(CliRun, FrictionalRunReportsFractionsEventsAndContactSnapshots) {
  const fs::path dir = fresh_dir("friction");
  std::string text = kTinyScene;
  text.replace(text.find("shear_rate = 1.0"), 16, "shear_rate = 5.0");
  text.replace(text.find("[run]"), 5,
               "[terms.friction]\nmu = 1.0\ncritical_load = 0.2\n\n[run]\ncontact_strains = [0.1]");
  const fs::path scene = write_scene(dir, text);
  const Result r = run_cli("run " + scene.string() + " -q --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output << text;
  std::ifstream ts(dir / "out" / "timeseries.csv");
  std::string header;
  std::getline(ts, header);
  for (const char* col :
       {"sigma_xz_contact_tangential", "contacts_11", "contacts_12", "contacts_22", "frictional_11",
        "f", "f_11", "f_12", "f_22", "sliding_fraction"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  ASSERT_TRUE(summary.contains("events")) << summary.dump(2);
  EXPECT_GT(summary["events"]["friction_on"].get<long>(), 0);  // contacts loaded above F*
  EXPECT_TRUE(summary["f"]["mean"].is_number());
  std::ifstream contacts(dir / "out" / "contacts_0.csv");
  ASSERT_TRUE(contacts.good());
  std::string line;
  std::getline(contacts, line);
  EXPECT_EQ(line.rfind("strain,i,j,type,gap,normal_force", 0), 0u) << line;
  int rows = 0;
  while (std::getline(contacts, line)) ++rows;
  EXPECT_GT(rows, 0);
  fs::remove_all(dir);
}

TEST(CliRun, StressControlledLubricatedRunHoldsTheStressAtEveryOutput) {
  const fs::path dir = fresh_dir("stress");
  std::string text = kTinyScene;
  text.replace(text.find("mode = \"rate\"\nshear_rate = 1.0"), 30,
               "mode = \"stress\"\nshear_stress = 2.0");
  text.replace(text.find("[terms.contact_spring]"), 22,
               "[terms.lubrication]\n[force_balance]\nsolver = \"cg\"\n[terms.contact_spring]");
  text.replace(text.find("strain = 0.2"), 12, "strain = 0.05");
  text.replace(text.find("count = 80"), 10, "count = 120");  // box wide enough for the cutoff
  text.replace(text.find("output_interval = 0.02"), 22, "output_interval = 0.01");
  text.replace(text.find("average_from = 0.1"), 18, "average_from = 0.0");
  text.replace(text.find("average_to = 0.2"), 16, "average_to = 0.05");
  const fs::path scene = write_scene(dir, text);
  const Result r = run_cli("run " + scene.string() + " -q --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output << text;
  std::ifstream ts(dir / "out" / "timeseries.csv");
  std::string header, line;
  std::getline(ts, header);
  EXPECT_NE(header.find("sigma_xz_hydrodynamic"), std::string::npos) << header;
  int rows = 0;
  double first_strain = 0.0, first_time = 0.0, last_strain = 0.0, last_time = 0.0;
  while (std::getline(ts, line)) {
    std::stringstream cells(line);
    std::string strain, time, rate, sigma;
    std::getline(cells, strain, ',');
    std::getline(cells, time, ',');
    std::getline(cells, rate, ',');
    std::getline(cells, sigma, ',');
    EXPECT_NEAR(std::stod(sigma), 2.0, 1e-10) << line;
    EXPECT_GT(std::stod(rate), 0.0) << line;
    if (rows++ == 0) first_strain = std::stod(strain), first_time = std::stod(time);
    last_strain = std::stod(strain), last_time = std::stod(time);
  }
  EXPECT_EQ(rows, 6);
  nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  // The window's viscosity and rate are time averages: the stress over strain per time.
  const double rate = (last_strain - first_strain) / (last_time - first_time);
  EXPECT_NEAR(summary["shear_rate"]["mean"].get<double>(), rate, 1e-12 * rate);
  EXPECT_NEAR(summary["eta_r"]["mean"].get<double>(), 2.0 / rate, 1e-6 * 2.0 / rate);
  EXPECT_EQ(summary["force_balance"]["solver"], "cg");
  EXPECT_GT(summary["force_balance"]["matrix_setups"].get<long>(), 0);
  EXPECT_GE(summary["force_balance"]["factorizations"].get<long>(), 1);  // the lagged factor
  EXPECT_LE(summary["force_balance"]["factorizations"].get<long>(),
            summary["force_balance"]["matrix_setups"].get<long>());
  EXPECT_NEAR(summary["final_strain"].get<double>(), 0.05, 1e-12);
  fs::remove_all(dir);
}

}  // namespace
