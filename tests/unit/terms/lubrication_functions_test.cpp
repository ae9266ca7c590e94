#include "thicken/terms/lubrication_functions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "thicken/core/units.hpp"
#include "thicken/terms/pair_hydrodynamics.hpp"

namespace thicken {
namespace {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Entries = LubricationCoefficients::Entries;

constexpr double kGap = 0.01;  // reduced gap s used where any gap will do
constexpr double kDelta = 1e-3;

struct Radii {
  double i;
  double j;
};
std::string describe(const Radii& r) {
  return "a_i = " + std::to_string(r.i) + ", a_j = " + std::to_string(r.j);
}

// lambda = a_j / a_i in {1, 1.4, 0.25, 4}, plus a pair with a_i != 1 so dimensions are exercised.
const std::vector<Radii> kRadii = {{1.0, 1.0}, {1.0, 1.4}, {1.0, 0.25}, {1.0, 4.0}, {0.5, 2.0}};

Mat12 full_matrix(const PairResistance& r) {
  Mat12 m;
  m << r.ii, r.ij, r.ij.transpose(), r.jj;
  return m;
}

Vec12 stack(const Vec6& a, const Vec6& b) {
  Vec12 v;
  v << a, b;
  return v;
}

Vec6 motion(const Vec3& u, const Vec3& omega) {
  Vec6 v;
  v << u, omega;
  return v;
}

// Swaps the roles of i and j in a 12-vector or a 12x12 matrix.
Mat12 swap_particles() {
  Mat12 p = Mat12::Zero();
  p.topRightCorner<6, 6>().setIdentity();
  p.bottomLeftCorner<6, 6>().setIdentity();
  return p;
}

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  const Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

Vec6 random_motion(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Vec6 v;
  for (int k = 0; k < 6; ++k) v(k) = g(rng);
  return v;
}

Mat3 random_traceless_symmetric(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Mat3 a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a(r, c) = g(rng);
  const Mat3 s = 0.5 * (a + a.transpose());
  return s - (s.trace() / 3.0) * Mat3::Identity();
}

// Unit simple shear (M1): E_xz = E_zx = 1/2, Omega_inf = (0, 1/2, 0), U_inf(r) = z e_x.
Mat3 unit_shear() {
  Mat3 e = Mat3::Zero();
  e(kFlow, kGradient) = e(kGradient, kFlow) = 0.5;
  return e;
}
const Vec3 kShearVorticity(0.0, 0.5, 0.0);

double double_dot(const Mat3& a, const Mat3& b) {
  return (a.array() * b.array()).sum();
}

void expect_entries_near(const Entries& actual, const Entries& expected, double tol,
                         const char* name) {
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_NEAR(actual[k], expected[k], tol) << name << " entry " << k;
}

void expect_same_matrix(const Mat12& a, const Mat12& b, double rel_tol) {
  EXPECT_LE((a - b).norm(), rel_tol * b.norm()) << "a =\n" << a << "\nb =\n" << b;
}

// The singular factors of M4 at reduced gap s.
double c1_at(double s) {
  return 1.0 / (s + kDelta);
}
double c_log_at(double s) {
  return std::log(1.0 / (s + kDelta));
}

// --- 1. Coefficients against the LF-DEM test values (lfdem notes 1.5) -------------------------

// J&O values in 6 pi eta units, before the gap factor; entries 11, 12, 21, 22.
struct Table {
  Entries XA, YA, YB, YC, XG, YG, YH, XM, YM;
};

void expect_table(const LubricationCoefficients& c, const Table& t) {
  const double c1 = c1_at(kGap);
  const double cl = c_log_at(kGap);
  auto times = [](Entries e, double f) {
    for (double& x : e) x *= f;
    return e;
  };
  // The table has 10 decimals.
  expect_entries_near(c.XA, times(t.XA, c1), 1e-9 * c1, "XA");
  expect_entries_near(c.YA, times(t.YA, cl), 1e-9 * cl, "YA");
  expect_entries_near(c.YB, times(t.YB, cl), 1e-9 * cl, "YB");
  expect_entries_near(c.YC, times(t.YC, cl), 1e-9 * cl, "YC");
  expect_entries_near(c.XG, times(t.XG, c1), 1e-9 * c1, "XG");
  expect_entries_near(c.YG, times(t.YG, cl), 1e-9 * cl, "YG");
  expect_entries_near(c.YH, times(t.YH, cl), 1e-9 * cl, "YH");
  expect_entries_near(c.XM, times(t.XM, c1), 1e-9 * c1, "XM");
  expect_entries_near(c.YM, times(t.YM, cl), 1e-9 * cl, "YM");
}

TEST(LubricationCoefficients, EqualSpheresMatchTheTable) {
  const Table t{{0.25, -0.25, -0.25, 0.25},
                {1.0 / 6, -1.0 / 6, -1.0 / 6, 1.0 / 6},
                {-1.0 / 6, 1.0 / 6, -1.0 / 6, 1.0 / 6},
                {4.0 / 15, 1.0 / 15, 1.0 / 15, 4.0 / 15},
                {0.25, -0.25, 0.25, -0.25},
                {1.0 / 12, -1.0 / 12, 1.0 / 12, -1.0 / 12},
                {1.0 / 30, 2.0 / 15, 2.0 / 15, 1.0 / 30},
                {1.0 / 6, 1.0 / 6, 1.0 / 6, 1.0 / 6},
                {2.0 / 15, 1.0 / 30, 1.0 / 30, 2.0 / 15}};
  expect_table(lubrication_coefficients(1.0, 1.0, kGap, kDelta), t);
}

TEST(LubricationCoefficients, UnequalSpheresMatchTheTable) {
  const Table t{{0.2835648148, -0.2835648148, -0.2835648148, 0.2835648148},
                {0.1976851852, -0.1976851852, -0.1976851852, 0.1976851852},
                {-0.1750000000, 0.1750000000, -0.2994444444, 0.2994444444},
                {0.3111111111, 0.1088888889, 0.1088888889, 0.6097777778},
                {0.2835648148, -0.2835648148, 0.3969907407, -0.3969907407},
                {0.1101851852, -0.1101851852, 0.1270370370, -0.1270370370},
                {0.0194444444, 0.2450000000, 0.1905555556, 0.1143333333},
                {0.1890432099, 0.2646604938, 0.2646604938, 0.3705246914},
                {0.2009259259, 0.0635185185, 0.0635185185, 0.2413703704}};
  expect_table(lubrication_coefficients(1.0, 1.4, kGap, kDelta), t);
}

// Relabelling the pair (i <-> j, lambda -> 1/lambda) must describe the same physics. Entry ab of
// (a_j, a_i) is entry (3-a)(3-b) of (a_i, a_j); the n-odd functions (Y^B, X^G, Y^G) change sign
// because n is reversed (J&O 1984; lfdem notes 1.3).
TEST(LubricationCoefficients, SwappingThePairRelabelsTheEntries) {
  for (const Radii& r : kRadii) {
    SCOPED_TRACE(describe(r));
    const auto c = lubrication_coefficients(r.i, r.j, kGap, kDelta);
    const auto d = lubrication_coefficients(r.j, r.i, kGap, kDelta);
    auto relabelled = [](const Entries& e, double sign) {
      return Entries{sign * e[3], sign * e[2], sign * e[1], sign * e[0]};
    };
    const double tol = 1e-12 * c1_at(kGap);
    expect_entries_near(d.XA, relabelled(c.XA, 1.0), tol, "XA");
    expect_entries_near(d.YA, relabelled(c.YA, 1.0), tol, "YA");
    expect_entries_near(d.YB, relabelled(c.YB, -1.0), tol, "YB");
    expect_entries_near(d.YC, relabelled(c.YC, 1.0), tol, "YC");
    expect_entries_near(d.XG, relabelled(c.XG, -1.0), tol, "XG");
    expect_entries_near(d.YG, relabelled(c.YG, -1.0), tol, "YG");
    expect_entries_near(d.YH, relabelled(c.YH, 1.0), tol, "YH");
    expect_entries_near(d.XM, relabelled(c.XM, 1.0), tol, "XM");
    expect_entries_near(d.YM, relabelled(c.YM, 1.0), tol, "YM");
  }
}

TEST(LubricationCoefficients, SwappingThePairGivesTheSameMatrixStrainForceAndStresslet) {
  std::mt19937 rng(11);
  for (const Radii& r : kRadii) {
    SCOPED_TRACE(describe(r));
    const auto c = lubrication_coefficients(r.i, r.j, kGap, kDelta);
    const auto d = lubrication_coefficients(r.j, r.i, kGap, kDelta);
    const Vec3 n = random_unit(rng);
    const Mat12 p = swap_particles();
    expect_same_matrix(full_matrix(pair_resistance(d, -n)),
                       p * full_matrix(pair_resistance(c, n)) * p, 1e-13);

    const Mat3 e = random_traceless_symmetric(rng);
    const StrainCoupling fe = strain_coupling(c, n, e);
    const StrainCoupling fe_swapped = strain_coupling(d, -n, e);
    EXPECT_LE((fe_swapped.on_i - fe.on_j).norm(), 1e-13 * fe.on_j.norm());
    EXPECT_LE((fe_swapped.on_j - fe.on_i).norm(), 1e-13 * fe.on_i.norm());

    const Vec6 vi = random_motion(rng);
    const Vec6 vj = random_motion(rng);
    const Mat3 s = pair_stresslet(c, n, vi, vj, e);
    EXPECT_LE((pair_stresslet(d, -n, vj, vi, e) - s).norm(), 1e-13 * s.norm());
  }
}

// --- 2. Identities of the leading-order set (lfdem notes 1.6) ----------------------------------

TEST(LubricationCoefficients, SatisfyTheRigidRotationAndFixedInStrainIdentities) {
  for (const Radii& r : kRadii) {
    SCOPED_TRACE(describe(r));
    const auto c = lubrication_coefficients(r.i, r.j, kGap, kDelta);
    const double s = r.i + r.j;
    const double tx = 1e-12 * c1_at(kGap) * s * s * s;
    const double ty = 1e-12 * c_log_at(kGap) * s * s * s;
    // Rigid rotation: no force or torque.
    EXPECT_NEAR(c.YB[0] + c.YB[2], -s * c.YA[0], ty);
    EXPECT_NEAR(c.YC[0] + c.YC[1], -s * c.YB[0], ty);
    EXPECT_NEAR(c.YC[1] + c.YC[3], -s * c.YB[2], ty);
    // Held fixed in a pure strain: no force, torque or stresslet.
    EXPECT_NEAR(c.XG[0] + c.XG[2], s * c.XA[0], tx);
    EXPECT_NEAR(c.XG[1] + c.XG[3], -s * c.XA[0], tx);
    EXPECT_NEAR(c.YG[0] + c.YG[2], s * c.YA[0] / 2, ty);
    EXPECT_NEAR(c.YG[1] + c.YG[3], -s * c.YA[0] / 2, ty);
    EXPECT_NEAR(c.YH[0] + c.YH[2], -s * c.YB[0] / 2, ty);
    EXPECT_NEAR(c.YH[1] + c.YH[3], -s * c.YB[2] / 2, ty);
    EXPECT_NEAR(1.5 * (c.XM[0] + c.XM[1]), s * c.XG[0], tx);
    EXPECT_NEAR(1.5 * (c.XM[2] + c.XM[3]), s * c.XG[2], tx);
    EXPECT_NEAR(c.YM[0] + c.YM[1], s * c.YG[0], ty);
    EXPECT_NEAR(c.YM[2] + c.YM[3], s * c.YG[2], ty);
    // Row sums of Y^H: a rigidly rotating pair has no stresslet.
    EXPECT_NEAR(c.YH[0] + c.YH[1], s * c.YG[0], ty);
    EXPECT_NEAR(c.YH[2] + c.YH[3], s * c.YG[2], ty);
  }
}

// The matrix consequences. The coefficients are the leading terms as s -> 0, so the rigid-body
// identities hold exactly for centres a_i + a_j apart; at the true distance a_i + a_j + h the
// residual is O(h) times a singular coefficient, i.e. regular, and outside the model (M4).
struct PairMotionCase {
  Radii r;
  Vec3 n;
  Vec3 r_i;  // centre of i; r_j = r_i + (a_i + a_j) n
  Vec3 r_j;
};

std::vector<PairMotionCase> motion_cases(std::mt19937& rng) {
  std::vector<PairMotionCase> cases;
  std::normal_distribution<double> g;
  for (const Radii& r : kRadii) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 n = random_unit(rng);
      const Vec3 r_i(g(rng), g(rng), g(rng));
      cases.push_back({r, n, r_i, r_i + (r.i + r.j) * n});
    }
  }
  return cases;
}

