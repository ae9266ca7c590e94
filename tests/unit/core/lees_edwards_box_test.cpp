#include "thicken/core/lees_edwards_box.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "thicken/core/error.hpp"

namespace thicken {
namespace {

constexpr double kEdge = 10.0;
constexpr double kTol = 1e-9;

void expect_near(const Vec3& actual, const Vec3& expected, double tol = kTol) {
  EXPECT_NEAR(actual.x(), expected.x(), tol) << "actual " << actual.transpose();
  EXPECT_NEAR(actual.y(), expected.y(), tol) << "actual " << actual.transpose();
  EXPECT_NEAR(actual.z(), expected.z(), tol) << "actual " << actual.transpose();
}

// x mod L into [0, L).
double mod_edge(double x) {
  return x - kEdge * std::floor(x / kEdge);
}

class LeesEdwardsBoxAtStrain : public ::testing::TestWithParam<double> {};

TEST_P(LeesEdwardsBoxAtStrain, ShiftIsStrainTimesEdgeModuloEdge) {
  const double strain = GetParam();
  const LeesEdwardsBox box(kEdge);
  const double s = box.shift(strain);
  EXPECT_GE(s, 0.0);
  EXPECT_LT(s, kEdge);
  EXPECT_NEAR(std::remainder(s - strain * kEdge, kEdge), 0.0, kTol);
}

TEST_P(LeesEdwardsBoxAtStrain, ShiftIsPeriodicInStrainWithPeriodOne) {
  const double strain = GetParam();
  const LeesEdwardsBox box(kEdge);
  for (int k : {-3, -1, 1, 2, 5}) {
    // Compare on the circle: a shift of 0 and one of L - 1e-15 are the same offset.
    const double d = box.shift(strain + k) - box.shift(strain);
    EXPECT_NEAR(std::remainder(d, kEdge), 0.0, kTol) << "k = " << k;
  }
}

TEST_P(LeesEdwardsBoxAtStrain, CrossingThePlusZFaceShiftsXByMinusShift) {
  const double strain = GetParam();
  const LeesEdwardsBox box(kEdge);
  const double s = box.shift(strain);
  const Vec3 inside(3.7, 4.2, kEdge - 0.2);
  // Pushed by 0.5 in +z it leaves through the top face and comes back through the bottom.
  const Vec3 pushed = inside + Vec3(0.0, 0.0, 0.5);
  expect_near(box.wrap(pushed, strain), Vec3(mod_edge(3.7 - s), 4.2, 0.3));
  // And through the bottom face the other way.
  const Vec3 below(3.7, 4.2, -0.3);
  expect_near(box.wrap(below, strain), Vec3(mod_edge(3.7 + s), 4.2, kEdge - 0.3));
}

TEST_P(LeesEdwardsBoxAtStrain, WrapLandsInTheBoxOnAnImage) {
  const double strain = GetParam();
  const LeesEdwardsBox box(kEdge);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0 * kEdge, 4.0 * kEdge);
  for (int k = 0; k < 200; ++k) {
    const Vec3 r(u(rng), u(rng), u(rng));
    const Vec3 w = box.wrap(r, strain);
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(w[d], 0.0);
      EXPECT_LT(w[d], kEdge);
    }
    expect_near(box.separation(w, r, strain), Vec3::Zero(), 1e-9);
  }
}

TEST_P(LeesEdwardsBoxAtStrain, SeparationAcrossTheZBoundaryIncludesTheShift) {
  const double strain = GetParam();
  const LeesEdwardsBox box(kEdge);
  const double s = box.shift(strain);
  // j near the bottom face; its image across the top face sits at (xj + s, yj, zj + L).
  const Vec3 rj(2.0, 5.0, 0.3);
  const Vec3 ri(mod_edge(2.0 + s + 0.4), 4.9, kEdge - 0.5);
  expect_near(box.separation(ri, rj, strain), Vec3(-0.4, 0.1, 0.8));
  expect_near(box.separation(rj, ri, strain), Vec3(0.4, -0.1, -0.8));
}

