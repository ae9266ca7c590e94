#include "thicken/simulation/timeseries_row.hpp"

#include <algorithm>
#include <limits>

#include "thicken/rheology/contact_statistics.hpp"
#include "thicken/rheology/stress.hpp"

namespace thicken {

std::vector<std::pair<std::string, double>> timeseries_entries(const Observation& o,
                                                               const IntegratorStatistics& s,
                                                               double wall_seconds,
                                                               std::optional<std::size_t> stage) {
  const Mat3& total = o.total_stress;
  std::vector<std::pair<std::string, double>> e = {{"strain", o.strain}, {"time", o.time}};
  if (stage) e.emplace_back("stage", static_cast<double>(*stage));
  e.insert(e.end(), {{"shear_rate", o.shear_rate}, {"sigma_xz", total(kFlow, kGradient)}});
  for (const auto& part : o.stress_parts)
    e.emplace_back("sigma_xz_" + part.name, part.stress(kFlow, kGradient));
  e.insert(e.end(), {{"eta_r", relative_viscosity(total, o.shear_rate)},
                     {"N1", first_normal_stress_difference(total)},
                     {"N2", second_normal_stress_difference(total)},
                     {"pressure", pressure(total)},
                     {"Z", contact_number(o)},
                     {"contacts", static_cast<double>(o.contacts)}});
  for (int t = 0; t < o.contact_types; ++t)
    e.emplace_back(std::string("contacts_") + contact_type_name(t),
                   static_cast<double>(o.contacts_by_type[static_cast<std::size_t>(t)]));
  if (o.has_friction) {
    const ContactFractions f = contact_fractions(o);
    for (int t = 0; t < o.contact_types; ++t)
      e.emplace_back(std::string("frictional_") + contact_type_name(t),
                     static_cast<double>(o.frictional_by_type[static_cast<std::size_t>(t)]));
    e.emplace_back("f", f.f);
    for (int t = 0; t < o.contact_types; ++t)
      e.emplace_back(std::string("f_") + contact_type_name(t),
                     f.f_by_type[static_cast<std::size_t>(t)]);
    e.emplace_back("sliding_fraction", f.sliding_fraction);
  }
  // By contact type (M9): each pair part's sigma_xz and pressure, with friction the frictional
  // contacts' share of each (all of the tangential part is theirs), Z_ij and the fabric.
  for (const TypedStressPart& part : o.typed_stress_parts) {
    for (int t = 0; t < o.contact_types; ++t) {
      const std::string type = contact_type_name(t);
      const Mat3& stress = part.by_type[static_cast<std::size_t>(t)];
      e.emplace_back("sigma_xz_" + part.name + "_" + type, stress(kFlow, kGradient));
      e.emplace_back("pressure_" + part.name + "_" + type, pressure(stress));
      if (!o.has_friction || part.wholly_frictional) continue;
      const Mat3& fs = part.frictional[static_cast<std::size_t>(t)];
      e.emplace_back("sigma_xz_" + part.name + "_frictional_" + type, fs(kFlow, kGradient));
      e.emplace_back("pressure_" + part.name + "_frictional_" + type, pressure(fs));
    }
  }
  for (int t = 0; t < o.contact_types; ++t) {
    const std::size_t k = static_cast<std::size_t>(t);
    e.emplace_back(std::string("Z_") + contact_type_name(t),
                   o.particles ? 2.0 * static_cast<double>(o.contacts_by_type[k]) /
                                     static_cast<double>(o.particles)
                               : 0.0);
    e.emplace_back(std::string("fabric_xz_") + contact_type_name(t), o.fabric_xz[k]);
  }
  e.insert(e.end(), {{"largest_overlap", o.largest_overlap},
                     {"steps", static_cast<double>(s.steps)},
                     {"rhs_evals", static_cast<double>(s.rhs_evals)},
                     {"wall_seconds", wall_seconds}});
  return e;
}

std::vector<std::string> timeseries_columns(const Observation& o,
                                            std::optional<std::size_t> stage) {
  std::vector<std::string> c;
  for (const auto& [name, value] : timeseries_entries(o, {}, 0.0, stage)) c.push_back(name);
  return c;
}

std::vector<double> timeseries_row_for(const std::vector<std::string>& columns,
                                       const Observation& o, const IntegratorStatistics& s,
                                       double wall_seconds, std::optional<std::size_t> stage) {
  const auto entries = timeseries_entries(o, s, wall_seconds, stage);
  std::vector<double> row;
  row.reserve(columns.size());
  for (const auto& column : columns) {
    const auto it = std::find_if(entries.begin(), entries.end(),
                                 [&](const auto& entry) { return entry.first == column; });
    row.push_back(it != entries.end() ? it->second : std::numeric_limits<double>::quiet_NaN());
  }
  return row;
}

}  // namespace thicken
