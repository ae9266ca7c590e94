#include "thicken/rheology/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace thicken {

MeanWithError block_average(std::span<const double> values, int blocks) {
  MeanWithError r;
  r.samples = static_cast<int>(values.size());
  if (values.empty()) {
    r.mean = r.sem = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double sum = 0.0;
  for (double v : values) sum += v;
  r.mean = sum / static_cast<double>(values.size());

  const auto n = values.size();
  // At least one block even for a single sample (clamp with hi < lo is undefined).
  const long most = std::max(1L, static_cast<long>(n / 2));
  const auto b = static_cast<std::size_t>(std::clamp<long>(blocks, 1, most));
  if (b < 2) {
    r.sem = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  // Equal blocks of the first b * len samples' tail: the oldest remainder samples are dropped so
  // that the newest data (closest to steady state) are kept.
  const std::size_t len = n / b;
  const std::size_t start = n - b * len;
  double block_sum = 0.0, block_sq = 0.0;
  for (std::size_t k = 0; k < b; ++k) {
    double s = 0.0;
    for (std::size_t i = 0; i < len; ++i) s += values[start + k * len + i];
    const double m = s / static_cast<double>(len);
    block_sum += m;
    block_sq += m * m;
  }
  const double bm = block_sum / static_cast<double>(b);
  const double var =
      std::max(0.0, (block_sq - static_cast<double>(b) * bm * bm) / static_cast<double>(b - 1));
  r.sem = std::sqrt(var / static_cast<double>(b));
  return r;
}

SteadyStateCheck check_steady_state(std::span<const double> values, double tolerance, int blocks) {
  SteadyStateCheck c;
  const std::size_t half = values.size() / 2;
  c.first_half = block_average(values.subspan(0, half), blocks);
  c.second_half = block_average(values.subspan(values.size() - half), blocks);
  c.drift = c.second_half.mean - c.first_half.mean;
  c.drift_error = std::hypot(c.first_half.sem, c.second_half.sem);
  // A zero error with a zero drift (a constant series) is steady; NaN compares false.
  c.steady = values.size() >= 8 && std::abs(c.drift) <= tolerance * c.drift_error;
  return c;
}

}  // namespace thicken
