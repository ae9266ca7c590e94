#include "analyze_command.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "thicken/core/error.hpp"
#include "thicken/io/flow_curve_file.hpp"
#include "thicken/io/number_text.hpp"
#include "thicken/rheology/wyart_cates_fit.hpp"

namespace thicken::cli {
namespace {

namespace fs = std::filesystem;

nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}
std::string cell(double x) {
  return std::isfinite(x) ? exact_text(x) : "";
}
nlohmann::json by_type(const ByContactType& v) {
  return {{"11", number(v[0])}, {"12", number(v[1])}, {"22", number(v[2])}};
}

// Groups by (xi, phi), in increasing xi then phi.
std::map<std::pair<double, double>, std::vector<FlowCurvePoint>> by_composition(
    const std::vector<FlowCurvePoint>& points) {
  std::map<std::pair<double, double>, std::vector<FlowCurvePoint>> groups;
  for (const auto& p : points) groups[{p.xi, p.phi}].push_back(p);
  return groups;
}

void write_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw Error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

int analyze_experiment(const AnalyzeArguments& args, const std::vector<FlowCurvePoint>& simulated,
                       const fs::path& out_dir) {
  const fs::path path = args.experiment;
  const CsvTable t = read_csv(path);
  const char* needed[] = {"xi", "phi", "sigma_pa", "eta_r"};
  int column[4];
  for (int k = 0; k < 4; ++k) {
    column[k] = t.column(needed[k]);
    if (column[k] < 0)
      throw InputError(path.string() + ": no column " + needed[k] +
                       " (an experimental curve needs xi, phi, sigma_pa, eta_r)");
  }
  std::map<std::pair<double, double>, ExperimentalCurve> curves;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double xi = csv_number(t, path, r, column[0]), phi = csv_number(t, path, r, column[1]);
    const double s = csv_number(t, path, r, column[2]), eta = csv_number(t, path, r, column[3]);
    if (!(s > 0.0) || !(eta > 1.0))
      throw InputError(path.string() + ", line " + std::to_string(t.lines[r]),
                       exact_text(s) + ", " + exact_text(eta), "sigma_pa > 0 and eta_r > 1");
    auto& c = curves[{xi, phi}];
    c.phi = phi;
    c.sigma_pa.push_back(s);
    c.eta_r.push_back(eta);
  }
  std::vector<ExperimentalCurve> list;
  std::vector<std::pair<double, double>> keys;
  for (auto& [key, c] : curves) {
    for (const auto& p : simulated)
      if (std::abs(p.xi - key.first) < 1e-9) c.simulated.push_back(p);
    if (c.simulated.size() < 2)
      throw InputError(
          path.string() + ": xi = " + exact_text(key.first),
          std::to_string(c.simulated.size()) + " simulated points",
          "a simulated flow curve of the same xi with at least 2 stresses in " + args.flow_curve);
    list.push_back(c);
    keys.push_back(key);
  }
  const ExperimentalFit fit = fit_experiment(list, args.lambda);
  nlohmann::json j = {{"sigma0_pa", fit.sigma0_pa},
                      {"lambda", args.lambda},
                      {"rms_log_error", number(fit.rms_log_error)},
                      {"curves", nlohmann::json::array()}};
  std::ostringstream csv;
  csv << "xi,phi,sigma_pa,eta_r,eta_wc\n";
  std::cout << "sigma0 = " << fit.sigma0_pa << " Pa (lambda = phi_m / phi_0 = " << args.lambda
            << "), rms log error " << fit.rms_log_error << "\n";
  for (std::size_t k = 0; k < list.size(); ++k) {
    j["curves"].push_back({{"xi", keys[k].first},
                           {"phi", keys[k].second},
                           {"phi_0", fit.phi_0[k]},
                           {"phi_m", fit.phi_m[k]}});
    std::cout << "  xi = " << keys[k].first << ", phi = " << keys[k].second
              << ": phi_0 = " << fit.phi_0[k] << ", phi_m = " << fit.phi_m[k] << '\n';
    for (std::size_t i = 0; i < list[k].sigma_pa.size(); ++i)
      csv << cell(keys[k].first) << ',' << cell(keys[k].second) << ',' << cell(list[k].sigma_pa[i])
          << ',' << cell(list[k].eta_r[i]) << ',' << cell(fit.eta_wc[k][i]) << '\n';
  }
  write_file(out_dir / "experiment.json", j.dump(2) + "\n");
  write_file(out_dir / "experiment_predictions.csv", csv.str());
  std::cout << "wrote " << (out_dir / "experiment.json").string() << " and "
            << (out_dir / "experiment_predictions.csv").string() << '\n';
  return 0;
}

}  // namespace