// Hydrodynamic force and torque on (i, j): -R_FU u + R_FE : E (M3).
Vec12 hydrodynamic_load(const LubricationCoefficients& c, const Vec3& n, const Vec12& u,
                        const Mat3& e) {
  const StrainCoupling fe = strain_coupling(c, n, e);
  return -full_matrix(pair_resistance(c, n)) * u + stack(fe.on_i, fe.on_j);
}

TEST(PairResistance, RigidBodyMotionOfThePairIsFreeOfForceTorqueAndStresslet) {
  std::mt19937 rng(3);
  for (const auto& k : motion_cases(rng)) {
    SCOPED_TRACE(describe(k.r));
    const auto c = lubrication_coefficients(k.r.i, k.r.j, kGap, kDelta);
    const Mat12 m = full_matrix(pair_resistance(c, k.n));
    const Vec3 translation = random_unit(rng);
    const Vec3 omega = random_unit(rng);
    const Vec3 pivot = 3.0 * random_unit(rng);  // any point, not only the midpoint
    const Vec12 u = stack(motion(translation + omega.cross(k.r_i - pivot), omega),
                          motion(translation + omega.cross(k.r_j - pivot), omega));
    const double scale = m.norm() * u.norm();
    EXPECT_LE((m * u).norm(), 1e-12 * scale);
    // Translation alone and rotation alone, so that neither can hide the other.
    const Vec12 t = stack(motion(translation, Vec3::Zero()), motion(translation, Vec3::Zero()));
    EXPECT_LE((m * t).norm(), 1e-12 * scale);
    const Mat3 s = pair_stresslet(c, k.n, u.head<6>(), u.tail<6>(), Mat3::Zero());
    EXPECT_LE(s.norm(), 1e-12 * scale * (k.r.i + k.r.j));
  }
}

