// The study scripts of tools/ on a real run: strain_blocks.py's block viscosity is the summary's
// time average over the same strains, plot_coulomb_bound.py draws a study's flow curves, and
// species_identity_table.py pairs xi = 0 at sigma with xi = 1 at sigma / alpha^2, and
// paper_findings.py measures the paper's findings from a flow curve and its analysis.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using thicken::test::fresh_dir;
using thicken::test::run_cli;

const char* kScene = R"(
[particles]
count = 80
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
[terms.friction]
[run]
strain = 0.2
output_interval = 0.01
average_from = 0.0
)";

bool have_numpy() {
  return std::system("/usr/bin/python3 -c 'import numpy' 2>/dev/null") == 0;
}

std::string tool(const std::string& name) {
  return "/usr/bin/python3 " + std::string(THICKEN_SOURCE_DIR) + "/tools/" + name + " ";
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(StudyTools, StrainBlocksGiveTheSummarysTimeAverageViscosity) {
  if (!have_numpy()) GTEST_SKIP() << "Debian's python3-numpy is not installed";
  const fs::path d = fresh_dir("strain_blocks");
  std::ofstream(d / "scene.toml") << kScene;
  ASSERT_EQ(
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "run").string()).exit_code,
      0);
  const std::string blocks = tool("strain_blocks.py") + (d / "run").string();
  ASSERT_EQ(
      std::system(
          (blocks + " --width 0.2 --csv " + (d / "whole.csv").string() + " > /dev/null").c_str()),
      0);
  ASSERT_EQ(
      std::system(
          (blocks + " --width 0.05 --csv " + (d / "four.csv").string() + " > /dev/null").c_str()),
      0);
  const auto whole = read_csv(d / "whole.csv"), four = read_csv(d / "four.csv");
  ASSERT_EQ(whole.size(), 2u);  // header and the one block [0, 0.2]
  ASSERT_EQ(four.size(), 5u);
  EXPECT_EQ(whole[0][3], "eta_r");
  std::ifstream in(d / "run" / "summary.json");
  const double eta = nlohmann::json::parse(in)["eta_r"]["mean"].get<double>();
  EXPECT_NEAR(std::stod(whole[1][3]), eta, 1e-9 * eta);
  // Four equal blocks average to the whole (equal strains per block: the same estimator).
  double sum = 0.0;
  for (std::size_t k = 1; k < four.size(); ++k) sum += std::stod(four[k][3]);
  EXPECT_LT(std::abs(sum / 4.0 - eta), 1e-9 * eta);
  EXPECT_NE(std::system((blocks + " --width 0 > /dev/null 2>&1").c_str()), 0);
}

TEST(StudyTools, PlotCoulombBoundDrawsEachCompositionsTwoBounds) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "Debian's python3-matplotlib is not installed";
  const fs::path d = fresh_dir("plot_bound");
  for (const char* bound : {"mu_fn", "mu_fn_minus_fstar"}) {
    fs::create_directories(d / (std::string("xi1_") + bound));
    std::ofstream(d / (std::string("xi1_") + bound) / "flowcurve.csv")
        << "run,control_value,eta_r,eta_r_sem,f,f_sem\nstress1,1,30,1,0.1,0.01\n"
           "stress10,10,150,5,0.9,0.01\n";
  }
  const std::string plot = tool("plot_coulomb_bound.py") + d.string() + " --out " +
                           (d / "fig").string() + " > /dev/null";
  ASSERT_EQ(std::system(plot.c_str()), 0);
  EXPECT_TRUE(fs::exists(d / "fig" / "coulomb_bound_flow_curves.png"));
}

