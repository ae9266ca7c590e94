#include "thicken/dynamics/resistance_matrix.hpp"

#include <algorithm>
#include <cmath>

namespace thicken {

void ResistanceMatrix::reset(std::span<const double> translational,
                             std::span<const double> rotational) {
  diagonal_.resize(translational.size());
  for (std::size_t i = 0; i < translational.size(); ++i) {
    diagonal_[i].setZero();
    diagonal_[i].topLeftCorner<3, 3>().diagonal().setConstant(translational[i]);
    diagonal_[i].bottomRightCorner<3, 3>().diagonal().setConstant(rotational[i]);
  }
  off_diagonal_.clear();
}

void ResistanceMatrix::add_pair(std::uint32_t i, std::uint32_t j, const PairResistance& r) {
  diagonal_[i] += r.ii;
  diagonal_[j] += r.jj;
  off_diagonal_.push_back({i, j, r.ij});
}

void ResistanceMatrix::sparsified(const ResistanceMatrix& r, double threshold) {
  diagonal_ = r.diagonal_;
  off_diagonal_.clear();
  std::vector<double> scale(diagonal_.size());
  for (std::size_t p = 0; p < diagonal_.size(); ++p) scale[p] = diagonal_[p].cwiseAbs().maxCoeff();
  for (const auto& b : r.off_diagonal_)
    if (b.block.cwiseAbs().maxCoeff() >= threshold * std::sqrt(scale[b.i] * scale[b.j]))
      off_diagonal_.push_back(b);
}

void ResistanceMatrix::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y.resize(x.size());
  for (std::size_t p = 0; p < diagonal_.size(); ++p)
    y.segment<6>(6 * p).noalias() = diagonal_[p] * x.segment<6>(6 * p);
  for (const auto& b : off_diagonal_) {
    y.segment<6>(6 * b.i).noalias() += b.block * x.segment<6>(6 * b.j);
    y.segment<6>(6 * b.j).noalias() += b.block.transpose() * x.segment<6>(6 * b.i);
  }
}

void ResistanceMatrix::lower_triangle(Eigen::SparseMatrix<double>& out) const {
  // Column block c holds the lower part of diagonal block c and the blocks (rows j, cols c) of
  // the pairs (c, j), j > c, i.e. the transposes of the stored blocks. Filled directly in CSC.
  const auto n = static_cast<Eigen::Index>(dimension());
  std::vector<std::vector<const OffDiagonal*>> below(diagonal_.size());
  for (const auto& b : off_diagonal_) {
    if (b.i < b.j)
      below[b.i].push_back(&b);
    else
      below[b.j].push_back(&b);
  }
  for (auto& column : below)
    std::sort(column.begin(), column.end(), [](const OffDiagonal* a, const OffDiagonal* b) {
      return std::max(a->i, a->j) < std::max(b->i, b->j);
    });
  Eigen::Index nnz = 0;
  for (std::size_t c = 0; c < diagonal_.size(); ++c)
    nnz += 21 + 36 * static_cast<Eigen::Index>(below[c].size());
  out.resize(n, n);
  out.resizeNonZeros(nnz);
  auto* outer = out.outerIndexPtr();
  auto* inner = out.innerIndexPtr();
  auto* value = out.valuePtr();
  using StorageIndex = Eigen::SparseMatrix<double>::StorageIndex;
  StorageIndex k = 0;
  for (std::size_t c = 0; c < diagonal_.size(); ++c) {
    for (int col = 0; col < 6; ++col) {
      outer[6 * c + col] = k;
      for (int row = col; row < 6; ++row) {
        inner[k] = static_cast<StorageIndex>(6 * c + row);
        value[k++] = diagonal_[c](row, col);
      }
      for (const OffDiagonal* b : below[c]) {
        const std::uint32_t r = std::max(b->i, b->j);
        for (int row = 0; row < 6; ++row) {
          inner[k] = static_cast<StorageIndex>(6 * r + row);
          // Block (rows r, cols c) is the transpose of the stored (rows c, cols r) when c = b.i.
          value[k++] = b->i == c ? b->block(col, row) : b->block(row, col);
        }
      }
    }
  }
  outer[n] = k;
}

}  // namespace thicken