// Spheres held fixed in the lab while the fluid is strained: the non-affine velocities are
// u_k = -U_inf(r_k), omega_k = -Omega_inf. The surfaces do not move, so there is no singular
// force, torque or stresslet (J&O 1984; lfdem notes 1.6).
void expect_held_fixed_is_free(const Mat3& e, const Vec3& vorticity, std::mt19937& rng) {
  for (const auto& k : motion_cases(rng)) {
    SCOPED_TRACE(describe(k.r));
    const auto c = lubrication_coefficients(k.r.i, k.r.j, kGap, kDelta);
    const Vec3 origin = 2.0 * random_unit(rng);  // where U_inf = 0; a Galilean choice
    auto u_inf = [&](const Vec3& x) -> Vec3 {
      return e * (x - origin) + vorticity.cross(x - origin);
    };
    const Vec12 u = stack(motion(-u_inf(k.r_i), -vorticity), motion(-u_inf(k.r_j), -vorticity));
    const Mat12 m = full_matrix(pair_resistance(c, k.n));
    const double scale = m.norm() * u.norm();
    EXPECT_LE(hydrodynamic_load(c, k.n, u, e).norm(), 1e-12 * scale);
    const Mat3 s = pair_stresslet(c, k.n, u.head<6>(), u.tail<6>(), e);
    EXPECT_LE(s.norm(), 1e-12 * scale * (k.r.i + k.r.j));
  }
}

