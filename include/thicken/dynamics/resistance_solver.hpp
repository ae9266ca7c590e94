#pragma once
// Solvers for R_FU x = b (M3), R symmetric positive definite (docs/performance.md measures them):
//   ldlt    Eigen's SimplicialLDLT (AMD ordering); symbolic analysis reused while the pattern holds
//   cg      conjugate gradient, preconditioned by a lagged exact factor, matrix-free over the
//           blocks, warm-started from the previous solution of the same right-hand side slot
#include <cstddef>
#include <memory>
#include <string_view>

#include <Eigen/Core>

#include "thicken/core/fields.hpp"
#include "thicken/dynamics/resistance_matrix.hpp"

namespace thicken {

enum class LinearSolverKind { ldlt, cg };
// CG's preconditioner is an exact block LDL^T of an earlier matrix (dynamics/block_ldlt.hpp),
// refactorised once its staleness has cost two factorisations in extra CG iterations, or a main
// solve needed more than cg_refresh_iterations: R drifts slowly, so the factor of a matrix
// hundreds of right-hand sides old still brings CG to 1e-8 in about five iterations (1.7x faster
// than the 6x6 block diagonal; docs/performance.md, "Preconditioners").
// How a frozen probe (freeze_probe_resistance) solves for the change of its forcing:
//   lagged_factor  one application of CG's lagged LDL^T: J v with the factor's older R in place
//                  of R, an error of the size of the factor's staleness (a few CG iterations'
//                  worth), far below the frozen probe's own; a third of cg's cost
//                  (docs/performance.md, "Preconditioners")
//   cg             CG to cg_probe_tolerance from the factor's answer
enum class ProbeSolve { cg, lagged_factor };

// The arithmetic of the lagged factor's applications (as CG's preconditioner and as the probes'
// lagged_factor solve); the factorisation itself is always in double. Where cg_tolerance is at
// least kSingleFactorTolerance the factor is applied in float, kept rounded to float (an exact
// factor: about 1e-7 relative error) or to binary16 (one without weak couplings, approximate
// anyway): far below its staleness at the scenes' CG tolerances, and a half or a quarter of the
// memory traffic (docs/performance.md, "Preconditioners"). Below, its rounding would cost an
// iteration per solve, so it is applied as computed (the accuracy study's reference).
inline constexpr double kSingleFactorTolerance = 1e-6;

// Above this fill (the exact factor's off-diagonal blocks per off-diagonal block of R) the lagged
// factor drops weak couplings (ForceBalanceSettings::factor_drop_coupling): the paper's mixtures
// fill 2.2x (N = 500, where the exact factor is faster) and 3.0x (N = 2000, where dropping is
// 1.1-1.2x faster), one species at N = 2000 32x.
inline constexpr double kSparseFactorFill = 2.5;

// Where weak couplings are dropped, so is the factor's own fill coupled more weakly than this
// (BlockLdlt::compute's fill_drop): on one species at N = 2000 it keeps 13 % of L's blocks for
// the same CG iterations and steps (docs/performance.md).
inline constexpr double kFactorFillDrop = 0.01;

struct ForceBalanceSettings {
  LinearSolverKind solver = LinearSolverKind::cg;  // fastest measured (docs/performance.md)
  // Relative residual |R x - b| / |b| at which CG stops, in (0, 1). Scene files default it to
  // 0.01 rtol (io/scene_file).
  double cg_tolerance = 1e-8;
  // The same for the solves of CVODE's Jacobian-vector difference quotients (probes), which need
  // less: a probe perturbs the state by about one error-test tolerance, so a solve error well
  // below rtol keeps J v accurate. In (0, 1). Scene files default it to
  // max(cg_tolerance, 0.01 rtol) (io/scene_file); here it equals cg_tolerance.
  double cg_probe_tolerance = 1e-8;
  int cg_max_iterations = 10000;   // >= 1
  int cg_refresh_iterations = 10;  // refactorise after a main solve took more, >= 1
  // Where the exact factor fills R's pattern more than kSparseFactorFill times (the
  // dense pair graphs of one species), factorise instead R without the pairs coupled more weakly
  // than this (max|R_ij| / sqrt(max|R_ii| max|R_jj|)): 2-3x faster on one-species N = 2000
  // scenes, where CG makes up the dropped couplings (docs/performance.md, "Preconditioners"). In
  // [0, 1); 0: always the exact factor.
  double factor_drop_coupling = 0.03;
  // CVODE's Jacobian probes around a state y keep y's resistance (R_FU, R_FE and the stresslet
  // parts) and solve only for the change of the contact and spring forces: J v then lacks the
  // derivative of R along v, a small term beside the contacts' stiffness, and a probe costs one
  // solve from a near-exact start instead of two plus the lubrication pass (docs/performance.md).
  // false: probes evaluate the full right-hand side.
  bool freeze_probe_resistance = true;
  ProbeSolve probe_solve = ProbeSolve::lagged_factor;
};

struct ResistanceSolverStatistics {
  long matrix_setups = 0;     // matrices prepared for solves (factorize() calls)
  long factorizations = 0;    // numeric factors made: one per matrix for ldlt, llt and cholmod; the
                              // lagged factor's refreshes for cg
  long pattern_analyses = 0;  // symbolic analyses of the direct solvers (a new sparsity pattern)
  long solves = 0;
  long cg_iterations = 0;            // passes over the matrix (paired solves share one pass)
  std::size_t matrix_non_zeros = 0;  // of the last matrix (full symmetric count)
  std::size_t factor_non_zeros = 0;  // of the last factor (direct solvers, lagged_ldlt)
  double factorize_seconds = 0.0;
  double solve_seconds = 0.0;
};

constexpr auto fields(std::type_identity<ResistanceSolverStatistics>) {
  using S = ResistanceSolverStatistics;
  return std::tuple{Field{"matrix_setups", &S::matrix_setups},
                    Field{"factorizations", &S::factorizations},
                    Field{"pattern_analyses", &S::pattern_analyses},
                    Field{"solves", &S::solves},
                    Field{"cg_iterations", &S::cg_iterations},
                    Field{"matrix_non_zeros", &S::matrix_non_zeros},
                    Field{"factor_non_zeros", &S::factor_non_zeros},
                    Field{"factorize_seconds", &S::factorize_seconds},
                    Field{"solve_seconds", &S::solve_seconds}};
}

// Counters and seconds add up; the sizes are of the last matrix and factor: b's, unless b (a
// resumed process) has assembled none yet.
inline ResistanceSolverStatistics operator+(const ResistanceSolverStatistics& a,
                                            const ResistanceSolverStatistics& b) {
  ResistanceSolverStatistics s = sum_of_fields(a, b);
  s.matrix_non_zeros = b.matrix_non_zeros > 0 ? b.matrix_non_zeros : a.matrix_non_zeros;
  s.factor_non_zeros = b.factor_non_zeros > 0 ? b.factor_non_zeros : a.factor_non_zeros;
  return s;
}

class ResistanceSolver {
 public:
  virtual ~ResistanceSolver() = default;
  virtual std::string_view name() const = 0;
  // Prepares solves with matrix r (kept by reference until the next factorize).
  virtual void factorize(const ResistanceMatrix& r) = 0;
  // x = R^-1 b. slot names an independent right-hand side (0, 1, ...) whose last solution warm
  // starts an iterative solver.
  virtual void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot = 0) = 0;
  // The same to a relative residual of at most tolerance instead of cg_tolerance (iterative
  // solvers; the direct ones solve exactly).
  virtual void solve_to(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot, double tolerance) {
    (void)tolerance;
    solve(b, x, slot);
  }
  // Drops what earlier solves left behind (an iterative solver's warm starts), so that the next
  // solves depend only on their own matrix and right-hand side: a run restored from a checkpoint
  // then repeats the original to round-off.
  virtual void forget_history() {}
  // A solve for a Jacobian probe: like solve(), but an iterative solver starts from slot's last
  // solution without replacing it (the probes must not disturb the main solves) and stops at the
  // looser cg_probe_tolerance, relative to max(|b|, reference_norm) (a probe that solves for the
  // change of a right-hand side passes the norm of the whole). Direct solvers solve exactly.
  virtual void solve_probe(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot = 0,
                           double reference_norm = 0.0) {
    (void)reference_norm;
    solve(b, x, slot);
  }
  // A frozen probe's solve for the change b of its forcing (ProbeSolve): as solve_probe, or one
  // application of the lagged factor. Only for changes: the factor's error is relative to b.
  virtual void solve_probe_change(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot,
                                  double reference_norm) {
    solve_probe(b, x, slot, reference_norm);
  }
  const ResistanceSolverStatistics& statistics() const { return stats_; }

 protected:
  ResistanceSolverStatistics stats_;
};

std::unique_ptr<ResistanceSolver> make_resistance_solver(const ForceBalanceSettings& settings);
std::string_view linear_solver_name(LinearSolverKind kind);
std::string_view probe_solve_name(ProbeSolve kind);

}  // namespace thicken
