#include "thicken/dynamics/block_rows.hpp"

#include "thicken/core/parallel.hpp"

namespace thicken {

void BlockRows::build(const ResistanceMatrix& r) {
  // Count, prefix sum, fill: integers only, no block is copied (copying them was 7 % of a run,
  // docs/performance.md, session 12).
  matrix_ = &r;
  const std::size_t n = r.particles();
  const auto& off = r.off_diagonal();
  row_begin_.assign(n + 1, 0);
  for (const auto& b : off) {
    ++row_begin_[b.i + 1];
    ++row_begin_[b.j + 1];
  }
  for (std::size_t p = 0; p < n; ++p) row_begin_[p + 1] += row_begin_[p];
  column_.resize(row_begin_[n]);
  entry_.resize(row_begin_[n]);
  fill_.assign(row_begin_.begin(), row_begin_.end() - 1);
  for (std::size_t k = 0; k < off.size(); ++k) {
    const auto index = static_cast<std::uint32_t>(k);
    column_[fill_[off[k].i]] = off[k].j;
    entry_[fill_[off[k].i]++] = index << 1;
    column_[fill_[off[k].j]] = off[k].i;
    entry_[fill_[off[k].j]++] = (index << 1) | 1U;  // row j holds the block's transpose
  }
}

void BlockRows::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y.resize(x.size());
  const auto& diagonal = matrix_->diagonal();
  const auto& off = matrix_->off_diagonal();
  parallel_for(diagonal.size(), kParallelMinimum, [&](std::size_t p) {
    Vec6 acc = diagonal[p] * x.segment<6>(6 * p);
    for (std::size_t k = row_begin_[p]; k < row_begin_[p + 1]; ++k) {
      const Mat6& block = off[entry_[k] >> 1].block;
      if (entry_[k] & 1U)
        acc.noalias() += block.transpose() * x.segment<6>(6 * column_[k]);
      else
        acc.noalias() += block * x.segment<6>(6 * column_[k]);
    }
    y.segment<6>(6 * p) = acc;
  });
}

}  // namespace thicken
