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

}  // namespace
