#pragma once
// The integrator's and the linear solver's counters as JSON: summary.json's "solver" and
// "force_balance" entries, and the counters a checkpoint carries.
#include <nlohmann/json.hpp>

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

}  // namespace thicken
