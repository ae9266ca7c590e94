#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "thicken/rheology/steady_state.hpp"

namespace thicken {
namespace {

TEST(BlockAverage, ConstantSeriesHasZeroError) {
  std::vector<double> v(100, 2.5);
  const auto m = block_average(v);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_DOUBLE_EQ(m.sem, 0.0);
  EXPECT_EQ(m.samples, 100);
}

// Found by scripts/sanitize.sh (libstdc++'s assertions) on a run whose window held one row:
// std::clamp(blocks, 1, n / 2) with n / 2 = 0 < 1 is undefined.
TEST(BlockAverage, OneSampleHasAMeanAndNoError) {
  const std::vector<double> v = {3.0};
  const auto m = block_average(v, 10);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_TRUE(std::isnan(m.sem));
  EXPECT_EQ(m.samples, 1);
}

TEST(BlockAverage, IndependentSamplesGiveSigmaOverRootN) {
  // Over many independent series the block estimate of the error matches sigma / sqrt(n).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(1.0, 2.0);
  double sum_sem = 0.0;
  const int series = 400, n = 256;
  for (int s = 0; s < series; ++s) {
    std::vector<double> v(n);
    for (double& x : v) x = g(rng);
    sum_sem += block_average(v, 16).sem;
  }
  EXPECT_NEAR(sum_sem / series, 2.0 / std::sqrt(n), 0.01);
}

TEST(BlockAverage, CorrelatedSamplesGiveALargerErrorThanNaive) {
  // Runs of 16 equal values: the naive error would be 4x too small; blocks of 16 see it.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> v;
  for (int k = 0; k < 32; ++k) v.insert(v.end(), 16, g(rng));
  const auto m = block_average(v, 8);
  double var = 0.0;
  for (double x : v) var += (x - m.mean) * (x - m.mean);
  const double n = static_cast<double>(v.size());
  const double naive = std::sqrt(var / (n - 1) / n);
  EXPECT_GT(m.sem, 2.5 * naive);
}

TEST(BlockAverage, TooFewSamplesHaveNoError) {
  std::vector<double> v = {1.0, 2.0, 3.0};
  EXPECT_TRUE(std::isnan(block_average(v).sem));
  EXPECT_DOUBLE_EQ(block_average(v).mean, 2.0);
  EXPECT_TRUE(std::isnan(block_average(std::vector<double>{}).mean));
}

TEST(SteadyStateCheck, AcceptsStationaryNoiseAndFlagsADrift) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  int flagged_stationary = 0, flagged_drifting = 0;
  const int series = 200, n = 100;
  for (int s = 0; s < series; ++s) {
    std::vector<double> stationary(n), drifting(n);
    double ar = 0.0;
    for (int i = 0; i < n; ++i) {
      ar = 0.5 * ar + g(rng);  // correlated, as successive outputs of a run are
      stationary[i] = 20.0 + ar;
      drifting[i] = 20.0 + ar + 0.2 * i;  // a viscosity still rising through the window
    }
    flagged_stationary += !check_steady_state(stationary).steady;
    flagged_drifting += !check_steady_state(drifting).steady;
  }
  EXPECT_LT(flagged_stationary, series / 10);  // a 3-error criterion rarely flags noise
  EXPECT_EQ(flagged_drifting, series);
  const auto c = check_steady_state(std::vector<double>(4, 1.0));
  EXPECT_FALSE(c.steady);  // too short to tell
  EXPECT_TRUE(check_steady_state(std::vector<double>(40, 1.0)).steady);
}

}  // namespace
}  // namespace thicken
