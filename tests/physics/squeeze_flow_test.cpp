// Known answer: two equal spheres (radius 1) pushed together head-on by a constant force F, with
// Stokes drag and regularised squeeze lubrication (M3, M4). Along the line of centres each sphere
// has drag a = 1 and the pair squeeze resistance X = X^A_11 / (s + delta) = (1/4) / (h + delta)
// (s = h for unit spheres), so the gap obeys
//   dh/dt = -2F / (1 + 2X) = -2F / (1 + 1 / (2 (h + delta))),
// whose solution is, exactly,
//   (h - h0) + (1/2) ln((h + delta) / (h0 + delta)) = -2 F t.
// Checked over four decades of gap.
#include <gtest/gtest.h>

#include <cmath>

#include "support/constant_squeeze.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/cvode_integrator.hpp"
#include "thicken/terms/lubrication.hpp"
#include "thicken/terms/stokes_drag.hpp"

namespace thicken {
namespace {

using testing::ConstantSqueeze;

double exact_gap(double t, double h0, double delta, double force) {
  // Newton on g(h) = (h - h0) + 0.5 ln((h + delta)/(h0 + delta)) + 2 F t, g' = 1 + 0.5/(h + delta).
  double h = h0;
  for (int it = 0; it < 200; ++it) {
    const double g = (h - h0) + 0.5 * std::log((h + delta) / (h0 + delta)) + 2.0 * force * t;
    const double step = g / (1.0 + 0.5 / (h + delta));
    h -= step;
    if (h <= -delta) h = -delta * 0.5;  // stay in the domain of the log
    if (std::abs(step) < 1e-15 * (h + delta)) break;
  }
  return h;
}

TEST(SqueezeFlow, GapFollowsTheClosedFormOverDecades) {
  const double L = 30.0, h0 = 0.4, delta = 1e-6, force = 1.0;
  Configuration c{Particles{}, LeesEdwardsBox(L), 0.0, 0.0};
  c.particles.add(Vec3(10.0, 10.0, 10.0), 1.0, Species::small);
  c.particles.add(Vec3(10.0 + 2.0 + h0, 10.0, 10.0), 1.0, Species::small);
  std::vector<std::unique_ptr<InteractionTerm>> terms;
  terms.push_back(std::make_unique<StokesDrag>());
  terms.push_back(std::make_unique<Lubrication>(LubricationParams{delta, 0.5}));
  terms.push_back(std::make_unique<ConstantSqueeze>(force, 1.0));
  SuspensionDynamics system(c, RateControl{0.0}, std::move(terms), NeighbourSettings{0.5});
  IntegratorSettings settings;
  // At 1e-10 the gap's error at 1e-5 was 1.0-1.6e-4 of it, depending on the rounding of the
  // build (-march); at 1e-11 it is 9e-6.
  settings.rtol = 1e-11;
  settings.atol = 1e-14;
  CvodeIntegrator integrator(system, settings, 0.0, system.initial_state());

  // Times at which the exact gap is 1e-1, 1e-2, ..., 1e-5.
  for (double h_target : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
    const double t =
        -((h_target - h0) + 0.5 * std::log((h_target + delta) / (h0 + delta))) / (2.0 * force);
    integrator.advance_to(t);
    const auto y = integrator.state();
    const double h = (Vec3(y[3], y[4], y[5]) - Vec3(y[0], y[1], y[2])).norm() - 2.0;
    EXPECT_NEAR(h / h_target, 1.0, 1e-4) << "at t = " << t;
    EXPECT_NEAR(exact_gap(t, h0, delta, force) / h_target, 1.0, 1e-9);  // the oracle itself
  }
}

TEST(SqueezeFlow, WithoutLubricationTheGapClosesLinearly) {
  // The same pair with drag only: dh/dt = -2F exactly; lubrication is what slows the approach.
  const double L = 30.0, h0 = 0.4, force = 1.0;
  Configuration c{Particles{}, LeesEdwardsBox(L), 0.0, 0.0};
  c.particles.add(Vec3(10.0, 10.0, 10.0), 1.0, Species::small);
  c.particles.add(Vec3(10.0 + 2.0 + h0, 10.0, 10.0), 1.0, Species::small);
  std::vector<std::unique_ptr<InteractionTerm>> terms;
  terms.push_back(std::make_unique<StokesDrag>());
  terms.push_back(std::make_unique<ConstantSqueeze>(force, 1.0));
  SuspensionDynamics system(c, RateControl{0.0}, std::move(terms), NeighbourSettings{0.5});
  EXPECT_FALSE(system.has_resistance_terms());
  CvodeIntegrator integrator(system, IntegratorSettings{}, 0.0, system.initial_state());
  integrator.advance_to(0.15);
  const auto y = integrator.state();
  const double h = (Vec3(y[3], y[4], y[5]) - Vec3(y[0], y[1], y[2])).norm() - 2.0;
  EXPECT_NEAR(h, h0 - 2.0 * force * 0.15, 1e-9);
}

}  // namespace
}  // namespace thicken
