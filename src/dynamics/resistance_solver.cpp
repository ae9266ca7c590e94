#include "thicken/dynamics/resistance_solver.hpp"

#include "thicken/core/number_text.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "thicken/core/error.hpp"
#include "thicken/dynamics/block_ldlt.hpp"

namespace thicken {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Same sparsity pattern as last time? Then the symbolic analysis (ordering, elimination tree)
// can be reused and only the numeric factorisation is redone.
bool same_pattern(const Eigen::SparseMatrix<double>& a, const std::vector<Eigen::Index>& outer,
                  const std::vector<Eigen::Index>& inner) {
  if (static_cast<std::size_t>(a.outerSize() + 1) != outer.size() ||
      static_cast<std::size_t>(a.nonZeros()) != inner.size())
    return false;
  return std::equal(outer.begin(), outer.end(), a.outerIndexPtr()) &&
         std::equal(inner.begin(), inner.end(), a.innerIndexPtr());
}

template <class Factorization>
class DirectSolver final : public ResistanceSolver {
 public:
  explicit DirectSolver(std::string_view name) : name_(name) {}
  std::string_view name() const override { return name_; }

  void factorize(const ResistanceMatrix& r) override {
    const auto t0 = Clock::now();
    r.lower_triangle(lower_);
    if (!same_pattern(lower_, outer_, inner_)) {
      factorization_.analyzePattern(lower_.template selfadjointView<Eigen::Lower>());
      outer_.assign(lower_.outerIndexPtr(), lower_.outerIndexPtr() + lower_.outerSize() + 1);
      inner_.assign(lower_.innerIndexPtr(), lower_.innerIndexPtr() + lower_.nonZeros());
      ++stats_.pattern_analyses;
    }
    factorization_.factorize(lower_.template selfadjointView<Eigen::Lower>());
    if (factorization_.info() != Eigen::Success)
      throw Error(std::string(name_) +
                  ": factorisation of the resistance matrix failed (not positive definite?)");
    ++stats_.matrix_setups;
    ++stats_.factorizations;
    stats_.matrix_non_zeros = r.non_zeros();
    stats_.factor_non_zeros = factor_non_zeros();
    stats_.factorize_seconds += seconds_since(t0);
  }

  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, int) override {
    const auto t0 = Clock::now();
    x = factorization_.solve(b);
    if (factorization_.info() != Eigen::Success) throw Error(std::string(name_) + ": solve failed");
    ++stats_.solves;
    stats_.solve_seconds += seconds_since(t0);
  }

 private:
  std::size_t factor_non_zeros() const {
    return static_cast<std::size_t>(factorization_.matrixL().nestedExpression().nonZeros());
  }

  std::string_view name_;
  Factorization factorization_;
  Eigen::SparseMatrix<double> lower_;
  std::vector<Eigen::Index> outer_, inner_;
};

// Conjugate gradient preconditioned by the lagged factor, matrix-free over the 6x6 blocks,
// warm-started from the last solution of the same slot. The blocks are copied once per matrix into
// block rows (both triangles, diagonal first), so every product is a vectorised 6x6 kernel with no
// transposed access: 1.75x faster solves than multiplying the stored upper triangle.
class ConjugateGradient final : public ResistanceSolver {
 public:
  // Staleness paid before a refactorisation, in factorisations: 2 was 1.16x faster than the
  // iteration cap alone at N = 2000 and as fast as 1 or 4 at N = 500 (docs/performance.md).
  static constexpr double kStaleFactorisations = 2.0;
  explicit ConjugateGradient(const ForceBalanceSettings& s)
      : settings_(s), single_(s.cg_tolerance >= kSingleFactorTolerance) {}
  std::string_view name() const override { return "cg"; }

