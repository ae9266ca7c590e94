// Stress and fabric by contact type (M9) on a hand-made configuration with one contact of each
// type: each type's normal contact stress against the pair's own virial, the parts' sums against
// their totals, the frictional shares, and <n_x n_z> of each contact's direction.
#include <gtest/gtest.h>

#include <cmath>

#include "thicken/core/units.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/rheology/contact_statistics.hpp"

namespace thicken {
namespace {

const TypedStressPart& part_named(const Observation& o, const std::string& name) {
  for (const auto& p : o.typed_stress_parts)
    if (p.name == name) return p;
  ADD_FAILURE() << "no typed part " << name;
  return o.typed_stress_parts.front();
}

const Mat3& total_named(const Observation& o, const std::string& name) {
  for (const auto& p : o.stress_parts)
    if (p.name == name) return p.stress;
  ADD_FAILURE() << "no part " << name;
  return o.stress_parts.front().stress;
}

TEST(ContactTypeStress, EachTypesPartIsItsPairsAndThePartsSumToTheTotals) {
  const double L = 30.0, kn = 100.0;
  // Large-large along x (overlap 0.1), large-small along z (0.05), small-small along (1, 0, 1).
  const Vec3 l1(10.0, 15.0, 10.0), l2 = l1 + Vec3(3.9, 0.0, 0.0), s1 = l2 + Vec3(0.0, 0.0, 2.95);
  const Vec3 s2 = s1 + 1.96 * Vec3(1.0, 0.0, 1.0).normalized();
  Configuration c{Particles{}, LeesEdwardsBox(L), 0.0, 0.0};
  c.particles.add(l1, 2.0, Species::large);
  c.particles.add(l2, 2.0, Species::large);
  c.particles.add(s1, 1.0, Species::small);
  c.particles.add(s2, 1.0, Species::small);
  Scene scene;
  scene.control = RateControl{1.0};
  FrictionParams friction;
  friction.critical_load = 1e-3;  // every contact starts frictional (F_n = k_n overlap >> F*)
  scene.terms = {StokesDragParams{}, ContactSpringParams{kn}, LubricationParams{}, friction};
  SuspensionDynamics system(c, scene, NeighbourSettings{0.5});
  std::vector<double> y = system.initial_state();
  // Stretched springs: nonzero tangential forces (every slot; only the frictional ones act).
  for (std::size_t k = 3 * c.particles.size() + 1; k < y.size(); k += 3) {
    y[k] = 1e-3;
    y[k + 1] = 2e-3;
    y[k + 2] = -1e-3;
  }
  const Observation o = system.observe(0.0, y);
  ASSERT_EQ(o.contacts_by_type, (ByType<std::size_t>{1, 1, 1}));
  ASSERT_EQ(o.frictional_pairs.size(), 3u);
  EXPECT_TRUE(std::is_sorted(o.frictional_pairs.begin(), o.frictional_pairs.end()));

  const double scale = 1.0 / (c.box.volume() * units::sigma0);
  const TypedStressPart& normal = part_named(o, "contact_normal");
  const Vec3 pairs[3][2] = {{l1, l2}, {l2, s1}, {s1, s2}};
  const double radii[3][2] = {{2.0, 2.0}, {2.0, 1.0}, {1.0, 1.0}};
  for (std::size_t t = 0; t < 3; ++t) {
    const Vec3 r = pairs[t][1] - pairs[t][0];
    const double overlap = radii[t][0] + radii[t][1] - r.norm();
    const Mat3 w = r * (-kn * overlap * r.normalized()).transpose();
    const Mat3 expected = scale * 0.5 * (w + w.transpose());
    EXPECT_LT((normal.by_type[t] - expected).norm(), 1e-12 * expected.norm()) << t;
    // Every contact is frictional: the frictional share is all of it.
    EXPECT_LT((normal.frictional[t] - expected).norm(), 1e-12 * expected.norm()) << t;
  }
  for (const char* name : {"contact_normal", "hydrodynamic", "contact_tangential"}) {
    const TypedStressPart& typed = part_named(o, name);
    const Mat3 sum = typed.by_type[0] + typed.by_type[1] + typed.by_type[2];
    const Mat3& total = total_named(o, name);
    ASSERT_GT(total.norm(), 0.0) << name;
    EXPECT_LT((sum - total).norm(), 1e-12 * total.norm()) << name;
    for (std::size_t t = 0; t < 3; ++t) EXPECT_GT(typed.by_type[t].norm(), 0.0) << name << t;
  }
  const TypedStressPart& tangential = part_named(o, "contact_tangential");
  EXPECT_TRUE(tangential.wholly_frictional);
  // Each pair is a contact, lubricated at the clamped gap: the frictional share of the
  // lubrication is all of it.
  const TypedStressPart& hydro = part_named(o, "hydrodynamic");
  for (std::size_t t = 0; t < 3; ++t)
    EXPECT_LT((hydro.frictional[t] - hydro.by_type[t]).norm(), 1e-12 * hydro.by_type[t].norm());
  // <n_x n_z>: 0 along x and along z, 1/2 along (1, 0, 1) / sqrt 2.
  EXPECT_NEAR(o.fabric_xz[0], 0.0, 1e-15);
  EXPECT_NEAR(o.fabric_xz[1], 0.0, 1e-15);
  EXPECT_NEAR(o.fabric_xz[2], 0.5, 1e-12);
}

TEST(ContactTypeStress, ThreeSizeClassesGiveSixTypesThatSumToTheTotals) {
  // Six isolated pairs, one of each type of the labels 1, 2, 3 (radii 3, 2, 1), each pair along
  // its own direction with an overlap of 0.02.
  const double L = 80.0, kn = 100.0;
  const double radius[] = {0.0, 3.0, 2.0, 1.0};
  const int labels[6][2] = {{1, 1}, {1, 2}, {2, 2}, {1, 3}, {2, 3}, {3, 3}};
  Configuration c{Particles{}, LeesEdwardsBox(L), 0.0, 0.0};
  std::vector<Vec3> separations;
  for (int k = 0; k < 6; ++k) {
    const Vec3 at(10.0 + 12.0 * k, 40.0, 40.0);
    const Vec3 n = Vec3(1.0, 0.3 * k, 1.0 - 0.2 * k).normalized();
    const double reach = radius[labels[k][0]] + radius[labels[k][1]] - 0.02;
    c.particles.add(at, radius[labels[k][0]], static_cast<Species>(labels[k][0]));
    c.particles.add(at + reach * n, radius[labels[k][1]], static_cast<Species>(labels[k][1]));
    separations.push_back(reach * n);
  }
  Scene scene;
  scene.control = RateControl{1.0};
  FrictionParams friction;
  friction.critical_load = 1e-3;  // every contact frictional
  scene.terms = {StokesDragParams{}, ContactSpringParams{kn}, LubricationParams{}, friction};
  SuspensionDynamics system(c, scene, NeighbourSettings{0.5});
  const Observation o = system.observe(0.0, system.initial_state());
  ASSERT_EQ(o.contact_types, 6);
  for (int k = 0; k < 6; ++k) {
    const auto t = static_cast<std::size_t>(
        contact_type(static_cast<Species>(labels[k][0]), static_cast<Species>(labels[k][1])));
    EXPECT_EQ(t, static_cast<std::size_t>(k));  // the pairs were listed in type order
    EXPECT_EQ(o.contacts_by_type[t], 1u) << k;
    EXPECT_EQ(o.frictional_by_type[t], 1u) << k;
  }
  const double scale = 1.0 / (c.box.volume() * units::sigma0);
  const TypedStressPart& normal = part_named(o, "contact_normal");
  for (std::size_t t = 0; t < 6; ++t) {
    const Vec3& r = separations[t];
    const Mat3 w = r * (-kn * 0.02 * r.normalized()).transpose();
    const Mat3 expected = scale * 0.5 * (w + w.transpose());
    EXPECT_LT((normal.by_type[t] - expected).norm(), 1e-12 * expected.norm()) << t;
  }
  for (const char* name : {"contact_normal", "hydrodynamic"}) {
    const TypedStressPart& typed = part_named(o, name);
    Mat3 sum = Mat3::Zero();
    for (std::size_t t = 0; t < 6; ++t) {
      EXPECT_GT(typed.by_type[t].norm(), 0.0) << name << t;
      sum += typed.by_type[t];
    }
    const Mat3& total = total_named(o, name);
    EXPECT_LT((sum - total).norm(), 1e-12 * total.norm()) << name;
  }
  const ContactFractions f = contact_fractions(o);
  double f_sum = 0.0;
  for (std::size_t t = 0; t < 6; ++t) {
    EXPECT_DOUBLE_EQ(f.f_by_type[t], 1.0 / 6.0) << t;
    f_sum += f.f_by_type[t];
  }
  EXPECT_DOUBLE_EQ(f_sum, f.f);
}

TEST(ContactTypeStress, BelowTheCriticalLoadNoContactIsFrictionalAndTheSharesAreZero) {
  Configuration c{Particles{}, LeesEdwardsBox(30.0), 0.0, 0.0};
  c.particles.add(Vec3(10.0, 15.0, 10.0), 2.0, Species::large);
  c.particles.add(Vec3(13.99, 15.0, 10.0), 2.0, Species::large);  // F_n = 100 x 0.01 = 1 < F*
  Scene scene;
  scene.control = RateControl{1.0};
  FrictionParams friction;
  friction.critical_load = 10.0;
  scene.terms = {StokesDragParams{}, ContactSpringParams{100.0}, LubricationParams{}, friction};
  SuspensionDynamics system(c, scene, NeighbourSettings{0.5});
  const Observation o = system.observe(0.0, system.initial_state());
  EXPECT_TRUE(o.frictional_pairs.empty());
  const TypedStressPart& normal = part_named(o, "contact_normal");
  EXPECT_GT(normal.by_type[0].norm(), 0.0);
  EXPECT_EQ(normal.frictional[0].norm(), 0.0);
  EXPECT_EQ(part_named(o, "hydrodynamic").frictional[0].norm(), 0.0);
  EXPECT_EQ(part_named(o, "contact_tangential").by_type[0].norm(), 0.0);
}

}  // namespace
}  // namespace thicken
