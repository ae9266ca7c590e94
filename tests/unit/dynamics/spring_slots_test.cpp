// Spring slots (NeighbourSettings::slot_skin): a small skin means frequent relayouts, each
// carrying every frictional contact's state and spring into the new layout. A dense frictional
// scene sheared with a tiny skin (many relayouts) and with a wide one (none) gives the same
// trajectory to within the integration error, and the layouts hold far fewer slots.
#include <gtest/gtest.h>

#include "support/resistance_fixture.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/cvode_integrator.hpp"

namespace thicken {
namespace {

struct Sheared {
  std::vector<double> positions;
  long relayouts = 0;
  long friction_on = 0;
  std::size_t dimension = 0;
};

Sheared shear(double slot_skin, double rtol = 1e-8) {
  Configuration c = dense_configuration(150, 0.5, 21);
  for (auto& r : c.particles.radius) r *= 1.01;  // contacts from the start
  Scene scene;
  scene.control = StressControl{5.0};
  FrictionParams friction;
  friction.critical_load = 0.5;
  scene.terms = {StokesDragParams{}, ContactSpringParams{1e3}, friction};
  NeighbourSettings neighbours;
  neighbours.slot_skin = slot_skin;
  SuspensionDynamics system(c, scene, neighbours);
  IntegratorSettings settings;
  settings.rtol = rtol;
  settings.atol = 1e-12;
  Sheared out;
  out.dimension = system.dimension();
  CvodeIntegrator integrator(system, settings, 0.0, system.initial_state());
  integrator.advance_to(0.1);
  const auto y = integrator.state();
  out.positions.assign(y.begin(), y.begin() + 3 * 150);
  out.relayouts = system.events().relayouts;
  out.friction_on = system.events().friction_on;
  return out;
}

double largest_difference(const Sheared& a, const Sheared& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.positions.size(); ++k)
    worst = std::max(worst, std::abs(a.positions[k] - b.positions[k]));
  return worst;
}

TEST(SpringSlots, ASmallSkinRelaysOutOftenAndChangesNothingPhysical) {
  const Sheared narrow = shear(0.05);
  const Sheared wide = shear(1.5);
  const Sheared wide_tighter = shear(1.5, 1e-9);
  EXPECT_GE(narrow.relayouts, 5);
  EXPECT_EQ(wide.relayouts, 0);
  EXPECT_GT(narrow.friction_on, 10);  // friction matters on this scene
  EXPECT_LT(2 * narrow.dimension, wide.dimension);
  // Within ten times what a tenfold tighter tolerance moves the wide run (here 5.2e-5 a against
  // 1.0e-5 a; over position scales from 10 to 1e6 overlaps F*/k_n the ratio ran from 0.8 to 5.2,
  // the spread of a chaotic scene's trajectories).
  const double natural = largest_difference(wide, wide_tighter);
  EXPECT_LT(largest_difference(narrow, wide), 10.0 * natural + 1e-9)
      << narrow.relayouts << " relayouts; natural difference " << natural;
}

}  // namespace
}  // namespace thicken
