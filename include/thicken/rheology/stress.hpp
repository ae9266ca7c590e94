#pragma once
// Rheological readings of a stress tensor (M1, M7). Stresses in sigma0 units, rates in 1/t*.
#include "thicken/core/vector.hpp"

namespace thicken {

// eta_r = sigma_xz / (eta0 gamma_dot). With sigma in sigma0 units and gamma_dot in 1/t*,
// eta0 = sigma0 t*, so eta_r = (sigma_xz / sigma0) / (gamma_dot t*) (M1).
inline double relative_viscosity(const Mat3& stress, double shear_rate) {
  return stress(kFlow, kGradient) / shear_rate;
}
// N1 = sigma_xx - sigma_zz, N2 = sigma_zz - sigma_yy (M7).
inline double first_normal_stress_difference(const Mat3& s) {
  return s(kFlow, kFlow) - s(kGradient, kGradient);
}
inline double second_normal_stress_difference(const Mat3& s) {
  return s(kGradient, kGradient) - s(kVorticity, kVorticity);
}
// Particle pressure -tr(sigma)/3 (M7).
inline double pressure(const Mat3& s) {
  return -s.trace() / 3.0;
}

}  // namespace thicken
