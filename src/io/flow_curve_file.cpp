#include "thicken/io/flow_curve_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "thicken/core/error.hpp"
#include "thicken/io/bounded_read.hpp"
#include "thicken/io/number_text.hpp"

namespace thicken {
namespace {

// A number's cell: empty for one the run did not measure.
std::string cell(double x) {
  return std::isfinite(x) ? exact_text(x) : std::string();
}

// The mean and sem of one observable in a summary, as two cells.
std::string mean_and_sem(const RunSummary& summary, const std::string& key) {
  const auto it = summary.means.find(key);
  if (it == summary.means.end()) return ",";
  return cell(it->second.mean) + "," + cell(it->second.sem);
}

// The whole file, or an InputError naming it.
std::string file_text(const std::filesystem::path& path) {
  const BoundedText file = read_bounded(path, kTableFileLimit);
  if (!file.refusal.empty()) throw InputError("cannot read " + path.string() + ": " + file.refusal);
  return file.text;
}

}  // namespace

std::vector<std::string> flow_curve_observables(int contact_types) {
  std::vector<std::string> names = {"sigma", "eta_r", "f"};
  const auto each_type = [&](const std::string& prefix) {
    for (int t = 0; t < contact_types; ++t) names.push_back(prefix + contact_type_name(t));
  };
  each_type("f_");
  names.insert(names.end(), {"Z", "N1", "N2", "pressure", "shear_rate"});
  // By contact type: Z_ij, and the frictional contacts' contact stress (normal and tangential,
  // sigma_xz) of each type, which the extended model's weights are set beside, and its pressure;
  each_type("Z_");
  each_type("sigma_xz_contact_normal_frictional_");
  each_type("sigma_xz_contact_tangential_");
  each_type("pressure_contact_normal_frictional_");
  each_type("pressure_contact_tangential_");
  // and the fabric anisotropy <n_x n_z> of each type's contacts.
  each_type("fabric_xz_");
  return names;
}

int contact_types_of(const RunSummary& summary) {
  int types = contact_types(2);
  while (types < kMostContactTypes &&
         summary.means.count(std::string("Z_") + contact_type_name(types)))
    ++types;
  return types;
}

void write_flow_curve(const std::filesystem::path& path, const std::vector<FlowCurveRow>& rows) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw Error("cannot write " + tmp.string());
    // The columns of the run with the most size classes: the others' extra cells are empty.
    int types = contact_types(2);
    for (const auto& r : rows) types = std::max(types, contact_types_of(r.summary));
    const std::vector<std::string> observables = flow_curve_observables(types);
    out << "run,control,control_value,xi,phi,seed,polydispersity";
    for (const auto& name : observables) out << ',' << name << ',' << name << "_sem";
    out << ",steady,wall_seconds\n";
    for (const auto& r : rows) {
      const RunSummary& s = r.summary;
      const RunControl control = control_of(s);
      const RunComposition composition = composition_of(s);
      out << r.run << ',' << (control.mode == "stress" ? "stress" : "rate") << ','
          << cell(control.value) << ',' << cell(composition.small_fraction) << ','
          << cell(composition.volume_fraction) << ',' << cell(composition.seed) << ','
          << cell(composition.polydispersity);
      for (const auto& name : observables)
        out << ',' << mean_and_sem(s, name == "sigma" ? "sigma_xz" : name);
      out << ',' << (s.steady ? 1 : 0) << ',' << cell(s.wall_seconds) << '\n';
    }
    if (!out) throw Error("writing " + tmp.string() + " failed (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k);
  return -1;
}

CsvTable read_csv(const std::filesystem::path& path) {
  return parse_csv(file_text(path), path);
}

CsvTable parse_csv(std::string_view text, const std::filesystem::path& path) {
  std::istringstream in{std::string(text)};
  CsvTable t;
  std::string line;
  int number = 0;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!s.empty() && s.back() == ',') cells.emplace_back();
    return cells;
  };
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (t.header.empty()) {
      t.header = split(line);
      continue;
    }
    auto cells = split(line);
    if (cells.size() != t.header.size())
      throw InputError(path.string() + ", line " + std::to_string(number) + ": " +
                       std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(t.header.size()));
    t.rows.push_back(std::move(cells));
    t.lines.push_back(number);
  }
  if (t.header.empty()) throw InputError(path.string() + ": empty file, a CSV header was expected");
  return t;
}

double csv_number(const CsvTable& t, const std::filesystem::path& path, std::size_t row, int column,
                  CsvCell kind) {
  const std::string& s = t.rows[row][static_cast<std::size_t>(column)];
  const std::string where = path.string() + ", line " + std::to_string(t.lines[row]) + ", column " +
                            t.header[static_cast<std::size_t>(column)];
  const char* allowed =
      kind == CsvCell::any_number ? "a number (nan and inf allowed)" : "a finite number";
  if (s.empty()) {
    if (kind == CsvCell::finite_or_empty) return std::numeric_limits<double>::quiet_NaN();
    throw InputError(where, "(empty)", allowed);
  }
  // nan and inf are refused unless asked for: the analysis groups rows by (xi, phi) in ordered
  // maps.
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() ||
      (kind != CsvCell::any_number && !std::isfinite(v)))
    throw InputError(where, s, allowed);
  return v;
}

