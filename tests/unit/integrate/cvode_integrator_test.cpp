// CvodeIntegrator on ODEs with closed-form solutions: accuracy, statistics, roots, failures.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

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
       {std::pair{RestartPolicy::on_state_jumps, 0}, std::pair{RestartPolicy::on_jumps, 1},
        std::pair{RestartPolicy::every_event, 1}}) {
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
