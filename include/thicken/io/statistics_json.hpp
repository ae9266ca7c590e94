#pragma once
// The counters of the integrator, the linear solver and the dynamics (events, time split) as
// JSON: summary.json's entries, and the counters a checkpoint carries. Each struct's fields are
// declared once beside it (core/fields.hpp).
#include <nlohmann/json.hpp>

#include "thicken/core/fields.hpp"
#include "thicken/dynamics/dynamics_snapshot.hpp"
#include "thicken/dynamics/resistance_solver.hpp"
#include "thicken/integrate/integrator.hpp"

namespace thicken {

template <class S>
nlohmann::json fields_json(const S& s) {
  nlohmann::json j = nlohmann::json::object();
  for_each_field<S>([&](const auto& field) { j[field.name] = s.*field.member; });
  return j;
}

inline nlohmann::json to_json(const IntegratorStatistics& s) {
  return fields_json(s);
}
inline nlohmann::json to_json(const ResistanceSolverStatistics& s) {
  return fields_json(s);
}
inline nlohmann::json to_json(const FrictionEventCounts& e) {
  return fields_json(e);
}
inline nlohmann::json to_json(const DynamicsTimeSplit& t) {
  return fields_json(t);
}

}  // namespace thicken
