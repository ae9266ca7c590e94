#pragma once
// R = R_FU by block rows, for products y = R x that each row computes alone (CG's product; rows
// shared among threads, core/parallel). Holds indices into the ResistanceMatrix it was built
// from, not copies of its blocks: the matrix must outlive it unchanged until the next build.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "thicken/dynamics/resistance_matrix.hpp"

namespace thicken {

class BlockRows {
 public:
  void build(const ResistanceMatrix& r);
  // y = R x. Row p sums its diagonal block, then its off-diagonal blocks in R's order.
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;

 private:
  const ResistanceMatrix* matrix_ = nullptr;
  std::vector<std::size_t> row_begin_, fill_;
  std::vector<std::uint32_t> column_;
  std::vector<std::uint32_t> entry_;  // off-diagonal block index << 1, | 1 where transposed
};

}  // namespace thicken
