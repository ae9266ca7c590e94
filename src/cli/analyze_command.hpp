#pragma once
// `thicken analyze FLOWCURVE.csv [--out DIR] [--experiment EXP.csv --lambda L]`: the Wyart-Cates
// and extended-WC analysis of a flow curve, per composition (rheology/wyart_cates_fit).
#include <CLI/CLI.hpp>

#include <string>

namespace thicken::cli {

struct AnalyzeArguments {
  std::string flow_curve;
  std::string out;  // default: FLOWCURVE.csv's directory
  std::string experiment;
  double lambda = 0.89;
  int bootstrap = 200;
};

CLI::App* add_analyze_command(CLI::App& app, AnalyzeArguments& args);
int analyze_command(const AnalyzeArguments& args);

}  // namespace thicken::cli
