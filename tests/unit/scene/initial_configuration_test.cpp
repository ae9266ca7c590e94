#include "thicken/scene/initial_configuration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "thicken/core/error.hpp"
#include "thicken/neighbours/neighbour_list.hpp"

namespace thicken {
namespace {

// The paper's mixture (alpha = 0.25, xi = 0.2, phi = 0.53) at a test-sized N.
GeneratedParticles paper_mixture(int count) {
  GeneratedParticles p;
  p.count = count;
  p.volume_fraction = 0.53;
  p.size_ratio = 0.25;
  p.small_fraction = 0.2;
  p.seed = 7;
  p.overlap_tolerance = 1e-4;
  return p;
}

// Largest overlap over all pairs, by brute force (0 if none).
double brute_force_largest_overlap(const Configuration& c) {
  const Particles& p = c.particles;
  const auto touching = brute_force_pairs(
      p.position, p.radius, c.box, c.strain, [](double, double) { return 0.0; }, 0.0);
  double worst = 0.0;
  for (const NeighbourPair& pair : touching) {
    const double r = c.box.separation(p.position[pair.i], p.position[pair.j], c.strain).norm();
    worst = std::max(worst, p.radius[pair.i] + p.radius[pair.j] - r);
  }
  return worst;
}

int count_species(const Particles& p, Species s) {
  return static_cast<int>(std::count(p.species.begin(), p.species.end(), s));
}

TEST(SmallParticleCount, PaperMixture) {
  // x = 1 / [1 + (1/64)(1/0.2 - 1)] = 0.941176..., 2000 x = 1882.35 (M2).
  EXPECT_EQ(small_particle_count(2000, 0.25, 0.2), 1882);
}

TEST(SmallParticleCount, EndPointsAndMonodisperse) {
  EXPECT_EQ(small_particle_count(2000, 0.25, 0.0), 0);
  EXPECT_EQ(small_particle_count(2000, 0.25, 1.0), 2000);
  EXPECT_EQ(small_particle_count(100, 1.0, 0.3), 100);  // one species: all "small"
  EXPECT_EQ(small_particle_count(100, 1.0, 0.0), 0);
  // x = 1 / (1 + 0.125) = 0.888..., 100 x rounds to 89.
  EXPECT_EQ(small_particle_count(100, 0.5, 0.5), 89);
}

TEST(GenerateConfiguration, PaperMixtureAtSmallN) {
  const GeneratedParticles params = paper_mixture(400);
  GenerationReport report;
  const Configuration c = generate_configuration(params, &report);
  const Particles& p = c.particles;
  ASSERT_EQ(p.size(), 400u);
  ASSERT_EQ(p.position.size(), 400u);
  ASSERT_EQ(p.species.size(), 400u);

  const int small = small_particle_count(400, 0.25, 0.2);
  EXPECT_EQ(report.small_count, small);
  EXPECT_EQ(report.large_count, 400 - small);
  EXPECT_EQ(count_species(p, Species::small), small);
  EXPECT_EQ(count_species(p, Species::large), 400 - small);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(p.radius[i], p.species[i] == Species::small ? 1.0 : 4.0);

  // The box was sized for phi (M2).
  EXPECT_NEAR(p.total_volume() / c.box.volume(), 0.53, 1e-12);
  EXPECT_EQ(c.strain, 0.0);

  for (const Vec3& r : p.position)
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(r[d], 0.0);
      EXPECT_LT(r[d], c.box.edge());
    }

