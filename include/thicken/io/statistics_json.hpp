#pragma once
// The counters of the integrator, the linear solver and the dynamics (events, time split) as
// JSON: summary.json's entries, and the counters a checkpoint carries.
#include <nlohmann/json.hpp>

#include "thicken/dynamics/dynamics_snapshot.hpp"
#include "thicken/dynamics/resistance_solver.hpp"
#include "thicken/integrate/integrator.hpp"

namespace thicken {

inline nlohmann::json to_json(const IntegratorStatistics& s) {
  return {{"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"linear_rhs_evals", s.linear_rhs_evals},
          {"error_test_failures", s.error_test_failures},
          {"nonlinear_iterations", s.nonlinear_iterations},
          {"nonlinear_failures", s.nonlinear_failures},
          {"linear_iterations", s.linear_iterations},
          {"root_evals", s.root_evals},
          {"roots_found", s.roots_found},
          {"restarts", s.restarts}};
}

inline nlohmann::json to_json(const ResistanceSolverStatistics& s) {
  return {{"factorizations", s.factorizations},
          {"symbolic_analyses", s.symbolic_analyses},
          {"solves", s.solves},
          {"cg_iterations", s.cg_iterations},
          {"matrix_non_zeros", s.matrix_non_zeros},
          {"factor_non_zeros", s.factor_non_zeros},
          {"factorize_seconds", s.factorize_seconds},
          {"solve_seconds", s.solve_seconds}};
}

inline nlohmann::json to_json(const FrictionEventCounts& e) {
  return {{"friction_on", e.friction_on},
          {"friction_off", e.friction_off},
          {"stick_to_slide", e.stick_to_slide},
          {"slide_to_stick", e.slide_to_stick},
          {"relayouts", e.relayouts}};
}

inline nlohmann::json to_json(const DynamicsTimeSplit& t) {
  return {{"neighbours", t.neighbours}, {"pair_terms", t.pair_terms}, {"friction", t.friction},
          {"assembly", t.assembly},     {"factorize", t.factorize},   {"solve", t.solve},
          {"events", t.events},         {"relayout", t.relayout}};
}

}  // namespace thicken
