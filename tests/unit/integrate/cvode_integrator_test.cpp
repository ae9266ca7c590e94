// CvodeIntegrator on ODEs with closed-form solutions: accuracy, statistics, roots, failures.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "support/ramp_system.hpp"
#include "thicken/core/error.hpp"
#include "thicken/integrate/cvode_integrator.hpp"

namespace thicken {
namespace {

// y' = -lambda y, and one root function g = y - threshold.
class Decay : public OdeSystem {
 public:
  explicit Decay(double lambda, double threshold = -1.0) : lambda_(lambda), threshold_(threshold) {}
  std::size_t dimension() const override { return 1; }
  void rhs(double, std::span<const double> y, std::span<double> ydot) override {
    if (throw_) throw std::runtime_error("injected failure");
    ydot[0] = -lambda_ * y[0];
  }
  std::size_t root_count() const override { return threshold_ > 0 ? 1 : 0; }
  void roots(double, std::span<const double> y, std::span<double> g) override {
    g[0] = y[0] - threshold_;
  }
  EventJump on_roots(double t, std::span<double>, std::span<const int> which) override {
    root_times.push_back(t);
    directions.push_back(which[0]);
    return EventJump::rate;
  }
  double lambda_, threshold_;
  bool throw_ = false;
  std::vector<double> root_times;
  std::vector<int> directions;
};

TEST(CvodeIntegrator, ExponentialDecayToTolerance) {
  for (auto method : {IntegrationMethod::bdf, IntegrationMethod::adams}) {
    Decay sys(2.0);
    IntegratorSettings s;
    s.method = method;
    s.rtol = 1e-10;
    s.atol = 1e-14;
    std::vector<double> y0 = {1.0};
    CvodeIntegrator integ(sys, s, 0.0, y0);
    integ.advance_to(3.0);
    EXPECT_DOUBLE_EQ(integ.time(), 3.0);
    EXPECT_NEAR(integ.state()[0] / std::exp(-6.0), 1.0, 1e-7);  // global error ~ steps x rtol
    const auto st = integ.statistics();
    EXPECT_GT(st.steps, 10);
    EXPECT_GE(st.rhs_evals, st.steps);
  }
}

// y_i' = -lambda_i y_i with lambda_i spread over four decades: BDF's Newton systems
// (I - gamma J) have as many distinct eigenvalues, so unpreconditioned GMRES needs several
// iterations to solve them tightly and fewer to solve them loosely.
class StiffDiagonal : public OdeSystem {
 public:
  std::size_t dimension() const override { return 12; }
  static double rate(std::size_t i) { return std::pow(10.0, 4.0 * static_cast<double>(i) / 11.0); }
  void rhs(double, std::span<const double> y, std::span<double> ydot) override {
    for (std::size_t i = 0; i < y.size(); ++i) ydot[i] = -rate(i) * y[i];
  }
};

TEST(CvodeIntegrator, LooserKrylovToleranceTakesFewerLinearIterationsAtTheSameAccuracy) {
  auto run = [](double linear_convergence) {
    StiffDiagonal sys;
    IntegratorSettings s;
    s.rtol = 1e-6;
    s.atol = 1e-12;
    s.linear_convergence = linear_convergence;
    std::vector<double> y0(sys.dimension(), 1.0);
    CvodeIntegrator integ(sys, s, 0.0, y0);
    integ.advance_to(1e-2);
    double worst = 0.0;  // largest error relative to y_i(0) = 1
    for (std::size_t i = 0; i < y0.size(); ++i)
      worst =
          std::max(worst, std::abs(integ.state()[i] - std::exp(-StiffDiagonal::rate(i) * 1e-2)));
    const auto st = integ.statistics();
    return std::pair{worst, static_cast<double>(st.linear_iterations) /
                                static_cast<double>(st.nonlinear_iterations)};
  };
  const auto [tight_error, tight_per_newton] = run(0.05);
  const auto [loose_error, loose_per_newton] = run(1.0);
  EXPECT_LT(loose_per_newton, 0.8 * tight_per_newton);
  EXPECT_LT(tight_error, 1e-7);  // global error of a few rtol
  EXPECT_LT(loose_error, 1e-7);
}

TEST(CvodeIntegrator, RootIsLocatedAtTheExactTimeAndRestartsAreCounted) {
  Decay sys(1.0, 0.5);  // y = exp(-t) crosses 0.5 downward at t = ln 2
  IntegratorSettings s;
  s.rtol = 1e-10;
  s.atol = 1e-14;
  s.restart = RestartPolicy::on_jumps;  // the root reports a jump in f
  std::vector<double> y0 = {1.0};
  CvodeIntegrator integ(sys, s, 0.0, y0);
  integ.advance_to(2.0);
  ASSERT_EQ(sys.root_times.size(), 1u);
  EXPECT_NEAR(sys.root_times[0], std::log(2.0), 1e-8);
  EXPECT_EQ(sys.directions[0], -1);
  EXPECT_EQ(integ.statistics().restarts, 1);
  EXPECT_NEAR(integ.state()[0], std::exp(-2.0), 1e-9);
}

TEST(CvodeIntegrator, RestartPolicyDecidesWhetherAJumpInFRestarts) {
  for (auto [policy, restarts] :
       {std::pair{RestartPolicy::on_state_jumps, 0}, std::pair{RestartPolicy::on_force_jumps, 0},
        std::pair{RestartPolicy::on_jumps, 1}, std::pair{RestartPolicy::every_event, 1}}) {
    Decay sys(1.0, 0.5);
    IntegratorSettings s;
    s.restart = policy;
    std::vector<double> y0 = {1.0};
    CvodeIntegrator integ(sys, s, 0.0, y0);
    integ.advance_to(2.0);
    EXPECT_EQ(sys.root_times.size(), 1u);
    EXPECT_EQ(integ.statistics().restarts, restarts) << static_cast<int>(policy);
  }
}

struct RampRun {
  double switch_time, y_end;
  IntegratorStatistics stats;
};

RampRun run_ramp(EventJump declared, RestartPolicy policy, bool reports_new_rate = false) {
  testing::RampSystem sys(declared);
  sys.reports_new_rate = reports_new_rate;
  IntegratorSettings s;
  s.rtol = 1e-10;
  s.atol = 1e-14;
  s.restart = policy;
  s.max_step = 0.05;  // so that the crossing falls well inside a step
  std::vector<double> y0 = {0.0};
  CvodeIntegrator integ(sys, s, 0.0, y0);
  integ.advance_to(2.0);
  EXPECT_TRUE(sys.switched);
  return {sys.switch_time, integ.state()[0], integ.statistics()};
}

TEST(CvodeIntegrator, ASwitchWithoutRestartIsMadeAtTheEndOfTheStepThatCrossesUnlocated) {
  // Restarted at (on_jumps): located at t = 1, and y(2) = 1 + 2 (2 - 1).
  const RampRun located = run_ramp(EventJump::rate, RestartPolicy::on_jumps);
  EXPECT_NEAR(located.switch_time, 1.0, 1e-8);
  EXPECT_NEAR(located.y_end, 3.0, 1e-8);
  EXPECT_EQ(located.stats.restarts, 1);

  // Not restarted at (on_state_jumps): found at the end of the step that crosses, and the
  // trajectory is that of a switch there, y(2) = t_e + 2 (2 - t_e).
  const RampRun step_end = run_ramp(EventJump::rate, RestartPolicy::on_state_jumps);
  EXPECT_GT(step_end.switch_time, 1.0 + 1e-6);
  EXPECT_LE(step_end.switch_time, 1.05);
  EXPECT_NEAR(step_end.y_end, step_end.switch_time + 2.0 * (2.0 - step_end.switch_time), 1e-8);
  EXPECT_EQ(step_end.stats.restarts, 0);
  EXPECT_EQ(step_end.stats.roots_found, 1);

  // on_force_jumps restarts at (so locates) a jump of the forces, not one of auxiliary rates.
  const RampRun force = run_ramp(EventJump::force, RestartPolicy::on_force_jumps);
  EXPECT_NEAR(force.switch_time, 1.0, 1e-8);
  EXPECT_EQ(force.stats.restarts, 1);
  const RampRun rate = run_ramp(EventJump::rate, RestartPolicy::on_force_jumps);
  EXPECT_EQ(rate.switch_time, step_end.switch_time);
  EXPECT_EQ(rate.stats.restarts, 0);

  // Located (declared a jump in y) but then not restarted, because the switch turns out to move
  // f only: CVODE still goes on from the end of its step, so the trajectory is the same to the
  // last bit, and only the location cost more root evaluations.
  const RampRun located_unused = run_ramp(EventJump::state, RestartPolicy::on_state_jumps);
  EXPECT_NEAR(located_unused.switch_time, 1.0, 1e-8);
  EXPECT_EQ(located_unused.y_end, step_end.y_end);
  EXPECT_EQ(located_unused.stats.steps, step_end.stats.steps);
  EXPECT_EQ(located_unused.stats.rhs_evals, step_end.stats.rhs_evals);
  EXPECT_GT(located_unused.stats.root_evals, step_end.stats.root_evals);
}

// After a switch without restart, CVODE's history extrapolates the old rate 1 into the next step;
// given the new rate 2 (OdeSystem::switched_rates), its prediction is exact from the switch on: the
// same trajectory (of a switch at the step's end), without the error-test failures and short
// steps that the kink costs otherwise.
TEST(CvodeIntegrator, ASwitchedRateGivenToTheHistoryIsFollowedWithoutTheKinksCost) {
  const RampRun kinked = run_ramp(EventJump::rate, RestartPolicy::on_state_jumps, false);
  const RampRun followed = run_ramp(EventJump::rate, RestartPolicy::on_state_jumps, true);
  EXPECT_EQ(followed.switch_time, kinked.switch_time);  // the same steps up to the switch
  EXPECT_NEAR(followed.y_end, followed.switch_time + 2.0 * (2.0 - followed.switch_time), 1e-8);
  EXPECT_EQ(followed.stats.restarts, 0);
  EXPECT_GT(kinked.stats.error_test_failures, 0);
  EXPECT_EQ(followed.stats.error_test_failures, 0);
  EXPECT_LT(followed.stats.steps, kinked.stats.steps);  // 50 against 55 (max_step 0.05)
}

TEST(CvodeIntegrator, ExceptionInRightHandSideSurfacesAsItself) {
  Decay sys(1.0);
  std::vector<double> y0 = {1.0};
  CvodeIntegrator integ(sys, IntegratorSettings{}, 0.0, y0);
  integ.advance_to(0.1);
  sys.throw_ = true;
  EXPECT_THROW(integ.advance_to(1.0), std::runtime_error);
}

TEST(CvodeIntegrator, TooMuchWorkIsASolverErrorNamingTheCall) {
  Decay sys(1.0);
  IntegratorSettings s;
  s.max_steps = 20;  // far too few to reach t = 100 at this tolerance
  s.rtol = 1e-12;
  std::vector<double> y0 = {1.0};
  CvodeIntegrator integ(sys, s, 0.0, y0);
  try {
    integ.advance_to(100.0);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    EXPECT_EQ(e.call(), "CVode");
    EXPECT_NE(std::string(e.what()).find("max_steps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thicken