CLI::App* add_analyze_command(CLI::App& app, AnalyzeArguments& args) {
  CLI::App* a =
      app.add_subcommand("analyze", "Wyart-Cates and extended-WC analysis of a flow curve");
  a->add_option("flowcurve", args.flow_curve, "flowcurve.csv (from thicken sweep)")->required();
  a->add_option("--out,-o", args.out, "Directory for the results (default: the CSV's)");
  a->add_option("--experiment", args.experiment,
                "Fit measured curves (CSV: xi, phi, sigma_pa, eta_r) with sigma0 global");
  a->add_option("--lambda", args.lambda, "phi_m / phi_0 in the experimental fit")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  a->add_option("--bootstrap", args.bootstrap, "Bootstrap samples for the uncertainties")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  return a;
}

int analyze_command(const AnalyzeArguments& args) {
  const std::vector<FlowCurvePoint> points = read_flow_curve(args.flow_curve);
  const fs::path out_dir =
      args.out.empty() ? fs::path(args.flow_curve).parent_path() : fs::path(args.out);
  if (!out_dir.empty()) fs::create_directories(out_dir);
  if (!args.experiment.empty()) return analyze_experiment(args, points, out_dir);

  WyartCatesFitSettings settings;
  settings.bootstrap_samples = args.bootstrap;
  nlohmann::json all = nlohmann::json::array();
  std::ostringstream table, predictions;
  table << "xi,phi,points,eta_0,eta_m,phi_0,phi_0_error,phi_m,phi_m_error,low_plateau,"
           "high_plateau,f_inf_11,f_inf_12,f_inf_22,kappa_11,kappa_11_error,kappa_12,"
           "kappa_12_error,kappa_22,kappa_22_error,delta_11,delta_11_error,delta_12,"
           "delta_12_error,delta_22,delta_22_error,rms_log_error_wc,rms_log_error_extended,"
           "kappa_predicted_11,kappa_predicted_11_error,kappa_predicted_12,"
           "kappa_predicted_12_error,kappa_predicted_22,kappa_predicted_22_error,"
           "rms_log_error_predicted,kappa_predicted_pressure_11,"
           "kappa_predicted_pressure_11_error,kappa_predicted_pressure_12,"
           "kappa_predicted_pressure_12_error,kappa_predicted_pressure_22,"
           "kappa_predicted_pressure_22_error,rms_log_error_predicted_pressure\n";
  predictions << "xi,phi,sigma,eta_r,eta_r_sem,f,f_11,f_12,f_22,phi_jamming_wc,eta_wc,f_poly,"
                 "eta_extended,eta_extended_predicted\n";
  std::cout << std::setprecision(4);
  for (const auto& [key, group] : by_composition(points)) {
    if (group.size() < 2) {
      std::cerr << "thicken analyze: xi = " << key.first << ", phi = " << key.second
                << ": one stress only, skipped\n";
      continue;
    }
    const WyartCatesFit fit = fit_wyart_cates(group, settings);
    all.push_back(
        {{"xi", fit.xi},
         {"phi", fit.phi},
         {"points", fit.points.size()},
         {"eta_0", fit.eta_0},
         {"eta_m", fit.eta_m},
         {"phi_0", number(fit.phi_0)},
         {"phi_0_error", number(fit.phi_0_error)},
         {"phi_m", number(fit.phi_m)},
         {"phi_m_error", number(fit.phi_m_error)},
         {"low_plateau_reached", fit.low_plateau_reached},
         {"high_plateau_reached", fit.high_plateau_reached},
         {"f_infinity", by_type(fit.f_infinity)},
         {"kappa", by_type(fit.kappa)},
         {"kappa_error", by_type(fit.kappa_error)},
         {"delta", by_type(fit.delta)},
         {"delta_error", by_type(fit.delta_error)},
         {"rms_log_error_wc", number(fit.rms_log_error_wc)},
         {"rms_log_error_extended", number(fit.rms_log_error_extended)},
         {"kappa_predicted", by_type(fit.kappa_predicted)},
         {"kappa_predicted_error", by_type(fit.kappa_predicted_error)},
         {"rms_log_error_predicted", number(fit.rms_log_error_predicted)},
         {"kappa_predicted_pressure", by_type(fit.kappa_predicted_pressure)},
         {"kappa_predicted_pressure_error", by_type(fit.kappa_predicted_pressure_error)},
         {"rms_log_error_predicted_pressure", number(fit.rms_log_error_predicted_pressure)}});
    table << cell(fit.xi) << ',' << cell(fit.phi) << ',' << fit.points.size() << ','
          << cell(fit.eta_0) << ',' << cell(fit.eta_m) << ',' << cell(fit.phi_0) << ','
          << cell(fit.phi_0_error) << ',' << cell(fit.phi_m) << ',' << cell(fit.phi_m_error) << ','
          << fit.low_plateau_reached << ',' << fit.high_plateau_reached;
    for (const auto* v : {&fit.f_infinity})
      for (double x : *v) table << ',' << cell(x);
    for (std::size_t t = 0; t < 3; ++t)
      table << ',' << cell(fit.kappa[t]) << ',' << cell(fit.kappa_error[t]);
    for (std::size_t t = 0; t < 3; ++t)
      table << ',' << cell(fit.delta[t]) << ',' << cell(fit.delta_error[t]);
    table << ',' << cell(fit.rms_log_error_wc) << ',' << cell(fit.rms_log_error_extended);
    for (std::size_t t = 0; t < 3; ++t)
      table << ',' << cell(fit.kappa_predicted[t]) << ',' << cell(fit.kappa_predicted_error[t]);
    table << ',' << cell(fit.rms_log_error_predicted);
    for (std::size_t t = 0; t < 3; ++t)
      table << ',' << cell(fit.kappa_predicted_pressure[t]) << ','
            << cell(fit.kappa_predicted_pressure_error[t]);
    table << ',' << cell(fit.rms_log_error_predicted_pressure) << '\n';
    for (std::size_t k = 0; k < fit.points.size(); ++k) {
      const auto& p = fit.points[k];
      predictions << cell(p.xi) << ',' << cell(p.phi) << ',' << cell(p.sigma) << ','
                  << cell(p.eta_r) << ',' << cell(p.eta_r_sem) << ',' << cell(p.f) << ','
                  << cell(p.f_ij[0]) << ',' << cell(p.f_ij[1]) << ',' << cell(p.f_ij[2]) << ','
                  << cell(fit.phi_jamming_wc[k]) << ',' << cell(fit.eta_wc[k]) << ','
                  << cell(fit.f_poly[k]) << ',' << cell(fit.eta_extended[k]) << ','
                  << cell(fit.eta_extended_predicted[k]) << '\n';
    }
    std::cout << "xi = " << fit.xi << ", phi = " << fit.phi << " (" << fit.points.size()
              << " stresses): eta_0 = " << fit.eta_0 << ", eta_m = " << fit.eta_m
              << ", phi_0 = " << fit.phi_0 << " +- " << fit.phi_0_error << ", phi_m = " << fit.phi_m
              << " +- " << fit.phi_m_error << "\n  kappa (11, 12, 22) = (" << fit.kappa[0] << ", "
              << fit.kappa[1] << ", " << fit.kappa[2] << "), Delta = (" << fit.delta[0] << ", "
              << fit.delta[1] << ", " << fit.delta[2] << "), rms log error WC "
              << fit.rms_log_error_wc << ", extended " << fit.rms_log_error_extended << '\n';
    if (std::isfinite(fit.kappa_predicted[0]))
      std::cout << "  predicted kappa (shares of the frictional contact stress at the highest "
                   "stress) = ("
                << fit.kappa_predicted[0] << ", " << fit.kappa_predicted[1] << ", "
                << fit.kappa_predicted[2] << "), rms log error " << fit.rms_log_error_predicted
                << "; of their pressure (" << fit.kappa_predicted_pressure[0] << ", "
                << fit.kappa_predicted_pressure[1] << ", " << fit.kappa_predicted_pressure[2]
                << "), rms log error " << fit.rms_log_error_predicted_pressure << '\n';
    if (!fit.low_plateau_reached || !fit.high_plateau_reached)
      std::cout << "  warning: the " << (!fit.low_plateau_reached ? "low" : "high")
                << "-stress plateau is not reached (end points differ by more than 10%)\n";
  }
  write_file(out_dir / "analysis.json", all.dump(2) + "\n");
  write_file(out_dir / "analysis.csv", table.str());
  write_file(out_dir / "predictions.csv", predictions.str());
  std::cout << "wrote analysis.json, analysis.csv, predictions.csv in "
            << (out_dir.empty() ? fs::path(".") : out_dir).string() << '\n';
  return 0;
}

}  // namespace thicken::cli
