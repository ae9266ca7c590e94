#include "thicken/dynamics/block_ldlt.hpp"

#include <Eigen/Cholesky>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

#if defined(__AVX512F__)
#include <immintrin.h>
#define THICKEN_AVX512 1
#endif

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
  pattern_begin_.assign(n_ + 1, 0);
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
    pattern_begin_[i + 1] = pattern_begin_[i] + rows[i].size();
  }
  pattern_column_.resize(pattern_begin_[n_]);
  for (std::size_t i = 0; i < n_; ++i)
    std::copy(rows[i].begin(), rows[i].end(), pattern_column_.begin() + pattern_begin_[i]);
}

std::size_t BlockLdlt::exact_factor_blocks(const ResistanceMatrix& r) {
  BlockLdlt symbolic;
  symbolic.analyse(r);
  return symbolic.pattern_column_.size();
}

namespace {

// A block less a sum of products a b^T of 6x6 blocks, accumulated.
#if defined(THICKEN_AVX512)
// Column c of the block, 6 lanes of a register, takes a column of a times the broadcast entry
// (c, m) of b for each m: 36 fused multiply-adds on two sets of six accumulators, so that no
// chain waits on the last: 1.8x faster factorisations than Eigen's fixed-size product on one
// species, 1.4x on the N = 2000 mixture (bench/resistance_kernels).
class BlockLessProducts {
 public:
  explicit BlockLessProducts(const Mat6& r) {
#pragma GCC unroll 6
    for (int c = 0; c < 6; ++c) {
      even_[c] = _mm512_maskz_loadu_pd(kSix, r.data() + 6 * c);
      odd_[c] = _mm512_setzero_pd();
    }
  }
  void subtract(const Mat6& a, const Mat6& b) {
    const double* x = a.data();
    const double* y = b.data();
#pragma GCC unroll 3
    for (int m = 0; m < 6; m += 2) {
      const __m512d a0 = _mm512_maskz_loadu_pd(kSix, x + 6 * m);
      const __m512d a1 = _mm512_maskz_loadu_pd(kSix, x + 6 * (m + 1));
#pragma GCC unroll 6
      for (int c = 0; c < 6; ++c) {
        even_[c] = _mm512_fnmadd_pd(a0, _mm512_set1_pd(y[6 * m + c]), even_[c]);
        odd_[c] = _mm512_fnmadd_pd(a1, _mm512_set1_pd(y[6 * (m + 1) + c]), odd_[c]);
      }
    }
  }
  Mat6 result() const {
    Mat6 s;
#pragma GCC unroll 6
    for (int c = 0; c < 6; ++c)
      _mm512_mask_storeu_pd(s.data() + 6 * c, kSix, _mm512_add_pd(even_[c], odd_[c]));
    return s;
  }

 private:
  static constexpr __mmask8 kSix = 0x3f;
  __m512d even_[6], odd_[6];
};
#else
class BlockLessProducts {
 public:
  explicit BlockLessProducts(const Mat6& r) : s_(r) {}
  void subtract(const Mat6& a, const Mat6& b) { s_.noalias() -= a * b.transpose(); }
  Mat6 result() const { return s_; }

 private:
  Mat6 s_;
};
#endif

// r - sum of w_t L_q^T over the columns that row i's blocks made so far (t) and row k's blocks
// (q) have in common: the merge of two increasing lists, and the factorisation's innermost loop
// (9.2 M updates for one species' complete factor at N = 2000).
Mat6 updated_block(const Mat6& r, const std::uint32_t* columns_i, std::size_t count_i,
                   const Mat6* w, const std::uint32_t* columns_k, std::size_t count_k,
                   const Mat6* l_k, std::size_t& updates) {
  BlockLessProducts s(r);
  for (std::size_t t = 0, q = 0; t < count_i && q < count_k;) {
    if (columns_i[t] < columns_k[q]) {
      ++t;
    } else if (columns_k[q] < columns_i[t]) {
      ++q;
    } else {
      s.subtract(w[t], l_k[q]);
      ++updates;
      ++t;
      ++q;
    }
  }
  return s.result();
}

// A block of R below the diagonal in the new order: its column there and its index in R.
struct LowerBlock {
  std::uint32_t column, block;
};

}  // namespace