TEST(PairResistance, SpheresHeldFixedInPureStrainFeelNoSingularLoad) {
  std::mt19937 rng(5);
  for (int k = 0; k < 3; ++k)
    expect_held_fixed_is_free(random_traceless_symmetric(rng), Vec3::Zero(), rng);
}

TEST(PairResistance, SpheresHeldFixedInSimpleShearFeelNoSingularLoad) {
  std::mt19937 rng(7);
  expect_held_fixed_is_free(unit_shear(), kShearVorticity, rng);
}

// --- 3. Symmetry and positive definiteness -----------------------------------------------------

TEST(PairResistance, BlocksFollowTheInsertionCodeLayout) {
  const auto c = lubrication_coefficients(1.0, 1.4, kGap, kDelta);
  const Vec3 n = Vec3(1.0, 2.0, -0.5).normalized();
  const PairResistance r = pair_resistance(c, n);
  const Vec3 v(0.3, -1.1, 0.7);
  // F_i <- Omega_j = YB21 [n x], T_i <- U_j = -YB12 [n x] (lfdem notes 2.3).
  EXPECT_LE((r.ij.topRightCorner<3, 3>() * v - c.YB[2] * n.cross(v)).norm(), 1e-12);
  EXPECT_LE((r.ij.bottomLeftCorner<3, 3>() * v + c.YB[1] * n.cross(v)).norm(), 1e-12);
  // T_i <- U_i = -YB11 [n x]: T_i = YB11 (U_i x n).
  EXPECT_LE((r.ii.bottomLeftCorner<3, 3>() * v - c.YB[0] * v.cross(n)).norm(), 1e-12);
  EXPECT_LE((r.jj.topRightCorner<3, 3>() * v - c.YB[3] * n.cross(v)).norm(), 1e-12);
  // F <- U: X^A along n, Y^A across.
  const Vec3 t = n.unitOrthogonal();
  EXPECT_NEAR(n.dot(r.ij.topLeftCorner<3, 3>() * n), c.XA[1], 1e-12);
  EXPECT_NEAR(t.dot(r.jj.topLeftCorner<3, 3>() * t), c.YA[3], 1e-12);
  EXPECT_NEAR(t.dot(r.ii.bottomRightCorner<3, 3>() * t), c.YC[0], 1e-12);
  EXPECT_NEAR(n.dot(r.ii.bottomRightCorner<3, 3>() * n), 0.0, 1e-12);  // no X^C kept
}

