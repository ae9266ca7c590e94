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

}  // namespace thicken
