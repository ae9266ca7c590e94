// Known answer: with no contacts, every sphere follows the affine flow
// U_inf = gamma_dot (z - L/2) e_x (M1, M3) exactly, across the Lees-Edwards boundaries.
#include <gtest/gtest.h>

#include <random>

#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/cvode_integrator.hpp"

namespace thicken {
namespace {

TEST(AffineMotion, DiluteSpheresMoveWithTheShearFlow) {
  const double L = 60.0, rate = 0.7;
  Configuration c{Particles{}, LeesEdwardsBox(L), 0.3, 0.0};
  // A 3 x 3 x 3 lattice of spheres 20 apart: no two touch.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        c.particles.add(Vec3(5.0 + 20 * i, 7.0 + 20 * j, 3.0 + 20 * k), (i + j + k) % 2 ? 4.0 : 1.0,
                        (i + j + k) % 2 ? Species::large : Species::small);
  Scene scene;
  scene.control = RateControl{rate};
  SuspensionDynamics system(c, scene, NeighbourSettings{1.0});
  IntegratorSettings settings;
  settings.rtol = 1e-8;
  CvodeIntegrator integrator(system, settings, 0.0, system.initial_state());
  const double t = 3.0;  // strain 2.1: particles cross the x boundary, images shift in x
  integrator.advance_to(t);
  const auto y = integrator.state();
  EXPECT_NEAR(system.strain(y), 0.3 + rate * t, 1e-12);
  const Configuration final = system.configuration(t, y);
  for (std::size_t n = 0; n < c.particles.size(); ++n) {
    const Vec3 r0 = c.particles.position[n];
    const Vec3 expected = r0 + Vec3(rate * (r0.z() - 0.5 * L) * t, 0.0, 0.0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(y[3 * n + k], expected[k], 1e-8) << n << ' ' << k;
    // The wrapped configuration is the same point modulo the box.
    const Vec3 d = system.box().separation(final.particles.position[n], expected, final.strain);
    EXPECT_LT(d.norm(), 1e-9);
    EXPECT_GE(final.particles.position[n].x(), 0.0);
    EXPECT_LT(final.particles.position[n].x(), L);
  }
  const Observation o = system.observe(t, y);
  EXPECT_EQ(o.contacts, 0u);
  EXPECT_DOUBLE_EQ(o.total_stress(0, 2), rate);  // solvent only: sigma_xz / sigma0 = gamma_dot t*
}

}  // namespace
}  // namespace thicken
