#include "thicken/io/flow_curve_file.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "thicken/core/error.hpp"

namespace thicken {
namespace {

const std::string header = "sigma,xi,phi,eta_r,f\n";

TEST(FlowCurveFile, ParsesTheRequiredColumnsAndSkipsComments) {
  const auto points =
      parse_flow_curve("# a comment\n" + header + "0.5,0.2,0.53,20,0.1\n", "flowcurve.csv");
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].sigma, 0.5);
  EXPECT_EQ(points[0].xi, 0.2);
  EXPECT_EQ(points[0].eta_r, 20.0);
  EXPECT_EQ(points[0].f_sem, 0.0);  // optional column absent
}

TEST(FlowCurveFile, ReadsTheFrictionalContactStressOfEachType) {
  // Normal part of the frictional contacts plus the tangential part, errors in quadrature.
  const std::string text =
      "sigma,xi,phi,eta_r,f,sigma_xz_contact_normal_frictional_11,"
      "sigma_xz_contact_normal_frictional_11_sem,sigma_xz_contact_tangential_11,"
      "sigma_xz_contact_tangential_11_sem,sigma_xz_contact_normal_frictional_22\n"
      "10,0.2,0.53,60,0.9,3,0.3,1,0.4,2\n";
  const auto points = parse_flow_curve(text, "flowcurve.csv");
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].frictional_stress[0], 4.0);
  EXPECT_NEAR(points[0].frictional_stress_sem[0], 0.5, 1e-15);
  EXPECT_EQ(points[0].frictional_stress[1], 0.0);  // no columns of type 12
  EXPECT_EQ(points[0].frictional_stress[2], 2.0);
}

// Found by review while writing the fuzz target: from_chars reads "nan" and "inf",
// which passed as numbers; a NaN xi or phi then broke the ordered maps of the analysis.
TEST(FlowCurveFile, NanAndInfinityAreRefusedWithTheirLineAndColumn) {
  for (const std::string row : {"0.5,nan,0.53,20,0.1", "inf,0,0.53,20,0.1", "0.5,0,-inf,20,0.1"}) {
    try {
      parse_flow_curve(header + row + "\n", "flowcurve.csv");
      ADD_FAILURE() << "accepted: " << row;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("flowcurve.csv, line 2, column "), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("is not allowed: a finite number"), std::string::npos)
          << e.what();
    }
  }
}

// Values no run can give are refused with their column, before the fits turn them into NaN
// (eta_r <= 1 made phi_0 = nan) or into weights.
TEST(FlowCurveFile, ValuesOutsideTheirRangeAreRefusedWithTheirColumn) {
  const std::string full = "sigma,xi,phi,eta_r,eta_r_sem,f,f_sem,f_11,f_11_sem\n";
  const std::pair<std::string, std::string> cases[] = {
      {"0.5,0.2,0.53,0.9,1,0.1,0.01,0.05,0.01", "column eta_r"},
      {"0.5,7,0.53,20,1,0.1,0.01,0.05,0.01", "column xi"},
      {"0.5,0.2,0,20,1,0.1,0.01,0.05,0.01", "column phi"},
      {"0.5,0.2,1.2,20,1,0.1,0.01,0.05,0.01", "column phi"},
      {"0.5,0.2,0.53,20,1,-0.1,0.01,0.05,0.01", "column f"},
      {"0.5,0.2,0.53,20,1,1.5,0.01,0.05,0.01", "column f"},
      {"0.5,0.2,0.53,20,-1,0.1,0.01,0.05,0.01", "column eta_r_sem"},
      {"0.5,0.2,0.53,20,1,0.1,-0.01,0.05,0.01", "column f_sem"},
      {"0.5,0.2,0.53,20,1,0.1,0.01,1.05,0.01", "column f_11"},
      {"0.5,0.2,0.53,20,1,0.1,0.01,0.05,-0.01", "column f_11_sem"}};
  for (const auto& [row, column] : cases) {
    try {
      parse_flow_curve(full + row + "\n", "flowcurve.csv");
      ADD_FAILURE() << "accepted: " << row;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("line 2, " + column + " = "), std::string::npos)
          << row << ": " << e.what();
    }
  }
  EXPECT_EQ(parse_flow_curve(full + "0.5,0.2,0.53,20,1,0.1,0.01,0.05,0.01\n", "f.csv").size(), 1u);
  EXPECT_THROW(parse_flow_curve(full, "flowcurve.csv"), InputError);  // a header only
}

// A run from a file has no generator keys in its scene: its xi and phi are the file's, from the
// summary's initial_configuration, and it reads back as a point of that composition.
TEST(FlowCurveFile, ARunFromAFileTakesItsCompositionFromTheStart) {
  nlohmann::json summary = {
      {"status", "complete"},
      {"scene",
       {{"control", {{"mode", "stress"}, {"shear_stress", 2.0}}},
        {"particles", {{"file", "start.xyz"}}}}},
      {"initial_configuration", {{"small_fraction", 0.2}, {"volume_fraction", 0.53}}},
      {"sigma_xz", {{"mean", 2.0}, {"sem", 0.0}}},
      {"eta_r", {{"mean", 50.0}, {"sem", 1.0}}},
      {"f", {{"mean", 0.3}, {"sem", 0.01}}}};
  const auto path = std::filesystem::temp_directory_path() / "thicken_flowcurve_from_file.csv";
  write_flow_curve(path, {{"stress2", run_summary_from_json(summary)}});
  const auto points = read_flow_curve(path);
  std::filesystem::remove(path);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].xi, 0.2);
  EXPECT_EQ(points[0].phi, 0.53);
  EXPECT_EQ(points[0].eta_r, 50.0);
}

TEST(CsvNumber, EachKindOfCellAcceptsWhatItNamesAndNoMore) {
  const CsvTable t = parse_csv("a,b,c,d\n1.5,nan,inf,\n", "timeseries.csv");
  EXPECT_EQ(csv_number(t, "timeseries.csv", 0, 0), 1.5);
  EXPECT_THROW(csv_number(t, "timeseries.csv", 0, 1), InputError);
  EXPECT_TRUE(std::isnan(csv_number(t, "timeseries.csv", 0, 1, CsvCell::any_number)));
  EXPECT_TRUE(std::isinf(csv_number(t, "timeseries.csv", 0, 2, CsvCell::any_number)));
  EXPECT_THROW(csv_number(t, "timeseries.csv", 0, 2, CsvCell::finite_or_empty), InputError);
  EXPECT_TRUE(std::isnan(csv_number(t, "timeseries.csv", 0, 3, CsvCell::finite_or_empty)));
  EXPECT_THROW(csv_number(t, "timeseries.csv", 0, 3, CsvCell::any_number), InputError);
}

TEST(FlowCurveFile, RowsOfTheWrongWidthNameTheirLine) {
  try {
    parse_csv("a,b\n1,2\n1,2,3\n", "t.csv");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv, line 3: 3 cells, the header has 2"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace thicken