std::vector<FlowCurvePoint> read_flow_curve(const std::filesystem::path& path) {
  return parse_flow_curve(file_text(path), path);
}

std::vector<FlowCurvePoint> parse_flow_curve(std::string_view text,
                                             const std::filesystem::path& path) {
  const CsvTable t = parse_csv(text, path);
  auto required = [&](const char* name) {
    const int c = t.column(name);
    if (c < 0)
      throw InputError(path.string() + ": no column " + name +
                       " (a flowcurve.csv needs sigma, xi, phi, eta_r and f)");
    return c;
  };
  const int sigma = required("sigma"), xi = required("xi"), phi = required("phi"),
            eta = required("eta_r"), f = required("f");
  // The paper's three types, and those of more size classes whose f_ij the table has.
  int types = contact_types(2);
  while (types < kMostContactTypes && t.column(std::string("f_") + contact_type_name(types)) >= 0)
    ++types;
  std::vector<FlowCurvePoint> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    auto optional = [&](const std::string& name) {
      const int c = t.column(name);
      if (c < 0) return 0.0;
      const double v = csv_number(t, path, r, c, CsvCell::finite_or_empty);
      return std::isnan(v) ? 0.0 : v;
    };
    FlowCurvePoint p;
    p.sigma = csv_number(t, path, r, sigma);
    p.xi = csv_number(t, path, r, xi);
    p.phi = csv_number(t, path, r, phi);
    p.eta_r = csv_number(t, path, r, eta);
    p.f = csv_number(t, path, r, f);
    p.eta_r_sem = optional("eta_r_sem");
    p.f_sem = optional("f_sem");
    p.contact_types = types;
    for (std::size_t k = 0; k < static_cast<std::size_t>(types); ++k) {
      const std::string type = contact_type_name(static_cast<int>(k));
      p.f_ij[k] = optional("f_" + type);
      p.f_ij_sem[k] = optional("f_" + type + "_sem");
      // The frictional contacts' stress of the type: their normal part and all the tangential.
      const std::string normal = "sigma_xz_contact_normal_frictional_" + type;
      const std::string tangential = "sigma_xz_contact_tangential_" + type;
      p.frictional_stress[k] = optional(normal) + optional(tangential);
      p.frictional_stress_sem[k] =
          std::hypot(optional(normal + "_sem"), optional(tangential + "_sem"));
      const std::string normal_p = "pressure_contact_normal_frictional_" + type;
      const std::string tangential_p = "pressure_contact_tangential_" + type;
      p.frictional_pressure[k] = optional(normal_p) + optional(tangential_p);
      p.frictional_pressure_sem[k] =
          std::hypot(optional(normal_p + "_sem"), optional(tangential_p + "_sem"));
    }
    const auto check = [&](const char* column, double value, bool ok, const char* allowed) {
      if (!ok)
        throw InputError(
            path.string() + ", line " + std::to_string(t.lines[r]) + ", column " + column,
            exact_text(value), allowed);
    };
    const auto fraction = [](double v) { return v >= 0.0 && v <= 1.0; };
    check("sigma", p.sigma, p.sigma > 0.0, "a stress > 0");
    // Eq. 1 inverted needs eta_r > 1: a suspension is more viscous than its solvent.
    check("eta_r", p.eta_r, p.eta_r > 1.0, "a relative viscosity > 1");
    check("xi", p.xi, fraction(p.xi), "a small-particle volume fraction in [0, 1]");
    check("phi", p.phi, p.phi > 0.0 && p.phi < 0.74, "a volume fraction in (0, 0.74)");
    check("f", p.f, fraction(p.f), "a fraction in [0, 1]");
    for (std::size_t k = 0; k < static_cast<std::size_t>(types); ++k) {
      const std::string column = std::string("f_") + contact_type_name(static_cast<int>(k));
      check(column.c_str(), p.f_ij[k], fraction(p.f_ij[k]), "a fraction in [0, 1]");
      check((column + "_sem").c_str(), p.f_ij_sem[k], p.f_ij_sem[k] >= 0.0,
            "a standard error >= 0");
    }
    check("eta_r_sem", p.eta_r_sem, p.eta_r_sem >= 0.0, "a standard error >= 0");
    check("f_sem", p.f_sem, p.f_sem >= 0.0, "a standard error >= 0");
    out.push_back(p);
  }
  if (out.empty()) throw InputError(path.string() + ": no rows under the header (no runs)");
  return out;
}

}  // namespace thicken
