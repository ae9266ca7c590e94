// Known answer: a single overlapping pair relaxes exponentially (M3, M5).
// Overlap delta: each sphere feels k_n delta, and drag 6 pi eta0 a = a (units M1), so
//   d delta / dt = -k_n (1/a_i + 1/a_j) delta  =>  delta(t) = delta_0 exp(-k_n (1/a_i + 1/a_j) t).
// The pair lies along x in the mid-plane, so the shear flow moves both spheres alike.
#include <gtest/gtest.h>

#include <cmath>

#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/integrator.hpp"

namespace thicken {
namespace {

struct PairRun {
  double max_error = 0.0;  // largest |delta - delta_exact| over the sampled times
  long rhs_evals = 0;
};

PairRun relax_pair(IntegrationMethod method, double rtol, double ai, double aj, double kn,
                   double disp_max = 1e-3) {
  const double L = 40.0, delta0 = 0.02;
  Configuration c{Particles{}, LeesEdwardsBox(L), 0.0, 0.0};
  c.particles.add(Vec3(10.0, 5.0, 0.5 * L), ai, Species::small);
  c.particles.add(Vec3(10.0 + ai + aj - delta0, 5.0, 0.5 * L), aj, Species::large);
  Scene scene;
  scene.control = RateControl{1.0};
  scene.terms = {StokesDragParams{}, ContactSpringParams{kn}};
  SuspensionDynamics system(c, scene, NeighbourSettings{1.0});
  IntegratorSettings settings;
  settings.method = method;
  settings.rtol = rtol;
  settings.atol = 1e-14;
  settings.disp_max = disp_max;
  const auto integrator_owner = make_integrator(system, settings, 0.0, system.initial_state());
  Integrator& integrator = *integrator_owner;
  const double rate = kn * (1.0 / ai + 1.0 / aj);
  PairRun run;
  for (double tau : {0.1, 0.5, 1.0, 2.0, 4.0, 8.0}) {
    const double t = tau / rate;
    integrator.advance_to(t);
    const auto y = integrator.state();
    const Vec3 ri(y[0], y[1], y[2]), rj(y[3], y[4], y[5]);
    const double delta = ai + aj - system.box().separation(ri, rj, system.strain(y)).norm();
    const double exact = delta0 * std::exp(-rate * t);
    run.max_error = std::max(run.max_error, std::abs(delta - exact));
    // The pair stays on the x axis: no spurious transverse motion.
    EXPECT_NEAR(ri.y(), 5.0, 1e-12);
    EXPECT_NEAR(rj.z() - ri.z(), 0.0, 1e-12);
  }
  run.rhs_evals = integrator.statistics().rhs_evals;
  return run;
}

TEST(ContactRelaxation, EqualSpheresFollowTheExponential) {
  const PairRun r = relax_pair(IntegrationMethod::bdf, 1e-9, 1.0, 1.0, 1e3);
  EXPECT_LT(r.max_error, 1e-7);
}

TEST(ContactRelaxation, UnequalSpheresRelaxAtTheReducedDragRate) {
  // 1:4 pair: the rate is k_n (1 + 1/4), not 2 k_n: the large sphere barely moves.
  const PairRun r = relax_pair(IntegrationMethod::bdf, 1e-9, 1.0, 4.0, 1e3);
  EXPECT_LT(r.max_error, 1e-7);
}

TEST(ContactRelaxation, AdamsAlsoConverges) {
  const PairRun r = relax_pair(IntegrationMethod::adams, 1e-9, 1.0, 4.0, 1e2);
  EXPECT_LT(r.max_error, 1e-7);
}

TEST(ContactRelaxation, TheFixedStepBaselineConvergesAtItsOrder) {
  // dt = disp_max / (largest speed): halving disp_max halves Euler's error, quarters midpoint's.
  // Slow relaxation (k_n = 10) keeps the step below the explicit stability limit.
  for (auto [method, order] :
       {std::pair{IntegrationMethod::euler, 1.0}, std::pair{IntegrationMethod::midpoint, 2.0}}) {
    const PairRun coarse = relax_pair(method, 0.0, 1.0, 4.0, 10.0, 1e-4);
    const PairRun fine = relax_pair(method, 0.0, 1.0, 4.0, 10.0, 5e-5);
    EXPECT_NEAR(std::log2(coarse.max_error / fine.max_error), order, 0.25)
        << integration_method_name(method);
    EXPECT_LT(fine.max_error, 1e-3 * 0.02);  // small against the initial overlap
  }
}

TEST(ContactRelaxation, TighterToleranceGivesSmallerError) {
  for (auto method : {IntegrationMethod::bdf, IntegrationMethod::adams}) {
    const PairRun loose = relax_pair(method, 1e-4, 1.0, 4.0, 1e2);
    const PairRun tight = relax_pair(method, 1e-8, 1.0, 4.0, 1e2);
    EXPECT_GT(loose.max_error, 30.0 * tight.max_error);
    EXPECT_GT(tight.rhs_evals, loose.rhs_evals);  // accuracy costs work
  }
}

}  // namespace
}  // namespace thicken
