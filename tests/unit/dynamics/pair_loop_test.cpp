// accumulate_pair_forces with the neighbour list's reach screen: pairs beyond every term's range
// are skipped before any term is asked, and nothing else changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/resistance_fixture.hpp"
#include "thicken/dynamics/contributions.hpp"
#include "thicken/terms/contact_spring.hpp"

namespace thicken {
namespace {

TEST(PairLoop, TheReachScreenSkipsOnlyPairsNoTermActsOn) {
  Configuration c = dense_configuration(300, 0.5, 7);
  for (auto& x : c.particles.position) x *= 0.995;  // squeeze a little: overlaps as well as gaps
  const Lubrication lub(LubricationParams{});
  const ContactSpring spring(ContactSpringParams{1e4});
  const InteractionTerm* terms[] = {&spring, &lub};
  NeighbourList list(NeighbourSettings{1.0},
                     [&](double ai, double aj) { return std::max(lub.range(ai, aj), 0.0); });
  list.build(c.particles.position, c.particles.radius, c.box, 0.3);
  ASSERT_EQ(list.reach_squared().size(), list.pairs().size());
  const PairInputs in{c.particles.position, c.particles.radius, c.particles.species, &c.box, 0.3};
  Contributions all, screened;
  all.reset(c.particles.size(), 2);
  screened.reset(c.particles.size(), 2);
  accumulate_pair_forces(terms, list.pairs(), in, true, all);
  accumulate_pair_forces(terms, list.pairs(), in, true, screened, false, list.reach_squared());

  // The skin lists pairs that nothing acts on, so the screen has something to skip...
  std::size_t beyond = 0;
  for (std::size_t p = 0; p < list.pairs().size(); ++p) {
    const auto [i, j] = list.pairs()[p];
    const double d = c.box.separation(c.particles.position[i], c.particles.position[j], 0.3).norm();
    beyond += d * d >= list.reach_squared()[p];
  }
  EXPECT_GT(beyond, list.pairs().size() / 4);
  ASSERT_GT(all.contacts, 10u);
  ASSERT_GT(all.hydrodynamics.size(), 100u);
  // ...and skipping it changes nothing.
  EXPECT_EQ(screened.contacts, all.contacts);
  EXPECT_EQ(screened.largest_overlap, all.largest_overlap);
  ASSERT_EQ(screened.hydrodynamics.size(), all.hydrodynamics.size());
  for (std::size_t p = 0; p < all.hydrodynamics.size(); ++p) {
    EXPECT_EQ(screened.hydrodynamics[p].i, all.hydrodynamics[p].i);
    EXPECT_EQ(screened.hydrodynamics[p].j, all.hydrodynamics[p].j);
    EXPECT_EQ(screened.hydrodynamics[p].unit_strain_stresslet_xz,
              all.hydrodynamics[p].unit_strain_stresslet_xz);
  }
  for (std::size_t i = 0; i < c.particles.size(); ++i) {
    EXPECT_EQ(screened.force[i], all.force[i]);
    EXPECT_EQ(screened.torque[i], all.torque[i]);
  }
  EXPECT_EQ(screened.virial[0], all.virial[0]);
}

}  // namespace
}  // namespace thicken
