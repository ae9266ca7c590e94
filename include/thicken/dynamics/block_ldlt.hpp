#pragma once
// Exact LDL^T of R_FU in 6x6 blocks: L unit lower block triangular, D block diagonal, in an
// approximate-minimum-degree ordering of the particles. Kept in blocks so that its triangular
// solves run the same vectorised 6x6 kernel as CG's matrix product: a solve costs about three
// matrix products. Used as CG's preconditioner, factorised rarely and reused while the
// configuration drifts (dynamics/resistance_solver.cpp, docs/performance.md "Preconditioners").
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "thicken/dynamics/resistance_matrix.hpp"

namespace thicken {

class BlockLdlt {
 public:
  // single_copy: compute also keeps the factor rounded to float, for apply_single.
  explicit BlockLdlt(bool single_copy = false) : single_copy_(single_copy) {}
  // Orders, analyses and factorises r. Throws Error if a pivot block is not positive definite
  // (R is symmetric positive definite, so only a broken matrix gets there).
  void compute(const ResistanceMatrix& r);
  // z = (L D L^T)^-1 x in the original particle order. z must not alias x.
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& z) const;
  // The same with the factor rounded to single precision and the substitutions done in single:
  // about 1e-7 relative error, half the memory traffic of apply and twice its SIMD width. For a
  // preconditioner, whose own error (the factor's age) is orders of magnitude larger. Needs a
  // factor made with single_copy.
  void apply_single(const Eigen::VectorXd& x, Eigen::VectorXd& z) const;
  std::size_t particles() const { return n_; }
  std::size_t factor_blocks() const { return column_.size(); }  // off-diagonal blocks of L
  // The off-diagonal blocks of L an exact factor of r would have: its ordering and symbolic
  // analysis only, no arithmetic.
  static std::size_t exact_factor_blocks(const ResistanceMatrix& r);
  // The 6x6 updates L_im D_m L_km^T the last compute made.
  std::size_t updates() const { return updates_; }
  // What the last compute cost, in preconditioned CG iterations (an apply and a product with R,
  // which has matrix_blocks off-diagonal blocks), counted in operations: within 25 % of the
  // measured ratio (bench/resistance_kernels).
  double cost_in_iterations(std::size_t matrix_blocks) const;

 private:
  void analyse(const ResistanceMatrix& r);

  bool single_copy_ = false;
  std::size_t n_ = 0;
  std::size_t updates_ = 0;
  std::vector<std::uint32_t> old_of_new_, new_of_old_;
  std::vector<std::size_t> row_begin_;  // row i of L: entries row_begin_[i] .. row_begin_[i+1]
  std::vector<std::uint32_t> column_;   // increasing within a row, all < i
  std::vector<Mat6> l_;                 // L's blocks (R's blocks while factorising)
  std::vector<Mat6> d_, d_inverse_;     // pivot blocks and their inverses
  using Mat6f = Eigen::Matrix<float, 6, 6>;
  std::vector<Mat6f> l_single_, d_inverse_single_;  // the same, rounded for apply_single
  mutable Eigen::VectorXd work_;
  mutable Eigen::VectorXf work_single_;
};

}  // namespace thicken
