#include "thicken/rheology/window_viscosity.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "thicken/rheology/steady_state.hpp"

namespace thicken {
namespace {

// A stress-controlled run whose rate stalls in one interval out of ten (it creeps at 1 % of its
// usual rate there, as a suspension does while a contact network briefly carries the stress).
// Samples at every 0.01 strain.
struct StallingRun {
  std::vector<double> strain, time, sigma, sample_eta;
  StallingRun() {
    const double stress = 0.5, d_strain = 0.01;
    double t = 0.0;
    for (int k = 0; k <= 100; ++k) {
      const double rate = (k % 10 == 5) ? 0.0005 : 0.05;  // the rate at this sample
      strain.push_back(d_strain * k);
      time.push_back(t);
      sigma.push_back(stress);
      sample_eta.push_back(stress / rate);
      t += d_strain / ((k % 10 == 4) ? 0.0005 : 0.05);  // the stalled interval follows k % 10 == 4
    }
  }
};

TEST(WindowViscosity, IsTimeAveragedStressOverTimeAveragedRate) {
  const StallingRun r;
  const auto eta = interval_viscosities(r.strain, r.time, r.sigma);
  ASSERT_EQ(eta.size(), 100u);
  const double total_strain = r.strain.back() - r.strain.front();
  const double total_time = r.time.back() - r.time.front();
  // sigma <1/rate>_strain = sigma total_time / total_strain, exactly.
  EXPECT_NEAR(block_average(eta).mean, 0.5 * total_time / total_strain, 1e-9);
  // 90 intervals at rate 0.05 (eta 10) and 10 at 0.0005 (eta 1000): mean 109.
  EXPECT_NEAR(block_average(eta).mean, 109.0, 1e-9);
}

TEST(WindowViscosity, DiffersFromTheMeanOfInstantaneousSamplesWhenTheRateStalls) {
  // The instantaneous samples see the stall at one sample per ten, but with the sample's own
  // rate, and miss how long it lasted; with a rate through zero they diverge. The interval
  // estimate only depends on times and strains.
  StallingRun r;
  r.sample_eta[55] = 0.5 / -1e-6;  // one sample caught while the rate crossed zero
  const double sample_mean = block_average(r.sample_eta).mean;
  const double interval_mean = block_average(interval_viscosities(r.strain, r.time, r.sigma)).mean;
  EXPECT_LT(sample_mean, 0.0);
  EXPECT_NEAR(interval_mean, 109.0, 1e-9);
}

TEST(WindowViscosity, UnderRateControlItIsTheMeanStressOverTheRate) {
  std::vector<double> strain, time, sigma;
  for (int k = 0; k <= 20; ++k) {
    strain.push_back(0.01 * k);
    time.push_back(0.01 * k / 0.2);  // rate 0.2
    sigma.push_back(1.0 + 0.1 * (k % 3));
  }
  const auto eta = interval_viscosities(strain, time, sigma);
  for (std::size_t k = 0; k < eta.size(); ++k)
    EXPECT_NEAR(eta[k], 0.5 * (sigma[k] + sigma[k + 1]) / 0.2, 1e-12);
  for (double rate : interval_shear_rates(strain, time)) EXPECT_NEAR(rate, 0.2, 1e-12);
}

TEST(WindowViscosity, SkipsEmptyIntervalsAndRefusesMismatchedSeries) {
  const std::vector<double> strain = {0.0, 0.0, 0.1}, time = {0.0, 1.0, 2.0}, s = {1.0, 1.0, 1.0};
  EXPECT_EQ(interval_viscosities(strain, time, s).size(), 1u);
  const std::vector<double> shorter = {1.0};
  EXPECT_THROW(interval_viscosities(strain, time, shorter), std::invalid_argument);
  EXPECT_THROW(interval_shear_rates(strain, shorter), std::invalid_argument);
}

}  // namespace
}  // namespace thicken
