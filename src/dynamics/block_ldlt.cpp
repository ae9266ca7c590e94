#include "thicken/dynamics/block_ldlt.hpp"

#include <Eigen/Cholesky>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <numeric>

#include "thicken/core/error.hpp"

namespace thicken {

// Ordering, elimination tree and the rows of L (the symbolic analysis, on particles, not on 6N
// scalars: every structural non-zero of L is a full 6x6 block).
void BlockLdlt::analyse(const ResistanceMatrix& r) {
  n_ = r.particles();
  const auto n = static_cast<int>(n_);
  std::vector<Eigen::Triplet<int>> entries;
  entries.reserve(n_ + 2 * r.off_diagonal().size());
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, 1);
  for (const auto& b : r.off_diagonal()) {
    entries.emplace_back(static_cast<int>(b.i), static_cast<int>(b.j), 1);
    entries.emplace_back(static_cast<int>(b.j), static_cast<int>(b.i), 1);
  }
  Eigen::SparseMatrix<int> graph(n, n);
  graph.setFromTriplets(entries.begin(), entries.end());
  Eigen::AMDOrdering<int>::PermutationType inverse;
  Eigen::AMDOrdering<int>()(graph, inverse);
  old_of_new_.assign(inverse.indices().data(), inverse.indices().data() + n);
  new_of_old_.resize(n_);
  for (std::size_t k = 0; k < n_; ++k) new_of_old_[old_of_new_[k]] = static_cast<std::uint32_t>(k);

  // R's lower pattern in the new order, row by row.
  std::vector<std::vector<std::uint32_t>> lower(n_);
  for (const auto& b : r.off_diagonal()) {
    const std::uint32_t p = new_of_old_[b.i], q = new_of_old_[b.j];
    lower[std::max(p, q)].push_back(std::min(p, q));
  }
  // Elimination tree (Liu's algorithm with path compression), then the row patterns of L: row i
  // holds every node on the tree paths from R's entries of row i up to i.
  std::vector<int> parent(n_, -1), ancestor(n_, -1), mark(n_, -1);
  row_begin_.assign(n_ + 1, 0);
  std::vector<std::vector<std::uint32_t>> rows(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::uint32_t j : lower[i]) {
      for (int k = static_cast<int>(j); k != -1 && k < static_cast<int>(i);) {
        const int next = ancestor[k];
        ancestor[k] = static_cast<int>(i);
        if (next == -1) parent[k] = static_cast<int>(i);
        k = next;
      }
    }
    mark[i] = static_cast<int>(i);
    for (std::uint32_t j : lower[i]) {
      for (int k = static_cast<int>(j); mark[k] != static_cast<int>(i); k = parent[k]) {
        rows[i].push_back(static_cast<std::uint32_t>(k));
        mark[k] = static_cast<int>(i);
      }
    }
    std::sort(rows[i].begin(), rows[i].end());
    row_begin_[i + 1] = row_begin_[i] + rows[i].size();
  }
  column_.resize(row_begin_[n_]);
  for (std::size_t i = 0; i < n_; ++i)
    std::copy(rows[i].begin(), rows[i].end(), column_.begin() + row_begin_[i]);
}

std::size_t BlockLdlt::exact_factor_blocks(const ResistanceMatrix& r) {
  BlockLdlt symbolic;
  symbolic.analyse(r);
  return symbolic.column_.size();
}