TEST(PairResistance, IsSymmetricAndPositiveDefiniteWithStokesDrag) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> gap(-0.01, 0.5);
  for (double lambda : {0.25, 1.0, 4.0}) {
    for (int k = 0; k < 50; ++k) {
      const Radii r{1.0, lambda};
      const double s = gap(rng);
      SCOPED_TRACE(describe(r) + ", s = " + std::to_string(s));
      const auto c = lubrication_coefficients(r.i, r.j, s, kDelta);
      Mat12 m = full_matrix(pair_resistance(c, random_unit(rng)));
      ASSERT_LE((m - m.transpose()).norm(), 1e-14 * m.norm());
      // The lubrication part alone dissipates: positive semi-definite.
      const Eigen::SelfAdjointEigenSolver<Mat12> lub(m);
      EXPECT_GE(lub.eigenvalues().minCoeff(), -1e-12 * m.norm());
      // M3 Stokes drag on the diagonal makes it definite.
      for (int d = 0; d < 3; ++d) {
        m(d, d) += units::translational_drag(r.i);
        m(3 + d, 3 + d) += units::rotational_drag(r.i);
        m(6 + d, 6 + d) += units::translational_drag(r.j);
        m(9 + d, 9 + d) += units::rotational_drag(r.j);
      }
      const Eigen::SelfAdjointEigenSolver<Mat12> total(m);
      EXPECT_GT(total.eigenvalues().minCoeff(), 0.0);
    }
  }
}

// --- 4, 5. Known answers -----------------------------------------------------------------------

// Force on i when i moves with velocity u_i and j with u_j, no rotation.
Vec3 force_on_i(const PairResistance& r, const Vec3& u_i, const Vec3& u_j) {
  return -(r.ii * motion(u_i, Vec3::Zero()) + r.ij * motion(u_j, Vec3::Zero())).head<3>();
}
Vec3 force_on_j(const PairResistance& r, const Vec3& u_i, const Vec3& u_j) {
  return -(r.ij.transpose() * motion(u_i, Vec3::Zero()) + r.jj * motion(u_j, Vec3::Zero()))
              .head<3>();
}

TEST(PairResistance, EqualSpheresSqueezeAsThreePiOverTwoEtaASquaredVOverH) {
  const double h = 1e-2;
  const double v = 0.7;
  const Vec3 n = Vec3(0.2, -0.4, 0.9).normalized();
  for (double a : {1.0, 0.5, 4.0}) {
    const auto c = lubrication_coefficients(a, a, 2.0 * h / (2.0 * a), 1e-8);
    const PairResistance r = pair_resistance(c, n);
    // Approaching at relative speed v: the force pushes them apart.
    const double expected = 1.5 * std::numbers::pi * units::eta0 * a * a * v / h;
    const Vec3 fi = force_on_i(r, 0.5 * v * n, -0.5 * v * n);
    EXPECT_NEAR(fi.dot(n), -expected, 1e-3 * expected) << "a = " << a;
    EXPECT_NEAR((fi - fi.dot(n) * n).norm(), 0.0, 1e-12 * expected);
    EXPECT_NEAR(force_on_j(r, 0.5 * v * n, -0.5 * v * n).dot(n), expected, 1e-3 * expected);
  }
}

TEST(PairResistance, UnequalSpheresSqueezeAsReynolds) {
  const double h = 1e-2;
  const double v = 1.3;
  const Vec3 n = Vec3(-0.3, 0.1, 0.5).normalized();
  for (const Radii& a : kRadii) {
    const auto c = lubrication_coefficients(a.i, a.j, 2.0 * h / (a.i + a.j), 1e-8);
    const double reduced = a.i * a.j / (a.i + a.j);
    const double expected = 6.0 * std::numbers::pi * units::eta0 * reduced * reduced * v / h;
    // Only the relative velocity matters: i at rest, j approaching.
    const Vec3 fi = force_on_i(pair_resistance(c, n), Vec3::Zero(), -v * n);
    EXPECT_NEAR(fi.dot(n), -expected, 1e-3 * expected) << describe(a);
  }
}

