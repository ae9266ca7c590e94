#include "thicken/terms/lubrication_functions.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>  // cross products

namespace thicken {
namespace {

// Leading singular coefficients of the Jeffrey & Onishi (1984) resistance functions (M4), as
// functions of lambda = a_j / a_i; J&O normalisation (6 pi eta a, 4 pi eta a^2, 8 pi eta a^3, ...).
double g1_xa(double l) {
  return 2.0 * l * l / std::pow(1.0 + l, 3);
}
double g2_ya(double l) {
  return (4.0 / 15.0) * l * (2.0 + l + 2.0 * l * l) / std::pow(1.0 + l, 3);
}
double g2_yb(double l) {
  return -(1.0 / 5.0) * l * (4.0 + l) / std::pow(1.0 + l, 2);
}
double g2_yc(double l) {
  return (2.0 / 5.0) * l / (1.0 + l);
}
double g4_yc(double l) {
  return (4.0 / 5.0) * l * l / std::pow(1.0 + l, 4);
}
double g1_xg(double l) {
  return 3.0 * l * l / std::pow(1.0 + l, 3);
}
double g2_yg(double l) {
  return (1.0 / 10.0) * l * (4.0 - l + 7.0 * l * l) / std::pow(1.0 + l, 3);
}
double g2_yh(double l) {
  return (1.0 / 10.0) * l * (2.0 - l) / std::pow(1.0 + l, 2);
}
double g5_yh(double l) {
  return (1.0 / 20.0) * l * l * (1.0 + 7.0 * l) / std::pow(1.0 + l, 2);
}
double g1_xm(double l) {
  return (6.0 / 5.0) * l * l / std::pow(1.0 + l, 3);
}
double g4_xm(double l) {
  return (6.0 / 5.0) * l * l * l / std::pow(1.0 + l, 3);
}
double g2_ym(double l) {
  return (6.0 / 25.0) * l * (1.0 - l + 4.0 * l * l) / std::pow(1.0 + l, 3);
}
double g5_ym(double l) {
  return (3.0 / 50.0) * l * l * (7.0 - 10.0 * l + 7.0 * l * l) / std::pow(1.0 + l, 3);
}

void scale(LubricationCoefficients::Entries& e, double factor) {
  for (double& x : e) x *= factor;
}

// [n x]: the matrix with [n x] v = n x v.
Mat3 cross_matrix(const Vec3& n) {
  Mat3 m;
  m << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
  return m;
}

Mat3 outer_sym(const Vec3& a, const Vec3& b) {
  return 0.5 * (a * b.transpose() + b * a.transpose());
}

// Entry indices of LubricationCoefficients::Entries.
constexpr std::size_t k11 = 0;
constexpr std::size_t k12 = 1;
constexpr std::size_t k21 = 2;
constexpr std::size_t k22 = 3;

// The gap-independent prefactors of the coefficients for radii (a_i, a_j).
LubricationCoefficients prefactors(double radius_i, double radius_j) {
  // Dimensional prefactors in 6 pi eta0 = 1 units (M1): 6 pi eta a -> a, 4 pi eta a^2 ->
  // (2/3) a^2, 8 pi eta a^3 -> (4/3) a^3, (20/3) pi eta a^3 -> (10/9) a^3. The 12 and 21 entries
  // are scaled by the mean radius (a_i + a_j)/2 (J&O 1984; LF-DEM Lubrication.cpp 165-294).
  const double ai = radius_i;
  const double aj = radius_j;
  const double l = aj / ai;
  const double li = 1.0 / l;
  const double p = 1.0 + l;
  const double sum = ai + aj;
  const double sum2 = sum * sum;
  const double sum3 = sum2 * sum;

  LubricationCoefficients c;
  c.XA = {ai * g1_xa(l), (sum / 2.0) * (-2.0 / p) * g1_xa(l), (sum / 2.0) * (-2.0 / p) * g1_xa(l),
          aj * g1_xa(li)};
  c.YA = {ai * g2_ya(l), (sum / 2.0) * (-2.0 / p) * g2_ya(l), (sum / 2.0) * (-2.0 / p) * g2_ya(l),
          aj * g2_ya(li)};
  c.YB = {(2.0 / 3.0) * ai * ai * g2_yb(l), (sum2 / 6.0) * (-4.0 / (p * p)) * g2_yb(l),
          (sum2 / 6.0) * (4.0 * l * l / (p * p)) * g2_yb(li), -(2.0 / 3.0) * aj * aj * g2_yb(li)};
  c.YC = {(4.0 / 3.0) * ai * ai * ai * g2_yc(l), (sum3 / 6.0) * g4_yc(l), (sum3 / 6.0) * g4_yc(l),
          (4.0 / 3.0) * aj * aj * aj * g2_yc(li)};
  c.XG = {(2.0 / 3.0) * ai * ai * g1_xg(l), (sum2 / 6.0) * (-4.0 / (p * p)) * g1_xg(l),
          (sum2 / 6.0) * (4.0 * l * l / (p * p)) * g1_xg(li), -(2.0 / 3.0) * aj * aj * g1_xg(li)};
  c.YG = {(2.0 / 3.0) * ai * ai * g2_yg(l), (sum2 / 6.0) * (-4.0 / (p * p)) * g2_yg(l),
          (sum2 / 6.0) * (4.0 * l * l / (p * p)) * g2_yg(li), -(2.0 / 3.0) * aj * aj * g2_yg(li)};
  c.YH = {(4.0 / 3.0) * ai * ai * ai * g2_yh(l), (sum3 / 6.0) * (8.0 / (p * p * p)) * g5_yh(l),
          (sum3 / 6.0) * (8.0 * l * l * l / (p * p * p)) * g5_yh(li),
          (4.0 / 3.0) * aj * aj * aj * g2_yh(li)};
  c.XM = {(10.0 / 9.0) * ai * ai * ai * g1_xm(l),
          (5.0 / 36.0) * sum3 * (8.0 / (p * p * p)) * g4_xm(l),
          (5.0 / 36.0) * sum3 * (8.0 / (p * p * p)) * g4_xm(l),
          (10.0 / 9.0) * aj * aj * aj * g1_xm(li)};
  c.YM = {(10.0 / 9.0) * ai * ai * ai * g2_ym(l),
          (5.0 / 36.0) * sum3 * (8.0 / (p * p * p)) * g5_ym(l),
          (5.0 / 36.0) * sum3 * (8.0 / (p * p * p)) * g5_ym(l),
          (10.0 / 9.0) * aj * aj * aj * g2_ym(li)};

  return c;
}

}  // namespace

LubricationCoefficients lubrication_coefficients(double radius_i, double radius_j,
                                                 double reduced_gap, double delta,
                                                 double contact_coefficient) {
  // A suspension has a few distinct radius pairs: their prefactors (a dozen pow calls) are
  // computed once per thread and reused, keyed by the exact radii.
  struct Cached {
    double radius_i, radius_j;
    LubricationCoefficients c;
  };
  thread_local std::vector<Cached> cache;
  const Cached* hit = nullptr;
  for (const Cached& e : cache)
    if (e.radius_i == radius_i && e.radius_j == radius_j) hit = &e;
  if (!hit) {
    if (cache.size() >= 16) cache.clear();  // a polydisperse scene: keep the cache small
    cache.push_back({radius_i, radius_j, prefactors(radius_i, radius_j)});
    hit = &cache.back();
  }
  LubricationCoefficients c = hit->c;
  // M4: s < 0 is clamped to 0, so the resistance through contact is that of s = 0 (1/delta).
  const double gap = std::max(reduced_gap, 0.0) + delta;
  const double c1 =
      reduced_gap < 0.0 && contact_coefficient > 0.0 ? contact_coefficient : 1.0 / gap;
  const double c_log = gap < 1.0 ? std::log(1.0 / gap) : 0.0;
  // M4 regularisation: X functions ~ 1/(s + delta), Y functions ~ log(1/(s + delta)).
  for (auto* e : {&c.XA, &c.XG, &c.XM}) scale(*e, c1);
  for (auto* e : {&c.YA, &c.YB, &c.YC, &c.YG, &c.YH, &c.YM}) scale(*e, c_log);
  return c;
}

PairResistance pair_resistance(const LubricationCoefficients& c, const Vec3& n) {
  const Mat3 nn = n * n.transpose();
  const Mat3 q = Mat3::Identity() - nn;
  const Mat3 nx = cross_matrix(n);

  // Block layout of LF-DEM's matrix insertion (StokesSolver.cpp 154-231), which is symmetric:
  // (F_a <- U_b) = XA_ab P + YA_ab Q, (F_a <- Omega_b) = YB_ba [n x], (T_a <- U_b) = -YB_ab [n x],
  // (T_a <- Omega_b) = YC_ab Q. [n x] is antisymmetric, so (T_a <- U_b) = (F_b <- Omega_a)^T.
  auto block = [&](std::size_t ab, std::size_t ba) {
    Mat6 m;
    m.topLeftCorner<3, 3>() = c.XA[ab] * nn + c.YA[ab] * q;
    m.topRightCorner<3, 3>() = c.YB[ba] * nx;
    m.bottomLeftCorner<3, 3>() = -c.YB[ab] * nx;
    m.bottomRightCorner<3, 3>() = c.YC[ab] * q;
    return m;
  };
  return PairResistance{block(k11, k11), block(k12, k21), block(k22, k22)};
}

StrainCoupling strain_coupling(const LubricationCoefficients& c, const Vec3& n, const Mat3& E) {
  const Vec3 en = E * n;
  const double nne = n.dot(en);
  const Vec3 n_cross_en = n.cross(en);

  // J&O's Gtilde:E and Htilde:E with Gtilde^{ab}_{ijk} = G^{ba}_{jki}: the force and torque on a
  // take the column sums (11 + 21 for i, 12 + 22 for j) (LF-DEM Lubrication.cpp 332-403).
  auto on = [&](std::size_t a1, std::size_t a2) {
    const double xg = c.XG[a1] + c.XG[a2];
    const double yg = c.YG[a1] + c.YG[a2];
    const double yh = c.YH[a1] + c.YH[a2];
    Vec6 ft;
    ft.head<3>() = (xg - 2.0 * yg) * nne * n + 2.0 * yg * en;
    ft.tail<3>() = 2.0 * yh * n_cross_en;
    return ft;
  };
  return StrainCoupling{on(k11, k21), on(k12, k22)};
}

Mat3 pair_stresslet(const LubricationCoefficients& c, const Vec3& n, const Vec6& velocity_i,
                    const Vec6& velocity_j, const Mat3& E) {
  const Mat3 nn = n * n.transpose();
  const Vec3 en = E * n;
  const double nne = n.dot(en);
  const Vec3 u[2] = {velocity_i.head<3>(), velocity_j.head<3>()};
  const Vec3 o[2] = {velocity_i.tail<3>(), velocity_j.tail<3>()};
  auto t = [&](const Vec3& v) -> Mat3 { return outer_sym(n, v) - n.dot(v) * nn; };
  auto w = [&](const Vec3& om) -> Mat3 { return outer_sym(n, om.cross(n)); };

  // S_a = -R_SU (U - U_inf) + R_SE : E (M7), tangential model, no trace removal (as LF-DEM,
  // Lubrication.cpp 587-650). The rotation term uses J&O's Y^H with S_a <- Omega_b through YH_ab
  // (LF-DEM uses Y^M there): this makes R_SU = R_FE^T, i.e. reciprocal to the torque of
  // strain_coupling, which uses the column sums YH_11 + YH_21 and YH_12 + YH_22.
  Mat3 s = Mat3::Zero();
  const std::size_t row[2][2] = {{k11, k12}, {k21, k22}};
  for (std::size_t a = 0; a < 2; ++a) {
    for (std::size_t b = 0; b < 2; ++b) {
      const std::size_t ab = row[a][b];
      s -= c.XG[ab] * n.dot(u[b]) * nn;
      s -= 2.0 * c.YG[ab] * t(u[b]);
      s -= 2.0 * c.YH[ab] * w(o[b]);
      s += 1.5 * nne * c.XM[ab] * nn;
      s += 2.0 * c.YM[ab] * (outer_sym(n, en) - nne * nn);
    }
  }
  return s;
}

double unit_shear_stresslet_xz(const LubricationCoefficients& c, const Vec3& n) {
  // With E = E_hat (E_xz = E_zx = 1/2): E n = (n_z, 0, n_x) / 2, n.E.n = n_x n_z, and the xz
  // entry of outer_sym(n, E n) is (n_x^2 + n_z^2) / 4. R_SE : E_hat in full is 1.5 (n.E.n) XM nn +
  // 2 YM (outer_sym(n, E n) - (n.E.n) nn), summed over the four coefficient pairs.
  double xm = 0.0, ym = 0.0;
  for (std::size_t ab : {k11, k12, k21, k22}) {
    xm += c.XM[ab];
    ym += c.YM[ab];
  }
  const double nx = n[kFlow], nz = n[kGradient];
  const double nne = nx * nz;
  return 1.5 * xm * nne * nne + 2.0 * ym * (0.25 * (nx * nx + nz * nz) - nne * nne);
}

}  // namespace thicken