  void factorize(const ResistanceMatrix& r) override {
    const auto t0 = Clock::now();
    const std::size_t n = r.particles();
    // Refactorise when the factor has aged: the iterations its staleness has cost since it was
    // made add up to kStaleFactorisations factorisations (rent or buy), or the last main solve
    // needed more than cg_refresh_iterations, or there is none for this size yet. Costs are
    // counted in operations, not timed, so runs stay deterministic.
    if (factor_.particles() != n ||
        stale_iterations_ >= kStaleFactorisations * factorisation_in_iterations_ ||
        last_main_iterations_ > settings_.cg_refresh_iterations) {
      // Whether to drop weak couplings is decided once per size (and history), from the fill
      // an exact factor would have.
      if (factor_.particles() != n || !drop_decided_) {
        drop_decided_ = true;
        drop_couplings_ = settings_.factor_drop_coupling > 0.0 &&
                          static_cast<double>(BlockLdlt::exact_factor_blocks(r)) >
                              kSparseFactorFill * static_cast<double>(r.off_diagonal().size());
      }
      // A factor without its weak couplings approximates R to a few per cent, far coarser than
      // binary16's rounding (5e-4), and is the large one: its half copy applies 1.6x faster than
      // float on one species (bench/resistance_kernels). An exact factor keeps the float copy,
      // so that a fresh one still solves in one iteration (docs/performance.md).
      const ReducedCopy copy = !single_          ? ReducedCopy::none
                               : drop_couplings_ ? ReducedCopy::half
                                                 : ReducedCopy::single;
      if (drop_couplings_) {
        sparse_.sparsified(r, settings_.factor_drop_coupling);
        factor_.compute(sparse_, copy, kFactorFillDrop);
      } else {
        factor_.compute(r, copy);
      }
      ++stats_.factorizations;
      stats_.factor_non_zeros = 36 * (2 * factor_.factor_blocks() + n);
      last_main_iterations_ = 0;
      stale_iterations_ = 0.0;
      fresh_iterations_ = {-1, -1};
      factorisation_in_iterations_ = factor_.cost_in_iterations(r.off_diagonal().size());
    }
    // Block rows: count, prefix sum, fill.
    row_begin_.assign(n + 1, 0);
    for (std::size_t p = 0; p < n; ++p) row_begin_[p + 1] = 1;
    for (const auto& b : r.off_diagonal()) {
      ++row_begin_[b.i + 1];
      ++row_begin_[b.j + 1];
    }
    for (std::size_t p = 0; p < n; ++p) row_begin_[p + 1] += row_begin_[p];
    column_.resize(row_begin_[n]);
    block_.resize(row_begin_[n]);
    fill_.assign(row_begin_.begin(), row_begin_.end() - 1);
    for (std::size_t p = 0; p < n; ++p) {
      column_[fill_[p]] = static_cast<std::uint32_t>(p);
      block_[fill_[p]++] = r.diagonal()[p];
    }
    for (const auto& b : r.off_diagonal()) {
      column_[fill_[b.i]] = b.j;
      block_[fill_[b.i]++] = b.block;
      column_[fill_[b.j]] = b.i;
      block_[fill_[b.j]++] = b.block.transpose();
    }
    ++stats_.matrix_setups;
    stats_.matrix_non_zeros = r.non_zeros();
    stats_.factorize_seconds += seconds_since(t0);
  }