TEST(PairResistance, TangentialSlidingFeelsYaTimesLogOverGap) {
  const double s = 0.02;
  const double v = 0.9;
  std::mt19937 rng(17);
  for (const Radii& a : kRadii) {
    SCOPED_TRACE(describe(a));
    const Vec3 n = random_unit(rng);
    const Vec3 t = n.unitOrthogonal();
    const auto c = lubrication_coefficients(a.i, a.j, s, kDelta);
    // J&O Y^A_11 leading term, (4/15) lambda (2 + lambda + 2 lambda^2) / (1 + lambda)^3 in units of
    // 6 pi eta a_i, times log(1/(s + delta)) (M4).
    const double l = a.j / a.i;
    const double ya11 = a.i * (4.0 / 15.0) * l * (2.0 + l + 2.0 * l * l) / std::pow(1.0 + l, 3) *
                        std::log(1.0 / (s + kDelta));
    const PairResistance r = pair_resistance(c, n);
    // j slides past i at relative velocity v t: i is dragged along, j held back.
    const Vec3 fi = force_on_i(r, -0.5 * v * t, 0.5 * v * t);
    EXPECT_NEAR(fi.dot(t), ya11 * v, 1e-12 * ya11);
    EXPECT_NEAR(fi.dot(n), 0.0, 1e-12 * ya11);
    EXPECT_NEAR(force_on_j(r, -0.5 * v * t, 0.5 * v * t).dot(t), -ya11 * v, 1e-12 * ya11);
  }
}

// --- 6. Reciprocity: R_SU = R_FE^T, which fixes the Y^H pairing of the rotation stresslet ------

// For any non-affine velocities u and traceless E: E : S(u, E = 0) = -(R_FE : E) . u. The torque
// from strain uses the column sums YH11 + YH21 (i) and YH12 + YH22 (j), so the stresslet must take
// Omega_i with YH11 (on i) and YH21 (on j). LF-DEM's Y^M, or the transposed Y^H pairing, break
// this for unequal spheres (lfdem notes 3.4).
TEST(PairStresslet, IsReciprocalToTheStrainForceAndTorque) {
  std::mt19937 rng(19);
  for (const Radii& a : kRadii) {
    SCOPED_TRACE(describe(a));
    const auto c = lubrication_coefficients(a.i, a.j, kGap, kDelta);
    for (int k = 0; k < 5; ++k) {
      const Vec3 n = random_unit(rng);
      const Mat3 e = random_traceless_symmetric(rng);
      const Vec6 vi = random_motion(rng);
      const Vec6 vj = random_motion(rng);
      const StrainCoupling fe = strain_coupling(c, n, e);
      const double work_stresslet = double_dot(e, pair_stresslet(c, n, vi, vj, Mat3::Zero()));
      const double work_force = fe.on_i.dot(vi) + fe.on_j.dot(vj);
      const double scale = (fe.on_i.norm() + fe.on_j.norm()) * (vi.norm() + vj.norm());
      EXPECT_NEAR(work_stresslet, -work_force, 1e-12 * scale);
      // Rotations alone, so a wrong Y^H pairing cannot be masked by the translations.
      const Vec6 oi = motion(Vec3::Zero(), vi.tail<3>());
      const Vec6 oj = motion(Vec3::Zero(), vj.tail<3>());
      EXPECT_NEAR(double_dot(e, pair_stresslet(c, n, oi, oj, Mat3::Zero())),
                  -(fe.on_i.dot(oi) + fe.on_j.dot(oj)), 1e-12 * scale);
      EXPECT_NEAR(double_dot(e, pair_stresslet(c, n, oi, Vec6::Zero(), Mat3::Zero())),
                  -fe.on_i.dot(oi), 1e-12 * scale);
    }
  }
}

TEST(PairStresslet, StrainPartIsSymmetricAndDissipative) {
  std::mt19937 rng(23);
  for (const Radii& a : kRadii) {
    SCOPED_TRACE(describe(a));
    const auto c = lubrication_coefficients(a.i, a.j, kGap, kDelta);
    const Vec3 n = random_unit(rng);
    const Mat3 e1 = random_traceless_symmetric(rng);
    const Mat3 e2 = random_traceless_symmetric(rng);
    const Mat3 s1 = pair_stresslet(c, n, Vec6::Zero(), Vec6::Zero(), e1);
    const Mat3 s2 = pair_stresslet(c, n, Vec6::Zero(), Vec6::Zero(), e2);
    EXPECT_NEAR(double_dot(e2, s1), double_dot(e1, s2), 1e-12 * s1.norm() * e2.norm());
    EXPECT_GE(double_dot(e1, s1), 0.0);
    EXPECT_LE((s1 - s1.transpose()).norm(), 1e-14 * s1.norm());
  }
}