bool BlockLdlt::factorise(const ResistanceMatrix& r, double fill_drop) {
  analyse(r);
  // R's blocks by row of the new order, each row by column, to be read as row i is made.
  const auto& blocks = r.off_diagonal();
  const auto row_of = [&](const auto& b) { return std::max(new_of_old_[b.i], new_of_old_[b.j]); };
  std::vector<std::size_t> lower_begin(n_ + 1, 0);
  for (const auto& b : blocks) ++lower_begin[row_of(b) + 1];
  std::partial_sum(lower_begin.begin(), lower_begin.end(), lower_begin.begin());
  std::vector<LowerBlock> lower(blocks.size());
  {
    std::vector<std::size_t> fill(lower_begin.begin(), lower_begin.end() - 1);
    for (std::size_t e = 0; e < blocks.size(); ++e)
      lower[fill[row_of(blocks[e])]++] = {
          std::min(new_of_old_[blocks[e].i], new_of_old_[blocks[e].j]),
          static_cast<std::uint32_t>(e)};
  }
  for (std::size_t i = 0; i < n_; ++i)
    std::sort(lower.begin() + static_cast<std::ptrdiff_t>(lower_begin[i]),
              lower.begin() + static_cast<std::ptrdiff_t>(lower_begin[i + 1]),
              [](const LowerBlock& a, const LowerBlock& b) { return a.column < b.column; });

  d_.resize(n_);
  d_inverse_.resize(n_);
  for (std::size_t p = 0; p < n_; ++p) d_[new_of_old_[p]] = r.diagonal()[p];
  // Up-looking: L_ik = (R_ik - sum_{m<k} L_im D_m L_km^T) D_k^-1, D_i = R_ii - sum_k L_ik D_k
  // L_ik^T, over the symbolic pattern of row i. Only the blocks kept are stored (a dropped one is
  // zero), so the factor's memory is that of the blocks it keeps. Row i's products L_im D_m are
  // kept (in w) as they are made: one 6x6 product per update instead of two.
  std::size_t longest = 0;
  for (std::size_t i = 0; i < n_; ++i)
    longest = std::max(longest, pattern_begin_[i + 1] - pattern_begin_[i]);
  std::vector<Mat6> w(longest);
  row_begin_.assign(n_ + 1, 0);
  column_.clear();
  l_.clear();
  if (fill_drop == 0.0) {  // an exact factor fills the pattern
    column_.reserve(pattern_column_.size());
    l_.reserve(pattern_column_.size());
  }
  updates_ = 0;
  dropped_blocks_ = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const std::size_t row_start = column_.size();
    const double r_ii = d_[i].cwiseAbs().maxCoeff();
    Mat6 d = d_[i];
    std::size_t next = lower_begin[i];
    for (std::size_t p = pattern_begin_[i]; p < pattern_begin_[i + 1]; ++p) {
      const std::uint32_t k = pattern_column_[p];
      Mat6 r_ik = Mat6::Zero();
      for (; next < lower_begin[i + 1] && lower[next].column == k; ++next) {
        const auto& b = blocks[lower[next].block];
        r_ik += new_of_old_[b.i] > new_of_old_[b.j] ? b.block : Mat6(b.block.transpose());
      }
      const std::size_t k_begin = row_begin_[k];
      const Mat6 s = updated_block(r_ik, column_.data() + row_start, column_.size() - row_start,
                                   w.data(), column_.data() + k_begin, row_begin_[k + 1] - k_begin,
                                   l_.data() + k_begin, updates_);
      // s = L_ik D_k couples i and k as R's blocks do: weak, it is dropped (a zero block).
      if (fill_drop > 0.0 &&
          s.cwiseAbs().maxCoeff() < fill_drop * std::sqrt(d_[k].cwiseAbs().maxCoeff() * r_ii)) {
        ++dropped_blocks_;
        continue;
      }
      w[column_.size() - row_start] = s;
      column_.push_back(k);
      l_.push_back(s * d_inverse_[k]);
      d.noalias() -= l_.back() * s.transpose();  // L_ik D_k L_ik^T = L_ik s^T, since s = L_ik D_k
    }
    assert(next == lower_begin[i + 1]);  // every block of R lies on the pattern
    row_begin_[i + 1] = column_.size();
    const Eigen::LLT<Mat6> llt(d);
    if (llt.info() != Eigen::Success || !(llt.matrixLLT().diagonal().minCoeff() > 0.0)) {
      if (fill_drop > 0.0) return false;
      throw Error("block LDL^T: the resistance matrix is not positive definite at particle " +
                  std::to_string(old_of_new_[i]));
    }
    d_[i] = d;
    d_inverse_[i] = llt.solve(Mat6::Identity());
  }
  // An exact factor (an incomplete one's fallback) leaves room for the whole pattern: not kept.
  if (l_.capacity() > 2 * l_.size()) {
    l_.shrink_to_fit();
    column_.shrink_to_fit();
  }
  return true;
}

