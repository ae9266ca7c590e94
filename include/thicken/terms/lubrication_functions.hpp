#pragma once
// Leading-order lubrication between two unequal spheres (model M4): the Jeffrey & Onishi (1984) /
// Jeffrey (1992) resistance functions, keeping the 1/s (X^A, X^G, X^M) and log(1/s) (Y^A, Y^B,
// Y^C, Y^G, Y^H, Y^M) singular terms, regularised as 1/(s + delta) and log(1/(s + delta))
// (log terms 0 where s + delta >= 1).
//
// Pure functions, no state. Units (M1): 6 pi eta0 = 1, so a resistance is in F* t* / a (force on
// velocity), F* t* (torque on velocity), F* t* a (torque on angular velocity); a stresslet in F* a.
// Conventions: the pair is (i, j), lambda = a_j / a_i, n the unit vector from i to j; entries are
// ordered 11, 12, 21, 22 (sphere 1 = i, sphere 2 = j).
#include <array>

#include <Eigen/Core>

#include "thicken/core/vector.hpp"

namespace thicken {

using Vec6 = Eigen::Matrix<double, 6, 1>;  // (U, Omega) or (F, T) of one particle
using Mat6 = Eigen::Matrix<double, 6, 6>;

// The dimensional resistance coefficients of one pair at one gap, regularisation included.
struct LubricationCoefficients {
  using Entries = std::array<double, 4>;  // 11, 12, 21, 22
  Entries XA{}, YA{}, YB{}, YC{}, XG{}, YG{}, YH{}, XM{}, YM{};
};

// Coefficients for radii a_i, a_j at reduced gap s = 2h/(a_i+a_j), delta > 0. In contact (s < 0)
// the gap is clamped to 0 (M4: resistances continuous through contact), unless
// contact_coefficient > 0, which then takes the place of 1/delta in the X functions (a normal
// dashpot; the Y functions keep log(1/delta)).
LubricationCoefficients lubrication_coefficients(double radius_i, double radius_j,
                                                 double reduced_gap, double delta,
                                                 double contact_coefficient = 0.0);

// The pair's contribution to R_FU (M3) as three 6x6 blocks of the symmetric 12x12 matrix
//   [ ii  ij ]   acting on (U_i - U_inf(r_i), Omega_i - Omega_inf, U_j - U_inf(r_j), Omega_j - ...)
//   [ ij' jj ]   rows (F_i, T_i, F_j, T_j); the hydrodynamic force is minus this times velocities.
struct PairResistance {
  Mat6 ii;
  Mat6 ij;  // rows i, columns j
  Mat6 jj;
};
PairResistance pair_resistance(const LubricationCoefficients& c, const Vec3& n);

// R_FE : E (M3): the force and torque on i and on j from the imposed rate of strain E (symmetric,
// traceless), to be added to the right-hand side of the force balance.
struct StrainCoupling {
  Vec6 on_i;
  Vec6 on_j;
};
StrainCoupling strain_coupling(const LubricationCoefficients& c, const Vec3& n, const Mat3& E);

// The pair's stresslet S_i + S_j = -R_SU (U - U_inf) + R_SE : E (M7), symmetric, in F* a.
// velocity_i/j are the non-affine (U - U_inf, Omega - Omega_inf) of each sphere.
Mat3 pair_stresslet(const LubricationCoefficients& c, const Vec3& n, const Vec6& velocity_i,
                    const Vec6& velocity_j, const Mat3& E);
// The xz entry of its rate-of-strain part under unit simple shear, (R_SE : E_hat)_xz
// (pair_stresslet with both spheres moving affinely at E_hat, M1): stress control needs it at
// every right-hand side, and the closed form spares it a 3x3 product per pair.
double unit_shear_stresslet_xz(const LubricationCoefficients& c, const Vec3& n);

}  // namespace thicken