// The velocity-free shortcut stress control uses is the full stresslet's xz entry of affinely
// moving spheres under unit shear.
TEST(PairStresslet, UnitShearStressletIsTheStressletAtZeroNonAffineVelocity) {
  std::mt19937 rng(29);
  const Mat3 e = unit_shear_strain();
  for (const Radii& a : kRadii) {
    SCOPED_TRACE(describe(a));
    for (const double gap : {kGap, 0.3}) {
      const auto c = lubrication_coefficients(a.i, a.j, gap, kDelta);
      for (int k = 0; k < 8; ++k) {
        const Vec3 n = random_unit(rng);
        const Mat3 full = pair_stresslet(c, n, Vec6::Zero(), Vec6::Zero(), e);
        EXPECT_NEAR(unit_shear_stresslet_xz(c, n), full(kFlow, kGradient), 1e-13 * full.norm());
      }
    }
  }
}

// --- 7. Regularisation and clamping (M4) -------------------------------------------------------

void expect_same_coefficients(const LubricationCoefficients& a, const LubricationCoefficients& b) {
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(a.XA[k], b.XA[k]);
    EXPECT_DOUBLE_EQ(a.YA[k], b.YA[k]);
    EXPECT_DOUBLE_EQ(a.YB[k], b.YB[k]);
    EXPECT_DOUBLE_EQ(a.YC[k], b.YC[k]);
    EXPECT_DOUBLE_EQ(a.XG[k], b.XG[k]);
    EXPECT_DOUBLE_EQ(a.YG[k], b.YG[k]);
    EXPECT_DOUBLE_EQ(a.YH[k], b.YH[k]);
    EXPECT_DOUBLE_EQ(a.XM[k], b.XM[k]);
    EXPECT_DOUBLE_EQ(a.YM[k], b.YM[k]);
  }
}

// A contact dashpot (contact_coefficient > 0, LF-DEM's 4 k_n t_r) takes the place of 1/delta in
// the X functions in contact only; the Y functions keep log(1/delta), and out of contact nothing
// changes.
TEST(LubricationCoefficients, AContactDashpotReplacesTheXFunctionsInContactOnly) {
  const double dashpot = 40.0;
  for (const Radii& a : kRadii) {
    SCOPED_TRACE(describe(a));
    const auto clamped = lubrication_coefficients(a.i, a.j, -0.01, kDelta);
    const auto damped = lubrication_coefficients(a.i, a.j, -0.01, kDelta, dashpot);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(damped.XA[k], clamped.XA[k] * dashpot * kDelta, 1e-12 * std::abs(clamped.XA[k]));
      EXPECT_NEAR(damped.XG[k], clamped.XG[k] * dashpot * kDelta, 1e-12 * std::abs(clamped.XG[k]));
      EXPECT_NEAR(damped.XM[k], clamped.XM[k] * dashpot * kDelta, 1e-12 * std::abs(clamped.XM[k]));
      EXPECT_DOUBLE_EQ(damped.YA[k], clamped.YA[k]);
      EXPECT_DOUBLE_EQ(damped.YC[k], clamped.YC[k]);
      EXPECT_DOUBLE_EQ(damped.YM[k], clamped.YM[k]);
    }
    expect_same_coefficients(lubrication_coefficients(a.i, a.j, kGap, kDelta, dashpot),
                             lubrication_coefficients(a.i, a.j, kGap, kDelta));
  }
}

TEST(LubricationCoefficients, ContactIsClampedToZeroGap) {
  for (const Radii& a : kRadii) {
    SCOPED_TRACE(describe(a));
    const auto at_contact = lubrication_coefficients(a.i, a.j, 0.0, kDelta);
    expect_same_coefficients(lubrication_coefficients(a.i, a.j, -0.05, kDelta), at_contact);
    // Squeeze resistance 1/delta at contact, log(1/delta) for shear.
    EXPECT_NEAR(at_contact.XA[0],
                a.i * 2.0 * (a.j / a.i) * (a.j / a.i) / std::pow(1.0 + a.j / a.i, 3) / kDelta,
                1e-12 / kDelta);
    EXPECT_GT(at_contact.YA[0], 0.0);
  }
}

