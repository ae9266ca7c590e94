// The fixed-step baseline on y' = -y: Euler converges at first order, the midpoint
// predictor-corrector at second; events switch at the end of the step that crossed them.
#include <gtest/gtest.h>

#include <cmath>

#include "support/ramp_system.hpp"
#include "thicken/integrate/fixed_step_integrator.hpp"

namespace thicken {
namespace {

// y' = -y (dt = disp_max by the default largest-displacement rule, |y'| = |y|); one root
// function g = y - 1/2, crossed downward at t = ln 2.
class Decay : public OdeSystem {
 public:
  std::size_t dimension() const override { return 1; }
  void rhs(double, std::span<const double> y, std::span<double> ydot) override { ydot[0] = -y[0]; }
  std::size_t root_count() const override { return 1; }
  void roots(double, std::span<const double> y, std::span<double> g) override { g[0] = y[0] - 0.5; }
  EventJump on_roots(double t, std::span<double>, std::span<const int> which) override {
    root_times.push_back(t);
    directions.push_back(which[0]);
    return EventJump::rate;
  }
  std::vector<double> root_times;
  std::vector<int> directions;
};

double error_at_one(IntegrationMethod method, double disp_max) {
  Decay sys;
  IntegratorSettings s;
  s.method = method;
  s.disp_max = disp_max;
  const std::vector<double> y0 = {1.0};
  FixedStepIntegrator integ(sys, s, 0.0, y0);
  integ.advance_to(1.0);
  EXPECT_DOUBLE_EQ(integ.time(), 1.0);  // the stop time is hit exactly
  return std::abs(integ.state()[0] - std::exp(-1.0));
}

TEST(FixedStepIntegrator, EulerIsFirstOrderAndMidpointSecondOrder) {
  const double euler =
      error_at_one(IntegrationMethod::euler, 1e-3) / error_at_one(IntegrationMethod::euler, 5e-4);
  const double midpoint = error_at_one(IntegrationMethod::midpoint, 1e-3) /
                          error_at_one(IntegrationMethod::midpoint, 5e-4);
  EXPECT_NEAR(euler, 2.0, 0.1);
  EXPECT_NEAR(midpoint, 4.0, 0.2);
  EXPECT_LT(error_at_one(IntegrationMethod::midpoint, 1e-3),
            1e-3 * error_at_one(IntegrationMethod::euler, 1e-3));
}

TEST(FixedStepIntegrator, EventsSwitchAtTheEndOfTheCrossingStep) {
  Decay sys;
  IntegratorSettings s;
  s.method = IntegrationMethod::euler;
  s.disp_max = 1e-2;
  const std::vector<double> y0 = {1.0};
  FixedStepIntegrator integ(sys, s, 0.0, y0);
  integ.advance_to(2.0);
  ASSERT_EQ(sys.root_times.size(), 1u);
  EXPECT_EQ(sys.directions[0], -1);
  // Within one step after the crossing (Euler's y lags exp(-t) by O(dt) too).
  EXPECT_GE(sys.root_times[0], std::log(2.0) - 1e-2);
  EXPECT_LE(sys.root_times[0], std::log(2.0) + 2e-2);
  const auto stats = integ.statistics();
  EXPECT_EQ(stats.roots_found, 1);
  EXPECT_EQ(stats.restarts, 0);
  EXPECT_EQ(stats.rhs_evals, stats.steps);                    // Euler: one right-hand side per step
  EXPECT_NEAR(static_cast<double>(stats.steps), 200.0, 2.0);  // dt = disp_max
}

// An integrator made where a one-way root is already past zero (a restart from a checkpoint taken
// inside the step that crossed it, before the switch was applied) switches at its first step;
// only looking for sign changes would lose that switch for good.
TEST(FixedStepIntegrator, ASwitchAlreadyDueAtTheStartIsMadeAtTheFirstStep) {
  for (double y0 : {0.5, 1.5}) {
    testing::RampSystem sys;
    IntegratorSettings s;
    s.method = IntegrationMethod::euler;
    s.disp_max = 1e-2;
    s.max_step = 0.01;
    const std::vector<double> y = {y0};
    FixedStepIntegrator integ(sys, s, 0.0, y);
    integ.advance_to(1.0);
    ASSERT_TRUE(sys.switched) << "y0 = " << y0;
    if (y0 > 1.0)
      EXPECT_NEAR(sys.switch_time, 0.01, 1e-12);  // the end of the first step
    else
      EXPECT_NEAR(sys.switch_time, 0.5, 0.011);  // the crossing step, as before
    EXPECT_EQ(integ.statistics().roots_found, 1);
  }
}

TEST(FixedStepIntegrator, InterpolatesLinearlyInsideTheLastStep) {
  Decay sys;
  IntegratorSettings s;
  s.method = IntegrationMethod::euler;
  s.disp_max = 0.1;
  const std::vector<double> y0 = {1.0};
  FixedStepIntegrator integ(sys, s, 0.0, y0);
  integ.step();  // to t = 0.1, y = 0.9
  std::vector<double> y(1);
  integ.interpolate(0.05, y);
  EXPECT_DOUBLE_EQ(y[0], 0.95);
}

}  // namespace
}  // namespace thicken
