// Stiff and extreme scenes, small enough for the suite: each is sheared to a fixed strain and must
// finish without a solver failure, with every state finite, overlaps within bounds, the stress
// held exactly under stress control and the Coulomb bound never exceeded at any output.
// (The long cases of issue #5 belong to a driver, not to the test suite.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/integrator.hpp"
#include "thicken/scene/initial_configuration.hpp"

namespace thicken {
namespace {

struct Extreme {
  double normal_stiffness = 1e4;
  double delta = 1e-3;  // 0: no lubrication
  double stress = 1.0;  // sigma / sigma0 (stress control)
  double mu = 1.0;
};

Scene scene_of(const Extreme& e) {
  Scene s;
  s.control = StressControl{e.stress};
  s.terms = {StokesDragParams{}, ContactSpringParams{e.normal_stiffness}};
  if (e.delta > 0.0) s.terms.push_back(LubricationParams{e.delta, 0.5});
  if (e.mu > 0.0) s.terms.push_back(FrictionParams{e.mu});
  return s;
}

// Shears c by `strain` in `outputs` steps of output, checking every output.
void shear_and_check(const Configuration& c, const Extreme& e, double strain, int outputs,
                     double overlap_bound, const std::string& name) {
  SCOPED_TRACE(name);
  SuspensionDynamics system(c, scene_of(e), NeighbourSettings{1.0});
  IntegratorSettings settings;
  settings.rtol = 1e-5;
  const auto integrator = make_integrator(system, settings, 0.0, system.initial_state());
  // Under stress control time runs at the unknown rate: step in time until the strain is reached.
  double t = 0.0;
  for (int k = 1; k <= outputs; ++k) {
    const double target = strain * k / outputs;
    while (system.strain(integrator->state()) < target) {
      t += 0.01 / e.stress;  // strain 0.01 / eta_r per increment at any stress
      ASSERT_NO_THROW(integrator->advance_to(t));
    }
    const auto y = integrator->state();
    for (double v : y) ASSERT_TRUE(std::isfinite(v));
    const Observation o = system.observe(integrator->time(), y, true);
    EXPECT_NEAR(o.total_stress(0, 2), e.stress, 1e-8 * e.stress) << "stress control";
    EXPECT_LT(o.largest_overlap, overlap_bound);
    for (const ContactRecord& r : o.contact_records)
      EXPECT_LE(r.tangential_force.norm(), e.mu * r.normal_force * (1.0 + 1e-6) + 1e-12)
          << "Coulomb bound, pair " << r.i << "-" << r.j;
  }
}

Configuration dense(int n, double phi, std::uint64_t seed) {
  GeneratedParticles g;
  g.count = n;
  g.volume_fraction = phi;
  g.size_ratio = 1.0;
  g.small_fraction = 1.0;
  g.seed = seed;
  return generate_configuration(g);
}

TEST(ExtremeScenes, ContactStiffnessFrom1e2To1e6) {
  for (double kn : {1e2, 1e4, 1e6}) {
    Extreme e;
    e.normal_stiffness = kn;
    e.stress = 10.0;
    // Overlaps scale as F / k_n: at 10 sigma0 forces are a few F*.
    shear_and_check(dense(40, 0.45, 1), e, 0.02, 2, std::max(0.3, 20.0 / kn) * 1.0,
                    "k_n = " + std::to_string(kn));
  }
}

TEST(ExtremeScenes, LubricationCutoffFrom1e2To1e5) {
  for (double delta : {1e-2, 1e-5}) {
    Extreme e;
    e.delta = delta;
    shear_and_check(dense(40, 0.45, 2), e, 0.02, 2, 0.05, "delta = " + std::to_string(delta));
  }
}

TEST(ExtremeScenes, StressFrom1e3To1e3) {
  // Six decades of stress at one k_n = 1e4 F*/a: overlaps from ~0 to ~1%.
  for (auto [stress, strain] : {std::pair{1e-3, 0.02}, std::pair{1e3, 0.02}}) {
    Extreme e;
    e.stress = stress;
    e.delta = 0.0;  // drag and contacts: the stress range, not the hydrodynamics
    shear_and_check(dense(40, 0.45, 3), e, strain, 2, 0.2, "sigma = " + std::to_string(stress));
  }
}

TEST(ExtremeScenes, TwoSpheresTouchingExactlyAtThePeriodicBoundary) {
  // N = 2: one sphere centred on the corner of the box (x = y = z = 0), its partner touching it
  // exactly across the boundary (gap 0): images, Lees-Edwards shift and a zero gap at once.
  Configuration c{Particles{}, LeesEdwardsBox(10.0), 0.0, 0.0};
  c.particles.add(Vec3(0.0, 0.0, 0.0), 1.0, Species::small);
  c.particles.add(Vec3(8.0, 0.0, 0.0), 1.0, Species::small);  // image at x = -2: gap 0
  Extreme e;
  e.stress = 1.0;
  shear_and_check(c, e, 0.05, 2, 0.01, "touching at the boundary");
}

}  // namespace
}  // namespace thicken

namespace thicken {
namespace {

TEST(ExtremeScenes, AContactStartingExactlyAtTheCriticalLoadSwitchesOffOnceAndCleanly) {
  // Two spheres side by side along the vorticity axis, pressed to F_n = F* exactly: the shear
  // neither moves nor rolls them relative to each other, so only the contact relaxes. The contact
  // starts frictional (F_n >= F*) and must switch off once, at once, and never chatter.
  const double kn = 1024.0;  // and an overlap of 1/1024: F_n = F* with no rounding
  Configuration c{Particles{}, LeesEdwardsBox(12.0), 0.0, 0.0};
  c.particles.add(Vec3(6.0, 5.0, 6.0), 1.0, Species::small);
  c.particles.add(Vec3(6.0, 7.0 - 1.0 / kn, 6.0), 1.0, Species::small);  // overlap F* / k_n
  Scene s;
  s.control = RateControl{1.0};
  s.terms = {StokesDragParams{}, ContactSpringParams{kn}, FrictionParams{1.0}};
  SuspensionDynamics system(c, s, NeighbourSettings{1.0});
  EXPECT_EQ(system.contact_records(system.initial_state())[0].state, FrictionState::sticking);
  IntegratorSettings settings;
  const auto integrator = make_integrator(system, settings, 0.0, system.initial_state());
  ASSERT_NO_THROW(integrator->advance_to(1.0));
  EXPECT_EQ(system.events().friction_off, 1);
  EXPECT_EQ(system.events().friction_on, 0);
  const auto records = system.contact_records(integrator->state());
  for (const auto& r : records) EXPECT_EQ(r.state, FrictionState::frictionless);
}

}  // namespace
}  // namespace thicken