TEST(LubricationCoefficients, GapFactorsAreOneOverGapAndClippedLog) {
  const auto unit = lubrication_coefficients(1.0, 1.0, 0.5, 0.5);  // s + delta = 1
  EXPECT_DOUBLE_EQ(unit.XA[0], 0.25);
  EXPECT_EQ(unit.YA[0], 0.0);
  EXPECT_EQ(unit.YM[1], 0.0);
  const auto beyond = lubrication_coefficients(1.0, 1.0, 1.5, 0.5);  // s + delta > 1: no log
  EXPECT_DOUBLE_EQ(beyond.XM[0], (1.0 / 6.0) / 2.0);
  EXPECT_EQ(beyond.YC[0], 0.0);
  const auto near = lubrication_coefficients(1.0, 1.0, 0.1, 1e-3);
  EXPECT_DOUBLE_EQ(near.XA[0], 0.25 / 0.101);
  EXPECT_DOUBLE_EQ(near.YA[0], std::log(1.0 / 0.101) / 6.0);
}

// --- 8. Strain force and stresslet signs -------------------------------------------------------

TEST(StrainCoupling, ExtensionAlongTheLinePullsTheSpheresTogether) {
  const double s = 0.05;
  const auto c = lubrication_coefficients(1.0, 1.0, s, kDelta);
  const Vec3 n(1.0, 0.0, 0.0);
  Mat3 e = Mat3::Zero();  // uniaxial extension along n, n.E.n = 1
  e.diagonal() << 1.0, -0.5, -0.5;
  const StrainCoupling fe = strain_coupling(c, n, e);
  // lfdem notes 3.1: GE_i = nnE / (2 (s + delta)) n, towards j; j is pulled towards i.
  EXPECT_NEAR(fe.on_i.head<3>().dot(n), 0.5 / (s + kDelta), 1e-12);
  EXPECT_NEAR(fe.on_j.head<3>().dot(n), -0.5 / (s + kDelta), 1e-12);
  EXPECT_NEAR(fe.on_i.tail<3>().norm(), 0.0, 1e-12);
  // Affine separation is resisted: the strain force on affinely moving spheres is the squeeze
  // force -R_FU U_inf that the same motion would meet in fluid at rest.
  const Vec12 affine =
      stack(motion(Vec3::Zero(), Vec3::Zero()), motion(2.0 * (e * n), Vec3::Zero()));
  const Vec12 resisted = -full_matrix(pair_resistance(c, n)) * affine;
  EXPECT_LE((stack(fe.on_i, fe.on_j) - resisted).norm(), 1e-12 * resisted.norm());
}

// Equal spheres on the compression axis of simple shear, moving affinely (zero non-affine
// velocity): S = R_SE : E. The pair resists being pushed together, so it adds to the shear
// stress: S_xz = (3/2) nnE sum(XM) n_x n_z + (Y^M terms, which vanish on this axis) = c1 / 4.
TEST(PairStresslet, CompressedEqualPairRaisesTheShearStress) {
  const double s = 0.02;
  const auto c = lubrication_coefficients(1.0, 1.0, s, kDelta);
  const Vec3 n = Vec3(1.0, 0.0, -1.0).normalized();
  const Mat3 e = unit_shear();
  const Mat3 stresslet = pair_stresslet(c, n, Vec6::Zero(), Vec6::Zero(), e);
  EXPECT_GT(stresslet(kFlow, kGradient), 0.0);
  EXPECT_NEAR(stresslet(kFlow, kGradient), 0.25 / (s + kDelta), 1e-12);
  // The general formula of lfdem notes 3.3, summed over i and j.
  const Vec3 en = e * n;
  const double nne = n.dot(en);
  const Mat3 nn = n * n.transpose();
  const double xm = c.XM[0] + c.XM[1] + c.XM[2] + c.XM[3];
  const double ym = c.YM[0] + c.YM[1] + c.YM[2] + c.YM[3];
  const Mat3 expected =
      1.5 * nne * xm * nn + 2.0 * ym * (0.5 * (n * en.transpose() + en * n.transpose()) - nne * nn);
  EXPECT_LE((stresslet - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LE((stresslet - stresslet.transpose()).norm(), 1e-14);
  // Off the symmetry axes the Y^M part contributes; the formula still holds.
  const Vec3 m = Vec3(0.6, 0.3, -0.74).normalized();
  const Vec3 em = e * m;
  const double mme = m.dot(em);
  const Mat3 mm = m * m.transpose();
  const Mat3 expected_m =
      1.5 * mme * xm * mm + 2.0 * ym * (0.5 * (m * em.transpose() + em * m.transpose()) - mme * mm);
  EXPECT_LE((pair_stresslet(c, m, Vec6::Zero(), Vec6::Zero(), e) - expected_m).norm(),
            1e-12 * expected_m.norm());
}

}  // namespace
}  // namespace thicken