TEST(StudyTools, SpeciesIdentityTablePairsEachStressWithSixteenTimesIt) {
  const fs::path d = fresh_dir("species_identity");
  auto summary = [&](const fs::path& dir, const char* status, double eta, double eta_sem, double f,
                     double f_sem) {
    fs::create_directories(dir);
    std::ofstream(dir / "summary.json") << nlohmann::json{
        {"status", status},
        {"eta_r", {{"mean", eta}, {"sem", eta_sem}}},
        {"f", {{"mean", f}, {"sem", f_sem}}}}.dump();
  };
  summary(d / "xi0" / "stress0.625", "complete", 130, 3, 0.87, 0.01);
  summary(d / "xi0" / "stress0.125", "stopped", 40, 1, 0.3, 0.01);    // not complete: left out
  summary(d / "xi0" / "stress0.0625", "complete", 25, 1, 0.1, 0.01);  // no partner: left out
  summary(d / "xi1" / "stress10", "complete", 134, 4, 0.86, 0.01);
  summary(d / "xi1" / "stress2", "complete", 40, 1, 0.33, 0.01);
  const std::string command = tool("species_identity_table.py") + "--xi0 " + (d / "xi0").string() +
                              " --xi1 " + (d / "xi1").string() + " --out " +
                              (d / "identity.csv").string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const auto rows = read_csv(d / "identity.csv");
  ASSERT_EQ(rows.size(), 2u);
  const auto& header = rows[0];
  auto cell = [&](const std::string& name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return std::stod(rows[1][k]);
    ADD_FAILURE() << "no column " << name;
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(cell("sigma_xi0"), 0.625);
  EXPECT_DOUBLE_EQ(cell("sigma_scaled"), 10.0);
  EXPECT_DOUBLE_EQ(cell("eta_r_xi1"), 134.0);
  EXPECT_NEAR(cell("eta_r_difference_in_sem"), -4.0 / 5.0, 1e-12);  // (130 - 134) / hypot(3, 4)
}

TEST(StudyTools, PaperFindingsInterpolateOnsetsAndPairTheSpecies) {
  const fs::path d = fresh_dir("paper_findings");
  std::ofstream(d / "flowcurve.csv")
      << "run,control_value,xi,eta_r,eta_r_sem,f,f_sem,f_11,f_11_sem,f_12,f_12_sem,f_22,f_22_sem\n"
      << "a,1,1,20,1,0.1,0.01,0,0,0,0,0.1,0.01\n"
      << "b,10,1,100,4,0.9,0.01,0,0,0,0,0.9,0.01\n"
      << "c,0.0625,0,20,1,0.1,0.01,0.1,0.01,0,0,0,0\n"
      << "d,0.625,0,103,3,0.9,0.01,0.9,0.01,0,0,0,0\n"
      << "e,0.1,0.2,20,1,0.01,0.01,0.01,0.01,0,0,0,0\n"
      << "f,1,0.2,30,1,0.3,0.01,0.05,0.01,0.2,0.01,0.05,0.01\n"
      << "g,10,0.2,40,1,0.95,0.01,0.05,0.01,0.5,0.01,0.4,0.01\n";
  std::ofstream(d / "analysis.csv")
      << "xi,eta_0,eta_m,phi_0,phi_0_error,phi_m,phi_m_error,high_plateau,rms_log_error_wc,"
         "rms_log_error_extended,kappa_11,kappa_11_error,kappa_12,kappa_12_error,kappa_22,"
         "kappa_22_error\n"
      << "0,20,103,0.68,0.01,0.57,0.01,1,0.1,0.1,,,,,,\n"
      << "0.2,20,40,0.67,0.01,0.61,0.01,1,0.4,0.2,0.7,0.1,0.3,0.1,0,0\n"
      << "1,20,100,0.68,0.01,0.57,0.01,1,0.1,0.1,,,,,,\n";
  const std::string command = tool("paper_findings.py") + d.string() + " --csv " +
                              (d / "findings.csv").string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const auto rows = read_csv(d / "findings.csv");
  ASSERT_GT(rows.size(), 10u);
  ASSERT_EQ(rows[0],
            (std::vector<std::string>{"finding", "xi", "quantity", "value", "error", "paper"}));
  auto value = [&](const std::string& xi, const std::string& quantity) {
    for (const auto& r : rows)
      if (r.size() > 3 && r[1] == xi && r[2] == quantity) return std::stod(r[3]);
    ADD_FAILURE() << "no row " << xi << ", " << quantity;
    return 0.0;
  };
  EXPECT_NEAR(value("1.0", "sigma at f = 0.5"), std::sqrt(10.0), 1e-9);  // halfway in log sigma
  EXPECT_NEAR(value("0.0", "eta_r(xi=0) / eta_r(xi=1) at 10 sigma0"), 1.03, 1e-12);
  EXPECT_NEAR(value("0.0", "eta_r difference in errors at 10 sigma0"), 3.0 / 5.0, 1e-12);
  // f_12 reaches a tenth of its 0.5 at 0.05, a quarter of the way from 0.1 to 1 sigma0.
  EXPECT_NEAR(value("0.2", "onset of f_12 (a tenth of f_12^inf) in sigma0"),
              0.1 * std::pow(10.0, 0.25), 1e-9);
  EXPECT_NEAR(value("0.2", "kappa_11 fitted"), 0.7, 1e-12);
  EXPECT_NEAR(value("0.2", "eta_m / eta_0"), 2.0, 1e-12);
}

TEST(StudyTools, PlotFlowCurvesNamesLognormalCurvesByTheirPolydispersity) {
  if (!have_numpy()) GTEST_SKIP() << "Debian's python3-numpy is not installed";
  const fs::path d = fresh_dir("plot_polydisperse");
  std::ofstream(d / "flowcurve.csv")
      << "run,xi,polydispersity,sigma,eta_r,eta_r_sem,f,f_sem,f_11,f_12,f_22\n"
      << "a,0.31,0.2,1,20,1,0.1,0.01,0.05,0.04,0.01\n"
      << "b,0.31,0.2,10,60,3,0.8,0.01,0.3,0.4,0.1\n"
      << "c,0.47,0.05,1,21,1,0.1,0.01,0.03,0.05,0.02\n"
      << "d,0.47,0.05,10,90,4,0.85,0.01,0.2,0.4,0.25\n";
  const std::string plot =
      tool("plot_flow_curves.py") + d.string() + " --out " + (d / "fig").string() + " > /dev/null";
  ASSERT_EQ(std::system(plot.c_str()), 0);
  std::ifstream svg(d / "fig" / "flow_curves.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("polydispersity = 0.2"), std::string::npos);
  EXPECT_NE(text.find("polydispersity = 0.05"), std::string::npos);
  EXPECT_EQ(text.find("xi = 0.31"), std::string::npos);
}

TEST(StudyTools, MergeFlowcurvesLetsTheLaterReplacementWinAndKeepsTheRest) {
  const fs::path d = fresh_dir("merge_flowcurves");
  std::ofstream(d / "base.csv") << "run,eta_r\na,1\nb,2\nc,3\n";
  std::ofstream(d / "first.csv") << "run,eta_r,f\nb,20,0.2\n";
  std::ofstream(d / "second.csv") << "run,eta_r,f\nc,30,0.3\nb,200,0.4\nd,4,0.5\n";
  const std::string command = tool("merge_flowcurves.py") + (d / "base.csv").string() + " " +
                              (d / "first.csv").string() + " " + (d / "second.csv").string() + " " +
                              (d / "merged.csv").string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const auto rows = read_csv(d / "merged.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"run", "eta_r", "f"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"a", "1"}));  // f left empty
  EXPECT_EQ(rows[2], (std::vector<std::string>{"b", "200", "0.4"}));
  EXPECT_EQ(rows[3], (std::vector<std::string>{"c", "30", "0.3"}));
  EXPECT_EQ(rows[4], (std::vector<std::string>{"d", "4", "0.5"}));
  // An existing OUT is never overwritten.
  EXPECT_NE(std::system((command + " 2>&1").c_str()), 0);
  EXPECT_EQ(read_csv(d / "merged.csv").size(), 5u);
}

}  // namespace
