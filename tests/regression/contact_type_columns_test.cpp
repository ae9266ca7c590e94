// The contact-type columns of a whole run (M9): at every output each part's three types sum to
// its total to round-off, Z_11 + Z_12 + Z_22 = Z, a frictional share is at most its part in
// magnitude on average, and the summary and flow curve carry their window means.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"
#include "thicken/io/flow_curve_file.hpp"

namespace {

namespace fs = std::filesystem;
using thicken::test::fresh_dir;
using thicken::test::run_cli;

const char* kScene = R"(
[particles]
count = 120
volume_fraction = 0.5
size_ratio = 0.5
small_fraction = 0.5
seed = 4
[control]
mode = "stress"
shear_stress = 10.0
[terms.stokes_drag]
[terms.contact_spring]
normal_stiffness = 1000
[terms.lubrication]
[terms.friction]
critical_load = 0.2
[run]
strain = 0.2
output_interval = 0.01
average_from = 0.1
)";

TEST(ContactTypeColumns, EachPartsTypesSumToItsTotalAtEveryOutput) {
  const fs::path d = fresh_dir("contact_type_columns");
  std::ofstream(d / "scene.toml") << kScene;
  ASSERT_EQ(
      run_cli("run " + (d / "scene.toml").string() + " -q --out " + (d / "run").string()).exit_code,
      0);
  const thicken::CsvTable table = thicken::read_csv(d / "run" / "timeseries.csv");
  ASSERT_GT(table.rows.size(), 10u);
  auto column = [&](const std::string& name) {
    const int k = table.column(name);
    EXPECT_GE(k, 0) << name;
    std::vector<double> v;
    for (const auto& row : table.rows) v.push_back(k >= 0 ? std::stod(row[k]) : 0.0);
    return v;
  };
  for (const std::string quantity : {"sigma_xz", "pressure"})
    for (const std::string part : {"contact_normal", "hydrodynamic", "contact_tangential"}) {
      if (quantity == "pressure") continue;  // the totals' pressures are not columns
      const auto total = column(quantity + "_" + part);
      const auto a = column(quantity + "_" + part + "_11"),
                 b = column(quantity + "_" + part + "_12"),
                 c = column(quantity + "_" + part + "_22");
      double largest = 0.0;
      for (double x : total) largest = std::max(largest, std::abs(x));
      ASSERT_GT(largest, 0.0) << part;
      for (std::size_t r = 0; r < total.size(); ++r)
        EXPECT_NEAR(a[r] + b[r] + c[r], total[r], 1e-12 * largest) << part << " row " << r;
    }
  const auto z = column("Z"), z11 = column("Z_11"), z12 = column("Z_12"), z22 = column("Z_22");
  for (std::size_t r = 0; r < z.size(); ++r) EXPECT_NEAR(z11[r] + z12[r] + z22[r], z[r], 1e-12);
  // A share is a part of its type's sum over contacts of one sign: on average no larger.
  for (const std::string type : {"11", "12", "22"}) {
    const auto all = column("sigma_xz_contact_normal_" + type);
    const auto share = column("sigma_xz_contact_normal_frictional_" + type);
    double sum_all = 0.0, sum_share = 0.0;
    for (std::size_t r = 0; r < all.size(); ++r) {
      sum_all += all[r];
      sum_share += share[r];
    }
    EXPECT_LE(std::abs(sum_share), std::abs(sum_all) * (1.0 + 1e-12)) << type;
  }
  std::ifstream in(d / "run" / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  for (const char* key : {"Z_12", "fabric_xz_11", "sigma_xz_contact_tangential_22",
                          "sigma_xz_contact_normal_frictional_11"})
    EXPECT_TRUE(summary.contains(key) && summary[key].contains("mean")) << key;
  EXPECT_LT(summary["fabric_xz_12"]["mean"].get<double>(), 0.0)
      << "contacts lie along the compressional axis of shear: n_x n_z < 0";
}

TEST(ContactTypeColumns, ThreeSizeClassesGiveSixTypesFromTheRunToTheAnalysis) {
  const fs::path d = fresh_dir("contact_type_columns_three_classes");
  std::string scene = kScene;
  const std::string bidisperse = "size_ratio = 0.5\nsmall_fraction = 0.5";
  scene.replace(scene.find(bidisperse), bidisperse.size(),
                "polydispersity = 0.2\nsize_class_edges = [0, 0.9, 1.1, 10]");
  scene.replace(scene.find("count = 120"), 11, "count = 300");
  std::ofstream(d / "scene.toml") << scene;
  std::ofstream(d / "sweep.toml") << "base = \"scene.toml\"\ndirectory = \"runs\"\njobs = 2\n"
                                     "[vary]\nshear_stress = [3, 30]\n";
  const auto swept = run_cli("sweep " + (d / "sweep.toml").string());
  ASSERT_EQ(swept.exit_code, 0) << swept.output;
  const thicken::CsvTable table =
      thicken::read_csv(d / "runs" / "runs" / "stress30" / "timeseries.csv");
  ASSERT_GT(table.rows.size(), 10u);
  const std::vector<std::string> types = {"11", "12", "22", "13", "23", "33"};
  for (const std::string& part : {std::string("contact_normal"), std::string("hydrodynamic")}) {
    const int total = table.column("sigma_xz_" + part);
    ASSERT_GE(total, 0) << part;
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      double sum = 0.0;
      for (const auto& t : types) {
        const int k = table.column("sigma_xz_" + part + "_" + t);
        ASSERT_GE(k, 0) << part << t;
        sum += std::stod(table.rows[r][k]);
      }
      const double expected = std::stod(table.rows[r][total]);
      EXPECT_NEAR(sum, expected, 1e-12 * std::max(1.0, std::abs(expected))) << part << r;
    }
  }
  EXPECT_LT(table.column("Z_14"), 0);  // three classes: no fourth label
  const thicken::CsvTable curve = thicken::read_csv(d / "runs" / "flowcurve.csv");
  for (const auto& t : types)
    for (const std::string prefix : {"f_", "Z_", "fabric_xz_", "sigma_xz_contact_tangential_"})
      EXPECT_GE(curve.column(prefix + t), 0) << prefix + t;
  const auto analyzed = run_cli("analyze " + (d / "runs" / "flowcurve.csv").string() +
                                " --bootstrap 0 --out " + (d / "analysis").string());
  ASSERT_EQ(analyzed.exit_code, 0) << analyzed.output;
  EXPECT_NE(analyzed.output.find("kappa (11,12,22,13,23,33)"), std::string::npos)
      << analyzed.output;
  const auto analysis = nlohmann::json::parse(std::ifstream(d / "analysis" / "analysis.json"));
  ASSERT_EQ(analysis.size(), 1u);
  double sum = 0.0;
  for (const auto& t : types) {
    ASSERT_TRUE(analysis[0]["kappa"].contains(t)) << t;
    sum += analysis[0]["kappa"][t].get<double>();
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  const thicken::CsvTable fits = thicken::read_csv(d / "analysis" / "analysis.csv");
  for (const std::string column : {"kappa_33", "kappa_predicted_13_error", "f_inf_23"})
    EXPECT_GE(fits.column(column), 0) << column;
  fs::remove_all(d);
}

}  // namespace
