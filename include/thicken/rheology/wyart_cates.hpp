#pragma once
// The Wyart-Cates model (paper Eqs. 1-2) and the paper's extended model (Eqs. 4-5), model M9.
// Pure functions of volume fractions and contact fractions; no fitting here (wyart_cates_fit).
#include <array>

#include "thicken/scene/particles.hpp"

namespace thicken {

// eta_r = (1 - phi / phi_J)^-2 (paper Eq. 1); +infinity at or beyond jamming (phi >= phi_J).
double divergence_viscosity(double phi, double phi_jamming);

// Eq. 1 solved for phi_J: phi_J = phi / (1 - eta_r^-1/2). eta_r must exceed 1; NaN otherwise.
double jamming_fraction_from_viscosity(double phi, double eta_r);

// phi_J = f phi_m + (1 - f) phi_0 (paper Eq. 2), with f the fraction of frictional contacts.
double wyart_cates_jamming_fraction(double f, double phi_0, double phi_m);

// Per contact type 11, 12, 22 (large-large, large-small, small-small), then 13, 23, 33, ... of
// more size classes (particles.hpp contact_type); 0 for types a scene does not have.
using ByContactType = std::array<double, kMostContactTypes>;

// f_poly = sum_ij (kappa_ij / f_ij^inf) f_ij (paper Eq. 5). A type with f_ij^inf = 0 does not
// occur at high stress and contributes nothing (its kappa must be 0).
double polydisperse_fraction(const ByContactType& f, const ByContactType& kappa,
                             const ByContactType& f_infinity);

}  // namespace thicken