TEST_P(LeesEdwardsBoxAtStrain, SeparationIsTheSameForEveryImage) {
  const double strain = GetParam();
  const LeesEdwardsBox box(kEdge);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-kEdge, 2.0 * kEdge);
  std::uniform_int_distribution<int> image(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 ri(u(rng), u(rng), u(rng));
    const Vec3 rj(u(rng), u(rng), u(rng));
    const Vec3 d = box.separation(ri, rj, strain);
    for (int d_axis = 0; d_axis < 3; ++d_axis) EXPECT_LE(std::abs(d[d_axis]), 0.5 * kEdge + kTol);
    const int k = image(rng), m = image(rng), n = image(rng);
    const Vec3 offset(k * strain * kEdge + m * kEdge, n * kEdge, k * kEdge);
    expect_near(box.separation(ri, rj + offset, strain), d, 1e-8);
    expect_near(box.separation(ri + offset, rj, strain), d, 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(Strains, LeesEdwardsBoxAtStrain,
                         ::testing::Values(0.0, 0.3, 1.0, 7.5, 2.718281828));

// The minimum image's inline rounding: std::round's halves away from zero, on integers, halves
// and everything between.
TEST(LeesEdwardsBox, NearestIntegerRoundsLikeStdRound) {
  for (double x : {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49, -0.51, 3.0, -7.0, 1e12 + 0.5})
    EXPECT_EQ(nearest_integer(x), std::round(x)) << x;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int trial = 0; trial < 10000; ++trial) {
    const double x = u(rng);
    EXPECT_EQ(nearest_integer(x), std::round(x)) << x;
  }
}

// The loop form (one Images per strain) finds the shortest of all Lees-Edwards images of a near
// pair, as a search over the images finds it.
TEST(LeesEdwardsBox, ImagesGiveTheShortestSeparation) {
  const LeesEdwardsBox box(kEdge);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, kEdge);
  std::uniform_int_distribution<int> image(-2, 2);
  for (double strain : {0.0, 0.37, 5.2}) {
    const LeesEdwardsBox::Images images = box.images(strain);
    const double s = box.shift(strain);
    for (int trial = 0; trial < 100; ++trial) {
      // Closer than a quarter edge in each direction (the neighbour list's pairs), then moved to
      // some other image.
      const Vec3 ri(u(rng), u(rng), u(rng));
      const Vec3 near(u(rng) / 4 - kEdge / 8, u(rng) / 4 - kEdge / 8, u(rng) / 4 - kEdge / 8);
      const int k = image(rng), m = image(rng), n = image(rng);
      const Vec3 rj = ri + near + Vec3(k * s + m * kEdge, n * kEdge, k * kEdge);
      Vec3 shortest = rj - ri;
      for (int a = -3; a <= 3; ++a)
        for (int b = -3; b <= 3; ++b)
          for (int c = -3; c <= 3; ++c) {
            const Vec3 d = rj - ri + Vec3(a * s + b * kEdge, c * kEdge, a * kEdge);
            if (d.norm() < shortest.norm()) shortest = d;
          }
      expect_near(images.separation(ri, rj), shortest, 1e-9);
    }
  }
}

TEST(LeesEdwardsBox, ShiftOfNegativeStrainWrapsIntoTheBox) {
  const LeesEdwardsBox box(kEdge);
  EXPECT_NEAR(box.shift(-0.3), 0.7 * kEdge, kTol);
  EXPECT_NEAR(box.shift(7.5), 0.5 * kEdge, kTol);
}

TEST(LeesEdwardsBox, AffineVelocityVanishesInTheMidPlane) {
  const LeesEdwardsBox box(kEdge);
  expect_near(box.affine_velocity(Vec3(1.0, 2.0, 0.5 * kEdge), 3.0), Vec3::Zero());
  expect_near(box.affine_velocity(Vec3(1.0, 2.0, kEdge), 3.0), Vec3(1.5 * kEdge, 0.0, 0.0));
}

TEST(LeesEdwardsBox, RejectsANonPositiveEdge) {
  EXPECT_THROW(LeesEdwardsBox(0.0), InputError);
  EXPECT_THROW(LeesEdwardsBox(-1.0), InputError);
  EXPECT_THROW(LeesEdwardsBox(std::nan("")), InputError);
}

}  // namespace
}  // namespace thicken