  // The factor goes too: a resumed run refactorises at its first solve, and so must the original.
  void forget_history() override {
    last_.clear();
    factor_ = BlockLdlt();
    drop_decided_ = false;
  }

  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot) override {
    iterate(b, x, slot, settings_.cg_tolerance);
    last_[slot] = x;
  }

  void solve_to(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot, double tolerance) override {
    iterate(b, x, slot, tolerance);
    last_[slot] = x;
  }

  void solve_probe(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot,
                   double reference_norm) override {
    iterate(b, x, slot, settings_.cg_probe_tolerance, reference_norm);
  }

  void solve_probe_change(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot,
                          double reference_norm) override {
    if (settings_.probe_solve != ProbeSolve::lagged_factor)
      return solve_probe(b, x, slot, reference_norm);
    const auto t0 = Clock::now();
    precondition(b, x);
    ++stats_.solves;
    stats_.solve_seconds += seconds_since(t0);
  }

 private:
  // CG from slot's last solution (or the preconditioned right-hand side) to the tolerance.
  void iterate(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot, double tolerance,
               double reference_norm = 0.0) {
    const auto t0 = Clock::now();
    const auto n = b.size();
    if (static_cast<std::size_t>(slot) >= last_.size()) last_.resize(slot + 1);
    if (last_[slot].size() == n)
      x = last_[slot];
    else
      precondition(b, x);  // a first guess as good as the diagonal allows
    const double b_norm = b.norm();
    if (b_norm == 0.0) {
      x.setZero();
      ++stats_.solves;
      return;
    }
    multiply(x, q_);
    r_ = b - q_;
    int it = 0;
    const double target = tolerance * std::max(b_norm, reference_norm);
    // The residual is tested before each preconditioning: the last one would be of no use, and
    // with the lagged factor it is the cost of an iteration.
    if (r_.norm() > target) {
      precondition(r_, z_);
      p_ = z_;
      double rz = r_.dot(z_);
      while (true) {
        if (++it > settings_.cg_max_iterations)
          throw Error(
              std::string("cg: no convergence to force_balance.") +
              (tolerance == settings_.cg_tolerance ? "cg_tolerance" : "cg_probe_tolerance") +
              " = " + number_text(tolerance) + " in " +
              std::to_string(settings_.cg_max_iterations) + " iterations");
        multiply(p_, q_);
        const double alpha = rz / p_.dot(q_);
        x.noalias() += alpha * p_;
        r_.noalias() -= alpha * q_;
        if (!(r_.norm() > target)) break;
        precondition(r_, z_);
        const double rz_new = r_.dot(z_);
        p_ = z_ + (rz_new / rz) * p_;
        rz = rz_new;
      }
    }
    stats_.cg_iterations += it;
    const bool main = tolerance == settings_.cg_tolerance;
    if (main) last_main_iterations_ = it;
    // Staleness is what a solve takes beyond what its kind took with the fresh factor: one
    // iteration for an exact factor (from a warm start that is not exact), a few for one
    // without weak couplings.
    int& fresh = fresh_iterations_[main ? 0 : 1];
    if (fresh < 0) fresh = std::max(1, it);
    if (it > fresh) stale_iterations_ += it - fresh;
    ++stats_.solves;
    stats_.solve_seconds += seconds_since(t0);
  }

 private:
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    y.resize(x.size());
    for (std::size_t p = 0; p + 1 < row_begin_.size(); ++p) {
      Vec6 acc = Vec6::Zero();
      for (std::size_t k = row_begin_[p]; k < row_begin_[p + 1]; ++k)
        acc.noalias() += block_[k] * x.segment<6>(6 * column_[k]);
      y.segment<6>(6 * p) = acc;
    }
  }
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
    return single_ ? factor_.apply_single(r, z) : factor_.apply(r, z);
  }

  ForceBalanceSettings settings_;
  bool single_;  // the factor applied in single precision (kSingleFactorTolerance)
  BlockLdlt factor_;
  int last_main_iterations_ = 0;
  ResistanceMatrix sparse_;  // R without its weak couplings, factorised instead of R
  bool drop_decided_ = false, drop_couplings_ = false;
  std::array<int, 2> fresh_iterations_{-1, -1};  // of a main and another solve, fresh factor
  double stale_iterations_ = 0.0;  // iterations beyond the fresh factor's since it was made
  double factorisation_in_iterations_ = 0.0;  // what a factorisation costs, in CG iterations
  std::vector<std::size_t> row_begin_, fill_;
  std::vector<std::uint32_t> column_;
  std::vector<Mat6> block_;
  std::vector<Eigen::VectorXd> last_;
  Eigen::VectorXd r_, z_, p_, q_;
};

}  // namespace

std::string_view linear_solver_name(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::ldlt:
      return "ldlt";
    case LinearSolverKind::cg:
      return "cg";
  }
  return "unknown";
}

std::string_view probe_solve_name(ProbeSolve kind) {
  return kind == ProbeSolve::lagged_factor ? "lagged_factor" : "cg";
}

std::unique_ptr<ResistanceSolver> make_resistance_solver(const ForceBalanceSettings& settings) {
  using Lower = Eigen::SparseMatrix<double>;
  switch (settings.solver) {
    case LinearSolverKind::ldlt:
      return std::make_unique<DirectSolver<Eigen::SimplicialLDLT<Lower, Eigen::Lower>>>("ldlt");
    case LinearSolverKind::cg:
      return std::make_unique<ConjugateGradient>(settings);
  }
  throw Error("unknown linear solver");
}

}  // namespace thicken