void BlockLdlt::compute(const ResistanceMatrix& r, ReducedCopy copy, double fill_drop) {
  copy_ = ReducedCopy::none;
  l_single_.clear();
  l_half_.clear();
  l_transposed_half_.clear();
  // An incomplete factor can meet a pivot that is not positive definite: then it is made exactly.
  if (!factorise(r, fill_drop)) factorise(r, 0.0);
  if (copy == ReducedCopy::none) return;
  d_inverse_single_.resize(n_);
  for (std::size_t p = 0; p < n_; ++p) d_inverse_single_[p] = d_inverse_[p].cast<float>();
  if (copy == ReducedCopy::half && keep_half_copy()) {
    copy_ = ReducedCopy::half;
    return;
  }
  l_single_.resize(l_.size());
  for (std::size_t p = 0; p < l_.size(); ++p) l_single_[p] = l_[p].cast<float>();
  copy_ = ReducedCopy::single;
}

bool BlockLdlt::half_copy_available() {
#if defined(THICKEN_AVX512)
  return true;
#else
  return false;
#endif
}

bool BlockLdlt::keep_half_copy() {
#if defined(THICKEN_AVX512)
  constexpr double kLargestHalf = 65504.0;
  for (const Mat6& b : l_)
    if (!(b.cwiseAbs().maxCoeff() <= kLargestHalf)) return false;
  // Columns of L: count, prefix sum, fill (rows increasing within a column).
  column_begin_.assign(n_ + 1, 0);
  for (const std::uint32_t k : column_) ++column_begin_[k + 1];
  std::partial_sum(column_begin_.begin(), column_begin_.end(), column_begin_.begin());
  std::vector<std::size_t> fill(column_begin_.begin(), column_begin_.end() - 1);
  row_of_.resize(column_.size());
  std::vector<std::size_t> position(column_.size());  // where row entry p goes in column order
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t p = row_begin_[i]; p < row_begin_[i + 1]; ++p) {
      position[p] = fill[column_[p]]++;
      row_of_[position[p]] = static_cast<std::uint32_t>(i);
    }
  l_half_.resize(36 * l_.size());
  l_transposed_half_.resize(36 * l_.size());
  const auto half = [](double x) {
    const __m128i h = _mm_cvtps_ph(_mm_set_ss(static_cast<float>(x)), _MM_FROUND_TO_NEAREST_INT);
    return static_cast<std::uint16_t>(_mm_extract_epi16(h, 0));
  };
  for (std::size_t p = 0; p < l_.size(); ++p) {
    const Mat6 t = l_[p].transpose();
    for (int e = 0; e < 36; ++e) {
      l_half_[36 * p + e] = half(l_[p].data()[e]);
      l_transposed_half_[36 * position[p] + e] = half(t.data()[e]);
    }
  }
  return true;
#else
  return false;
#endif
}

