#pragma once
// Steady-state averages over a strain window (M9): the mean and a standard error from block
// averages, which accounts for the correlation of successive samples.
#include <span>

namespace thicken {

struct MeanWithError {
  double mean = 0.0;
  double sem = 0.0;  // standard error of the mean; NaN when it cannot be estimated
  int samples = 0;
};

// Mean of all values, and its standard error from the spread of `blocks` equal block means (the
// few oldest samples that do not fill a block are left out of the error). With fewer than
// 2 samples per block the number of blocks is reduced; with fewer than 2 blocks sem is NaN.
MeanWithError block_average(std::span<const double> values, int blocks = 8);

// Has a series reached steady state over its window? The means of its first and second halves
// (each with a block-average error) must agree: |drift| <= tolerance x the drift's error. A
// series too short to estimate the errors (fewer than 8 samples) is reported not steady.
struct SteadyStateCheck {
  MeanWithError first_half, second_half;
  double drift = 0.0;        // second_half.mean - first_half.mean
  double drift_error = 0.0;  // hypot of the halves' standard errors
  bool steady = false;
};
SteadyStateCheck check_steady_state(std::span<const double> values, double tolerance = 3.0,
                                    int blocks = 4);

}  // namespace thicken
