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

// The reduced-precision copy of the factor that compute keeps for apply_single: none; L and D^-1
// rounded to float; or L rounded to IEEE binary16 (D^-1 in float), which halves the memory the
// substitutions stream where the factor outgrows the caches. Half needs AVX-512 (its registers
// convert binary16 to float); elsewhere, and where an entry of L is beyond binary16's range,
// compute keeps the float copy instead (reduced_copy() says which).
enum class ReducedCopy : std::uint8_t { none, single, half };

class BlockLdlt {
 public:
  // Orders, analyses and factorises r, and keeps the reduced copy asked for. fill_drop > 0
  // makes an incomplete factor: a block of L whose coupling max|L_ik D_k| /
  // sqrt(max|D_k| max|R_ii|) is below it is dropped as it is made, and where that leaves a pivot
  // that is not positive definite the factor is made exactly instead (dropped_blocks() is then
  // 0). Throws Error if a pivot block of the exact factor is not positive definite (R is
  // symmetric positive definite, so only a broken matrix gets there).
  void compute(const ResistanceMatrix& r, ReducedCopy copy = ReducedCopy::none,
               double fill_drop = 0.0);
  // z = (L D L^T)^-1 x in the original particle order. z must not alias x.
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& z) const;
  // The same over the reduced copy, the substitutions in float: about 1e-7 relative error from
  // the float copy, 1e-3 from the half copy, against apply's. For a preconditioner, whose own
  // error (the factor's age, its dropped couplings) is larger. Needs a factor made with a
  // reduced copy.
  void apply_single(const Eigen::VectorXd& x, Eigen::VectorXd& z) const;
  ReducedCopy reduced_copy() const { return copy_; }
  // Whether this build can keep the half copy.
  static bool half_copy_available();
  std::size_t particles() const { return n_; }
  std::size_t factor_blocks() const { return column_.size(); }    // off-diagonal blocks of L
  std::size_t dropped_blocks() const { return dropped_blocks_; }  // by the last compute
  // The blocks of L the factor's storage has room for: no more than twice factor_blocks(), so
  // that an incomplete factor's memory is that of the blocks it keeps.
  std::size_t stored_blocks() const { return l_.capacity(); }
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
  void analyse(const ResistanceMatrix& r);  // the ordering and the exact factor's pattern
  bool factorise(const ResistanceMatrix& r, double fill_drop);  // false: an incomplete one broke
  bool keep_half_copy();  // false (and nothing kept) where an entry is beyond binary16's range
  void apply_half(Eigen::VectorXf& w) const;

  ReducedCopy copy_ = ReducedCopy::none;
  std::size_t n_ = 0;
  std::size_t updates_ = 0;
  std::size_t dropped_blocks_ = 0;
  std::vector<std::uint32_t> old_of_new_, new_of_old_;
  std::vector<std::size_t> pattern_begin_;  // the exact factor's rows, as row_begin_ and column_
  std::vector<std::uint32_t> pattern_column_;
  std::vector<std::size_t> row_begin_;  // row i of L: entries row_begin_[i] .. row_begin_[i+1]
  std::vector<std::uint32_t> column_;   // increasing within a row, all < i
  std::vector<Mat6> l_;                 // L's blocks
  std::vector<Mat6> d_, d_inverse_;     // pivot blocks and their inverses
  using Mat6f = Eigen::Matrix<float, 6, 6>;
  std::vector<Mat6f> l_single_, d_inverse_single_;  // the float copy (d_inverse_single_ also
                                                    // serves the half copy)
  // The half copy: L's blocks in binary16 by rows (each column-major, as l_), and their
  // transposes by columns of L, so that both substitutions read blocks in the order they are
  // stored. Column k of L: entries column_begin_[k] .. column_begin_[k+1], of rows row_of_[q].
  std::vector<std::uint16_t> l_half_, l_transposed_half_;
  std::vector<std::size_t> column_begin_;
  std::vector<std::uint32_t> row_of_;
  mutable Eigen::VectorXd work_;
  mutable Eigen::VectorXf work_single_;
};

}  // namespace thicken
