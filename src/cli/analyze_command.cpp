#include "analyze_command.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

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
nlohmann::json by_type(const ByContactType& v, int types) {
  nlohmann::json out = nlohmann::json::object();
  for (int t = 0; t < types; ++t)
    out[contact_type_name(t)] = number(v[static_cast<std::size_t>(t)]);
  return out;
}

// "prefix11suffix,prefix12suffix,...": a header's by-type columns.
std::string typed_columns(int types, const std::string& prefix, const std::string& suffix = "") {
  std::string out;
  for (int t = 0; t < types; ++t) out += (t ? "," : "") + prefix + contact_type_name(t) + suffix;
  return out;
}

// "prefix11,prefix11_error,prefix12,...".
std::string typed_columns_with_errors(int types, const std::string& prefix) {
  std::string out;
  for (int t = 0; t < types; ++t) {
    const std::string name = prefix + contact_type_name(t);
    out += (t ? "," : "") + name + "," + name + "_error";
  }
  return out;
}

// "(x_11, x_12, ...)" for the terminal.
std::string typed_values(const ByContactType& v, int types) {
  std::ostringstream out;
  out << std::setprecision(4) << '(';
  for (int t = 0; t < types; ++t) out << (t ? ", " : "") << v[static_cast<std::size_t>(t)];
  out << ')';
  return out.str();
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
  // The file's contact types: the paper's 3 for two size classes, 6 for three, ...
  const int types = points.front().contact_types;
  const auto count = static_cast<std::size_t>(types);
  table << "xi,phi,points,eta_0,eta_m,phi_0,phi_0_error,phi_m,phi_m_error,low_plateau,"
           "high_plateau,"
        << typed_columns(types, "f_inf_") << ',' << typed_columns_with_errors(types, "kappa_")
        << ',' << typed_columns_with_errors(types, "delta_")
        << ",rms_log_error_wc,rms_log_error_extended,"
        << typed_columns_with_errors(types, "kappa_predicted_") << ",rms_log_error_predicted,"
        << typed_columns_with_errors(types, "kappa_predicted_pressure_")
        << ",rms_log_error_predicted_pressure\n";
  predictions << "xi,phi,sigma,eta_r,eta_r_sem,f," << typed_columns(types, "f_")
              << ",phi_jamming_wc,eta_wc,f_poly,eta_extended,eta_extended_predicted\n";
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
         {"f_infinity", by_type(fit.f_infinity, types)},
         {"kappa", by_type(fit.kappa, types)},
         {"kappa_error", by_type(fit.kappa_error, types)},
         {"delta", by_type(fit.delta, types)},
         {"delta_error", by_type(fit.delta_error, types)},
         {"rms_log_error_wc", number(fit.rms_log_error_wc)},
         {"rms_log_error_extended", number(fit.rms_log_error_extended)},
         {"kappa_predicted", by_type(fit.kappa_predicted, types)},
         {"kappa_predicted_error", by_type(fit.kappa_predicted_error, types)},
         {"rms_log_error_predicted", number(fit.rms_log_error_predicted)},
         {"kappa_predicted_pressure", by_type(fit.kappa_predicted_pressure, types)},
         {"kappa_predicted_pressure_error", by_type(fit.kappa_predicted_pressure_error, types)},
         {"rms_log_error_predicted_pressure", number(fit.rms_log_error_predicted_pressure)}});
    table << cell(fit.xi) << ',' << cell(fit.phi) << ',' << fit.points.size() << ','
          << cell(fit.eta_0) << ',' << cell(fit.eta_m) << ',' << cell(fit.phi_0) << ','
          << cell(fit.phi_0_error) << ',' << cell(fit.phi_m) << ',' << cell(fit.phi_m_error) << ','
          << fit.low_plateau_reached << ',' << fit.high_plateau_reached;
    for (std::size_t t = 0; t < count; ++t) table << ',' << cell(fit.f_infinity[t]);
    for (std::size_t t = 0; t < count; ++t)
      table << ',' << cell(fit.kappa[t]) << ',' << cell(fit.kappa_error[t]);
    for (std::size_t t = 0; t < count; ++t)
      table << ',' << cell(fit.delta[t]) << ',' << cell(fit.delta_error[t]);
    table << ',' << cell(fit.rms_log_error_wc) << ',' << cell(fit.rms_log_error_extended);
    for (std::size_t t = 0; t < count; ++t)
      table << ',' << cell(fit.kappa_predicted[t]) << ',' << cell(fit.kappa_predicted_error[t]);
    table << ',' << cell(fit.rms_log_error_predicted);
    for (std::size_t t = 0; t < count; ++t)
      table << ',' << cell(fit.kappa_predicted_pressure[t]) << ','
            << cell(fit.kappa_predicted_pressure_error[t]);
    table << ',' << cell(fit.rms_log_error_predicted_pressure) << '\n';
    for (std::size_t k = 0; k < fit.points.size(); ++k) {
      const auto& p = fit.points[k];
      predictions << cell(p.xi) << ',' << cell(p.phi) << ',' << cell(p.sigma) << ','
                  << cell(p.eta_r) << ',' << cell(p.eta_r_sem) << ',' << cell(p.f) << ',';
      for (std::size_t t = 0; t < count; ++t) predictions << cell(p.f_ij[t]) << ',';
      predictions << cell(fit.phi_jamming_wc[k]) << ',' << cell(fit.eta_wc[k]) << ','
                  << cell(fit.f_poly[k]) << ',' << cell(fit.eta_extended[k]) << ','
                  << cell(fit.eta_extended_predicted[k]) << '\n';
    }
    std::cout << "xi = " << fit.xi << ", phi = " << fit.phi << " (" << fit.points.size()
              << " stresses): eta_0 = " << fit.eta_0 << ", eta_m = " << fit.eta_m
              << ", phi_0 = " << fit.phi_0 << " +- " << fit.phi_0_error << ", phi_m = " << fit.phi_m
              << " +- " << fit.phi_m_error << "\n  kappa (" << typed_columns(types, "")
              << ") = " << typed_values(fit.kappa, types)
              << ", Delta = " << typed_values(fit.delta, types) << ", rms log error WC "
              << fit.rms_log_error_wc << ", extended " << fit.rms_log_error_extended << '\n';
    if (std::isfinite(fit.kappa_predicted[0]))
      std::cout << "  predicted kappa (shares of the frictional contact stress at the highest "
                   "stress) = "
                << typed_values(fit.kappa_predicted, types) << ", rms log error "
                << fit.rms_log_error_predicted << "; of their pressure "
                << typed_values(fit.kappa_predicted_pressure, types) << ", rms log error "
                << fit.rms_log_error_predicted_pressure << '\n';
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