double BlockLdlt::cost_in_iterations(std::size_t matrix_blocks) const {
  // In 6x6-by-6x6 products: compute's updates, its two products per block of L and about three
  // per pivot; an iteration's 6x6-by-6 products (R's block rows, L, L^T, D^-1) are a sixth each.
  const double blocks = static_cast<double>(column_.size()), n = static_cast<double>(n_);
  const double compute = static_cast<double>(updates_) + 2.0 * blocks + 3.0 * n;
  // A block of the half copy streams half the bytes, and the substitutions are memory-bound.
  const double l_weight = copy_ == ReducedCopy::half ? 0.5 : 1.0;
  const double iteration =
      (2.0 * (static_cast<double>(matrix_blocks) + n) + 2.0 * l_weight * blocks) / 6.0;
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

#if defined(THICKEN_AVX512)
namespace {

// w_i -= sum over the blocks B_p of row i of B_p w_(index_p), the blocks column-major in
// binary16, for i = first, first + step, ... (step -1: backwards). Each block is read as 36
// lanes of three registers and multiplied lane by lane with w_(index_p) spread to match (lane
// 6c + r takes w_c); the row's 36 sums are folded to 6 once at its end. Memory-bound where the
// factor outgrows the caches, so half the bytes of float is about twice as fast
// (bench/resistance_kernels).
void subtract_half_rows(const std::vector<std::size_t>& begin,
                        const std::vector<std::uint32_t>& index, const std::uint16_t* blocks,
                        std::size_t n, bool backwards, float* w) {
  alignas(64) static const int spread[3][16] = {{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2},
                                                {2, 2, 3, 3, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 5, 5},
                                                {5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5}};
  const __m512i s0 = _mm512_load_si512(spread[0]), s1 = _mm512_load_si512(spread[1]),
                s2 = _mm512_load_si512(spread[2]);
  for (std::size_t step = 0; step < n; ++step) {
    const std::size_t i = backwards ? n - 1 - step : step;
    if (begin[i] == begin[i + 1]) continue;
    __m512 a0 = _mm512_setzero_ps(), a1 = _mm512_setzero_ps(), a2 = _mm512_setzero_ps();
    for (std::size_t p = begin[i]; p < begin[i + 1]; ++p) {
      const __m512 x = _mm512_maskz_loadu_ps(0x3f, w + 6 * static_cast<std::size_t>(index[p]));
      const std::uint16_t* b = blocks + 36 * p;
      a0 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(b))),
                           _mm512_permutexvar_ps(s0, x), a0);
      a1 = _mm512_fmadd_ps(
          _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + 16))),
          _mm512_permutexvar_ps(s1, x), a1);
      a2 = _mm512_fmadd_ps(_mm512_cvtph_ps(_mm256_maskz_loadu_epi16(0xf, b + 32)),
                           _mm512_permutexvar_ps(s2, x), a2);
    }
    alignas(64) float sum[48];
    _mm512_store_ps(sum, a0);
    _mm512_store_ps(sum + 16, a1);
    _mm512_store_ps(sum + 32, a2);
    for (std::size_t r = 0; r < 6; ++r) {
      float v = 0.0f;
      for (std::size_t c = 0; c < 6; ++c) v += sum[6 * c + r];
      w[6 * i + r] -= v;
    }
  }
}

}  // namespace
#endif

void BlockLdlt::apply_half(Eigen::VectorXf& w) const {
#if defined(THICKEN_AVX512)
  // L y = w by rows of L; y <- D^-1 y; L^T z = y by rows of L^T (columns of L), from the last.
  subtract_half_rows(row_begin_, column_, l_half_.data(), n_, false, w.data());
  for (std::size_t i = 0; i < n_; ++i) {
    const Eigen::Matrix<float, 6, 1> y = w.segment<6>(6 * i);
    w.segment<6>(6 * i).noalias() = d_inverse_single_[i] * y;
  }
  subtract_half_rows(column_begin_, row_of_, l_transposed_half_.data(), n_, true, w.data());
#else
  (void)w;
#endif
}

void BlockLdlt::apply_single(const Eigen::VectorXd& x, Eigen::VectorXd& z) const {
  if (copy_ == ReducedCopy::none)
    throw Error("block LDL^T: apply_single on a factor made without a reduced copy");
  work_single_.resize(x.size());
  for (std::size_t k = 0; k < n_; ++k)
    work_single_.segment<6>(6 * k) = x.segment<6>(6 * old_of_new_[k]).cast<float>();
  if (copy_ == ReducedCopy::half)
    apply_half(work_single_);
  else
    substitute(row_begin_, column_, l_single_, d_inverse_single_, work_single_);
  z.resize(x.size());
  for (std::size_t k = 0; k < n_; ++k)
    z.segment<6>(6 * old_of_new_[k]) = work_single_.segment<6>(6 * k).cast<double>();
}

}  // namespace thicken