void BlockLdlt::compute(const ResistanceMatrix& r) {
  analyse(r);
  l_.assign(column_.size(), Mat6::Zero());
  d_.resize(n_);
  d_inverse_.resize(n_);
  for (std::size_t p = 0; p < n_; ++p) d_[new_of_old_[p]] = r.diagonal()[p];
  for (const auto& b : r.off_diagonal()) {
    const std::uint32_t p = new_of_old_[b.i], q = new_of_old_[b.j];
    const std::uint32_t row = std::max(p, q), col = std::min(p, q);
    const auto first = column_.begin() + static_cast<std::ptrdiff_t>(row_begin_[row]);
    const auto last = column_.begin() + static_cast<std::ptrdiff_t>(row_begin_[row + 1]);
    const auto at = static_cast<std::size_t>(std::lower_bound(first, last, col) - column_.begin());
    l_[at] += p > q ? b.block : Mat6(b.block.transpose());  // stored as rows i, columns j
  }
  // Up-looking: L_ik = (R_ik - sum_{m<k} L_im D_m L_km^T) D_k^-1, D_i = R_ii - sum_k L_ik D_k
  // L_ik^T. Row i's products L_im D_m are kept (in w) as they are made: one 6x6 product per
  // update instead of two.
  std::size_t longest = 0;
  for (std::size_t i = 0; i < n_; ++i)
    longest = std::max(longest, row_begin_[i + 1] - row_begin_[i]);
  std::vector<Mat6> w(longest);
  updates_ = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const std::size_t begin = row_begin_[i], end = row_begin_[i + 1];
    Mat6 d = d_[i];
    for (std::size_t p = begin; p < end; ++p) {
      const std::uint32_t k = column_[p];
      Mat6 s = l_[p];
      std::size_t q = row_begin_[k];
      const std::size_t q_end = row_begin_[k + 1];
      for (std::size_t t = begin; t < p && q < q_end;) {
        if (column_[t] < column_[q]) {
          ++t;
        } else if (column_[q] < column_[t]) {
          ++q;
        } else {
          s.noalias() -= w[t - begin] * l_[q].transpose();
          ++updates_;
          ++t;
          ++q;
        }
      }
      w[p - begin] = s;  // = L_ik D_k
      l_[p].noalias() = s * d_inverse_[k];
      d.noalias() -= l_[p] * s.transpose();  // L_ik D_k L_ik^T = L_ik s^T, since s = L_ik D_k
    }
    const Eigen::LLT<Mat6> llt(d);
    if (llt.info() != Eigen::Success || !(llt.matrixLLT().diagonal().minCoeff() > 0.0))
      throw Error("block LDL^T: the resistance matrix is not positive definite at particle " +
                  std::to_string(old_of_new_[i]));
    d_[i] = d;
    d_inverse_[i] = llt.solve(Mat6::Identity());
  }
  if (!single_copy_) return;
  l_single_.resize(l_.size());
  for (std::size_t p = 0; p < l_.size(); ++p) l_single_[p] = l_[p].cast<float>();
  d_inverse_single_.resize(n_);
  for (std::size_t p = 0; p < n_; ++p) d_inverse_single_[p] = d_inverse_[p].cast<float>();
}

double BlockLdlt::cost_in_iterations(std::size_t matrix_blocks) const {
  // In 6x6-by-6x6 products: compute's updates, its two products per block of L and about three
  // per pivot; an iteration's 6x6-by-6 products (R's block rows, L, L^T, D^-1) are a sixth each.
  const double blocks = static_cast<double>(column_.size()), n = static_cast<double>(n_);
  const double compute = static_cast<double>(updates_) + 2.0 * blocks + 3.0 * n;
  const double iteration = (2.0 * (static_cast<double>(matrix_blocks) + n) + 2.0 * blocks) / 6.0;
  return compute / iteration;
}

namespace {

// (L D L^T)^-1 in place on w, in the arithmetic of Scalar: L y = w, then y <- D^-1 y, then
// L^T z = y (row i is final once the later rows have scattered into it).
template <typename Scalar>
void substitute(const std::vector<std::size_t>& row_begin, const std::vector<std::uint32_t>& column,
                const std::vector<Eigen::Matrix<Scalar, 6, 6>>& l,
                const std::vector<Eigen::Matrix<Scalar, 6, 6>>& d_inverse,
                Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& w) {
  using Vec = Eigen::Matrix<Scalar, 6, 1>;
  const std::size_t n = d_inverse.size();
  for (std::size_t i = 0; i < n; ++i) {
    Vec acc = w.template segment<6>(6 * i);
    for (std::size_t p = row_begin[i]; p < row_begin[i + 1]; ++p)
      acc.noalias() -= l[p] * w.template segment<6>(6 * column[p]);
    w.template segment<6>(6 * i) = acc;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec y = w.template segment<6>(6 * i);
    w.template segment<6>(6 * i).noalias() = d_inverse[i] * y;
  }
  for (std::size_t i = n; i-- > 0;) {
    const Vec zi = w.template segment<6>(6 * i);
    for (std::size_t p = row_begin[i]; p < row_begin[i + 1]; ++p)
      w.template segment<6>(6 * column[p]).noalias() -= l[p].transpose() * zi;
  }
}

}  // namespace

void BlockLdlt::apply(const Eigen::VectorXd& x, Eigen::VectorXd& z) const {
  work_.resize(x.size());
  for (std::size_t k = 0; k < n_; ++k) work_.segment<6>(6 * k) = x.segment<6>(6 * old_of_new_[k]);
  substitute(row_begin_, column_, l_, d_inverse_, work_);
  z.resize(x.size());
  for (std::size_t k = 0; k < n_; ++k) z.segment<6>(6 * old_of_new_[k]) = work_.segment<6>(6 * k);
}

void BlockLdlt::apply_single(const Eigen::VectorXd& x, Eigen::VectorXd& z) const {
  if (!single_copy_) throw Error("block LDL^T: apply_single on a factor made without single_copy");
  work_single_.resize(x.size());
  for (std::size_t k = 0; k < n_; ++k)
    work_single_.segment<6>(6 * k) = x.segment<6>(6 * old_of_new_[k]).cast<float>();
  substitute(row_begin_, column_, l_single_, d_inverse_single_, work_single_);
  z.resize(x.size());
  for (std::size_t k = 0; k < n_; ++k)
    z.segment<6>(6 * old_of_new_[k]) = work_single_.segment<6>(6 * k).cast<double>();
}

}  // namespace thicken