  const double overlap = brute_force_largest_overlap(c);
  EXPECT_LT(overlap, params.overlap_tolerance);
  EXPECT_NEAR(report.largest_overlap, overlap, 1e-12);
  EXPECT_GT(report.relaxation_sweeps, 1);  // random positions do overlap
  EXPECT_GE(report.wall_seconds, 0.0);
}

TEST(GenerateConfiguration, AllLargeAndAllSmall) {
  GeneratedParticles params = paper_mixture(300);
  params.small_fraction = 0.0;
  params.count = 80;  // radius 4: a box for 80 of them is already large
  Configuration c = generate_configuration(params);
  EXPECT_EQ(count_species(c.particles, Species::large), 80);
  EXPECT_EQ(c.particles.largest_radius(), 4.0);
  EXPECT_LT(brute_force_largest_overlap(c), params.overlap_tolerance);

  params.small_fraction = 1.0;
  params.count = 300;
  c = generate_configuration(params);
  EXPECT_EQ(count_species(c.particles, Species::small), 300);
  EXPECT_EQ(c.particles.largest_radius(), 1.0);
  EXPECT_NEAR(c.particles.total_volume() / c.box.volume(), 0.53, 1e-12);
  EXPECT_LT(brute_force_largest_overlap(c), params.overlap_tolerance);
}

TEST(GenerateConfiguration, DenseMonodisperse) {
  GeneratedParticles params;
  params.count = 500;
  params.volume_fraction = 0.6;
  params.size_ratio = 1.0;
  params.small_fraction = 0.5;
  params.seed = 3;
  params.overlap_tolerance = 1e-4;
  GenerationReport report;
  const Configuration c = generate_configuration(params, &report);
  EXPECT_EQ(report.small_count, 500);
  EXPECT_EQ(c.particles.largest_radius(), 1.0);
  EXPECT_NEAR(c.particles.total_volume() / c.box.volume(), 0.6, 1e-12);
  EXPECT_LT(brute_force_largest_overlap(c), params.overlap_tolerance);
}

TEST(GenerateConfiguration, SameSeedSameConfigurationOtherSeedAnother) {
  GeneratedParticles params = paper_mixture(300);
  const Configuration a = generate_configuration(params);
  const Configuration b = generate_configuration(params);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_EQ(a.box.edge(), b.box.edge());
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    EXPECT_EQ(a.particles.position[i], b.particles.position[i]) << "particle " << i;

  params.seed = 8;
  const Configuration other = generate_configuration(params);
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    if (a.particles.position[i] == other.particles.position[i]) ++same;
  EXPECT_EQ(same, 0u);
}

TEST(GenerateConfiguration, TighterToleranceIsHonoured) {
  // Dense and monodisperse, where the last overlaps die slowly enough for the tolerance to matter.
  GeneratedParticles params;
  params.count = 300;
  params.volume_fraction = 0.6;
  params.size_ratio = 1.0;
  params.small_fraction = 1.0;
  params.seed = 5;
  for (double tolerance : {1e-3, 1e-7}) {
    params.overlap_tolerance = tolerance;
    GenerationReport report;
    const Configuration c = generate_configuration(params, &report);
    const double overlap = brute_force_largest_overlap(c);
    EXPECT_LT(overlap, tolerance);
    EXPECT_NEAR(report.largest_overlap, overlap, 1e-12);
  }
}

TEST(GenerateConfiguration, PaperMixtureAtPaperSize) {
  const GeneratedParticles params = paper_mixture(2000);
  GenerationReport report;
  const Configuration c = generate_configuration(params, &report);
  EXPECT_EQ(report.small_count, 1882);
  EXPECT_EQ(report.large_count, 118);
  EXPECT_NEAR(c.particles.total_volume() / c.box.volume(), 0.53, 1e-12);
  EXPECT_LT(brute_force_largest_overlap(c), params.overlap_tolerance);
}

void expect_input_error(const GeneratedParticles& params, const std::string& key) {
  try {
    generate_configuration(params);
    ADD_FAILURE() << "expected InputError for " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(GenerateConfiguration, RejectsEachInvalidParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const GeneratedParticles good = paper_mixture(300);
  for (int count : {0, -5}) {
    GeneratedParticles p = good;
    p.count = count;
    expect_input_error(p, "particles.count");
  }
  for (double phi : {0.0, -0.1, 0.74, 0.8, nan}) {
    GeneratedParticles p = good;
    p.volume_fraction = phi;
    expect_input_error(p, "particles.volume_fraction");
  }
  for (double alpha : {0.0, -0.25, 1.5, nan}) {
    GeneratedParticles p = good;
    p.size_ratio = alpha;
    expect_input_error(p, "particles.size_ratio");
  }
  for (double xi : {-0.1, 1.1, nan}) {
    GeneratedParticles p = good;
    p.small_fraction = xi;
    expect_input_error(p, "particles.small_fraction");
  }
  for (double tol : {0.0, -1e-4, nan, std::numeric_limits<double>::infinity()}) {
    GeneratedParticles p = good;
    p.overlap_tolerance = tol;
    expect_input_error(p, "particles.overlap_tolerance");
  }
  EXPECT_THROW(small_particle_count(0, 0.25, 0.2), InputError);
  EXPECT_THROW(small_particle_count(10, 0.0, 0.2), InputError);
  EXPECT_THROW(small_particle_count(10, 0.25, 1.2), InputError);
}

TEST(GenerateConfiguration, RejectsABoxTooSmallForItsLargestSphere) {
  GeneratedParticles p = paper_mixture(2);
  expect_input_error(p, "particles.count");
}

}  // namespace
}  // namespace thicken
