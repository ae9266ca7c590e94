// The stress parts (M7) against an independent O(N^2) evaluation, and their sum.
#include <gtest/gtest.h>

#include <random>

#include "thicken/core/units.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/rheology/stress.hpp"

namespace thicken {
namespace {

TEST(StressParts, ContactStressEqualsBruteForceVirialAndPartsSum) {
  const double L = 14.0, kn = 250.0, rate = 0.4;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, L);
  Configuration c{Particles{}, LeesEdwardsBox(L), 0.37, 0.0};
  for (int n = 0; n < 120; ++n) {
    const bool large = n % 10 == 0;
    c.particles.add(Vec3(u(rng), u(rng), u(rng)), large ? 2.5 : 1.0,
                    large ? Species::large : Species::small);
  }
  Scene scene;
  scene.control = RateControl{rate};
  scene.terms = {StokesDragParams{}, ContactSpringParams{kn}};
  SuspensionDynamics system(c, scene, NeighbourSettings{0.5});
  const auto y = system.initial_state();
  const Observation o = system.observe(0.0, y);

  // Independent: every pair, nearest image, r_ij (x) F_ij with F_ij = -k_n overlap n.
  Mat3 virial = Mat3::Zero();
  std::size_t contacts = 0;
  for (std::size_t i = 0; i < c.particles.size(); ++i)
    for (std::size_t j = i + 1; j < c.particles.size(); ++j) {
      const Vec3 r = c.box.separation(c.particles.position[i], c.particles.position[j], c.strain);
      const double overlap = c.particles.radius[i] + c.particles.radius[j] - r.norm();
      if (overlap <= 0) continue;
      ++contacts;
      virial += r * (-kn * overlap * r.normalized()).transpose();
    }
  ASSERT_GT(contacts, 10u);
  EXPECT_EQ(o.contacts, contacts);
  const Mat3 expected = virial / c.box.volume() / units::sigma0;

  ASSERT_EQ(o.stress_parts.size(), 2u);
  EXPECT_EQ(o.stress_parts[0].name, "solvent");
  EXPECT_EQ(o.stress_parts[1].name, "contact_normal");
  EXPECT_NEAR(o.stress_parts[0].stress(0, 2), rate, 1e-14);
  EXPECT_NEAR(o.stress_parts[0].stress.trace(), 0.0, 1e-14);
  EXPECT_LT((o.stress_parts[1].stress - expected).norm(), 1e-10 * expected.norm());
  EXPECT_LT((o.total_stress - o.stress_parts[0].stress - o.stress_parts[1].stress).norm(), 1e-12);
  // Repulsive contacts give a positive particle pressure.
  EXPECT_GT(pressure(o.total_stress), 0.0);
}

}  // namespace
}  // namespace thicken
