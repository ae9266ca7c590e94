#pragma once
// R_FU of the force balance (M3) in 6x6 blocks: one diagonal block per particle (Stokes drag plus
// the ii/jj parts of its lubricated pairs) and one off-diagonal block per lubricated pair.
// Rows and columns per particle: (F_x, F_y, F_z, T_x, T_y, T_z) x (U_x, ..., Omega_z).
// Symmetric; the off-diagonal block of pair (i, j), i < j, is stored once as rows i, columns j.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "thicken/terms/lubrication_functions.hpp"
#include "thicken/terms/pair_hydrodynamics.hpp"

namespace thicken {

class ResistanceMatrix {
 public:
  struct OffDiagonal {
    std::uint32_t i;
    std::uint32_t j;
    Mat6 block;  // rows i, columns j
  };

  // Starts a new matrix with drag only: translational[i] on F-U, rotational[i] on T-Omega.
  void reset(std::span<const double> translational, std::span<const double> rotational);
  void add_pair(std::uint32_t i, std::uint32_t j, const PairResistance& r);
  // A resistance term's pair: its blocks from its resistance functions (pair_resistance).
  void add_pair(const PairHydrodynamics& pair) {
    add_pair(pair.i, pair.j, pair_resistance(pair.coefficients, pair.normal));
  }

  std::size_t particles() const { return diagonal_.size(); }
  std::size_t dimension() const { return 6 * diagonal_.size(); }
  const std::vector<Mat6>& diagonal() const { return diagonal_; }
  const std::vector<OffDiagonal>& off_diagonal() const { return off_diagonal_; }

  // y = R x for 6N vectors.
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  // The lower triangle as a compressed-column sparse matrix (for direct factorisations).
  void lower_triangle(Eigen::SparseMatrix<double>& out) const;
  // The same diagonal with only the off-diagonal blocks whose coupling max|B_ij| /
  // sqrt(max|D_i| max|D_j|) is at least `threshold`: still symmetric positive definite (each pair's
  // resistance is, and so is its diagonal part alone), and much sparser.
  void sparsified(const ResistanceMatrix& r, double threshold);
  // Number of stored non-zeros of the full symmetric matrix.
  std::size_t non_zeros() const { return 36 * (diagonal_.size() + 2 * off_diagonal_.size()); }

 private:
  std::vector<Mat6> diagonal_;
  std::vector<OffDiagonal> off_diagonal_;  // in the order added
};

}  // namespace thicken
