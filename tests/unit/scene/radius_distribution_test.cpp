// Generated radii that are not bidisperse: lognormal (polydispersity) and given one per sphere,
// and the size classes that label them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "thicken/core/error.hpp"
#include "thicken/scene/initial_configuration.hpp"
#include "thicken/scene/particles.hpp"

namespace thicken {
namespace {

GeneratedParticles lognormal(int count, double polydispersity, double phi, std::uint64_t seed) {
  GeneratedParticles p;
  p.count = count;
  p.volume_fraction = phi;
  p.polydispersity = polydispersity;
  p.seed = seed;
  return p;
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double variance_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double sum = 0.0;
  for (double x : v) sum += (x - m) * (x - m);
  return sum / static_cast<double>(v.size() - 1);
}

TEST(LognormalRadii, LogRadiiHaveTheNormalsMeanAndVariance) {
  // ln a ~ Normal(-s^2/2, s^2) with s^2 = ln(1 + p^2): mean radius 1, sd/mean p. Checked on the
  // sample of 20000 against 4 standard errors of each moment (a normal's sample variance has the
  // standard error s^2 sqrt(2 / (n - 1))).
  const double p = 0.2;
  const int n = 20000;
  const Configuration c = generate_configuration(lognormal(n, p, 0.3, 5));
  std::vector<double> log_radius;
  for (double a : c.particles.radius) log_radius.push_back(std::log(a));
  const double s2 = std::log1p(p * p);
  EXPECT_NEAR(mean_of(log_radius), -0.5 * s2, 4.0 * std::sqrt(s2 / n));
  EXPECT_NEAR(variance_of(log_radius), s2, 4.0 * s2 * std::sqrt(2.0 / (n - 1)));
  EXPECT_NEAR(mean_of(c.particles.radius), 1.0, 4.0 * p / std::sqrt(n));
  EXPECT_NEAR(c.particles.polydispersity(), p, 0.01);
}

TEST(LognormalRadii, ThePaperSizedSceneReachesPhi055AtTwentyPercent) {
  GenerationReport report;
  const GeneratedParticles params = lognormal(2000, 0.2, 0.55, 1);
  const Configuration c = generate_configuration(params, &report);
  EXPECT_LT(largest_overlap(c), params.overlap_tolerance);
  EXPECT_NEAR(c.particles.total_volume() / c.box.volume(), 0.55, 1e-12);
  EXPECT_EQ(c.box.edge(), generated_box_edge(params));
  // One size class until Scene::size_class_edges splits it.
  EXPECT_EQ(report.small_count, 2000);
  EXPECT_TRUE(
      std::ranges::all_of(c.particles.species, [](Species s) { return s == Species::small; }));
}

TEST(LognormalRadii, TheSeedFixesTheRadii) {
  const Configuration a = generate_configuration(lognormal(300, 0.3, 0.4, 9));
  const Configuration b = generate_configuration(lognormal(300, 0.3, 0.4, 9));
  const Configuration other = generate_configuration(lognormal(300, 0.3, 0.4, 10));
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  EXPECT_EQ(a.particles.position, b.particles.position);
  EXPECT_NE(a.particles.radius, other.particles.radius);
  // generated_radii lists the distinct radii, the largest first, before any is placed.
  std::vector<double> distinct = a.particles.radius;
  std::sort(distinct.begin(), distinct.end(), std::greater<>());
  EXPECT_EQ(generated_radii(lognormal(300, 0.3, 0.4, 9)), distinct);
}

TEST(GivenRadii, AreKeptInTheirOrderAtTheVolumeFraction) {
  GeneratedParticles p;
  p.volume_fraction = 0.4;
  for (int k = 0; k < 200; ++k) p.radii.push_back(k % 3 == 0 ? 2.0 : 0.5 + 0.01 * k);
  p.count = 200;
  const Configuration c = generate_configuration(p);
  EXPECT_EQ(c.particles.radius, p.radii);
  EXPECT_NEAR(c.particles.total_volume() / c.box.volume(), 0.4, 1e-12);
  EXPECT_LT(largest_overlap(c), p.overlap_tolerance);
}

TEST(GivenRadii, RefusesBadRadiiAndAMismatchedCount) {
  GeneratedParticles p;
  p.radii = {1.0, 0.0, 1.0};
  p.count = 3;
  EXPECT_THROW(generate_configuration(p), InputError);
  p.radii = {1.0, -1.0, 1.0};
  EXPECT_THROW(generate_configuration(p), InputError);
  p.radii = {1.0, 1.0, 1.0};
  p.count = 4;
  EXPECT_THROW(generate_configuration(p), InputError);
  GeneratedParticles q = lognormal(10, 1.0, 0.3, 1);
  EXPECT_THROW(generate_configuration(q), InputError);
}

TEST(SizeClasses, TwoClassesSplitAtTheMiddleEdge) {
  Particles p;
  for (double a : {0.5, 0.99, 1.0, 1.5, 2.0}) p.add(Vec3::Zero(), a, Species::small);
  const std::vector<double> edges = {0.5, 1.0, 2.0};
  label_size_classes(p, edges);
  const std::vector<Species> expected = {Species::small, Species::small, Species::large,
                                         Species::large, Species::large};
  EXPECT_EQ(p.species, expected);
  const std::vector<double> one = {0.0, 3.0};
  label_size_classes(p, one);
  EXPECT_TRUE(std::ranges::all_of(p.species, [](Species s) { return s == Species::small; }));
  const std::vector<double> none;
  p.species[0] = Species::large;
  label_size_classes(p, none);  // no edges: the source's labels stay
  EXPECT_EQ(p.species[0], Species::large);
}

TEST(SizeClasses, MoreClassesAreLabelledFromTheLargest) {
  Particles p;
  for (double a : {0.5, 0.79, 0.8, 1.19, 1.2, 1.5, 2.0}) p.add(Vec3::Zero(), a, Species::small);
  const std::vector<double> three = {0.5, 0.8, 1.2, 2.0};
  label_size_classes(p, three);
  const std::vector<int> expected = {3, 3, 2, 2, 1, 1, 1};
  for (std::size_t k = 0; k < p.size(); ++k)
    EXPECT_EQ(species_label(p.species[k]), expected[k]) << p.radius[k];
  EXPECT_EQ(p.labels(), 3);
  const std::vector<double> four = {0.5, 0.8, 1.2, 1.5, 2.0};
  label_size_classes(p, four);
  EXPECT_EQ(p.labels(), 4);
  EXPECT_EQ(species_label(p.species[0]), 4);
  EXPECT_EQ(species_label(p.species[5]), 1);  // 1.5: the last class's lower edge
  EXPECT_EQ(species_label(p.species[4]), 2);
}

TEST(ContactTypes, KeepThePapersIndicesAndNameEveryPairOnce) {
  EXPECT_EQ(contact_type(Species::large, Species::large), 0);
  EXPECT_EQ(contact_type(Species::large, Species::small), 1);
  EXPECT_EQ(contact_type(Species::small, Species::large), 1);
  EXPECT_EQ(contact_type(Species::small, Species::small), 2);
  EXPECT_EQ(contact_types(2), 3);
  EXPECT_EQ(contact_types(kMostSizeClasses), kMostContactTypes);
  std::vector<bool> seen(kMostContactTypes, false);
  for (int i = 1; i <= kMostSizeClasses; ++i)
    for (int j = i; j <= kMostSizeClasses; ++j) {
      const int t = contact_type(static_cast<Species>(i), static_cast<Species>(j));
      ASSERT_GE(t, 0);
      ASSERT_LT(t, contact_types(j));  // a type of labels up to j is among the first of j labels
      EXPECT_FALSE(seen[static_cast<std::size_t>(t)]) << i << j;
      seen[static_cast<std::size_t>(t)] = true;
      EXPECT_EQ(contact_type_name(t), std::to_string(i) + std::to_string(j));
      EXPECT_EQ(contact_type(static_cast<Species>(j), static_cast<Species>(i)), t);
    }
}

TEST(SizeClasses, ARadiusOutsideTheEdgesIsRefusedByName) {
  Particles p;
  for (double a : {0.5, 2.5}) p.add(Vec3::Zero(), a, Species::small);
  const std::vector<double> edges = {0.5, 1.0, 2.0};
  try {
    label_size_classes(p, edges);
    FAIL() << "accepted a radius outside the edges";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("particles.size_class_edges"), std::string::npos) << message;
    EXPECT_NE(message.find("sphere 1 has radius 2.5"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace thicken
