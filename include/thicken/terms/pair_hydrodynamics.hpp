#pragma once
// What a resistance term (lubrication) says about one pair: its scalar resistance functions and
// normal, from which its blocks of R_FU follow (pair_resistance, made where they are assembled:
// stored, the three 6x6 blocks would triple the bytes each pair writes and reads back), its
// R_FE : E forcing per unit shear rate, and its stresslet's strain part.
#include <cstdint>

#include "thicken/terms/lubrication_functions.hpp"

namespace thicken {

struct PairHydrodynamics {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  Vec3 normal = Vec3::Zero();  // from i to j
  LubricationCoefficients coefficients;
  StrainCoupling unit_strain;             // R_FE : E_hat for unit simple shear (E_xz = E_zx = 1/2)
  double unit_strain_stresslet_xz = 0.0;  // (R_SE : E_hat)_xz, the same shear's stresslet
};

// The rate of strain of unit simple shear (M1): E_xz = E_zx = 1/2.
inline Mat3 unit_shear_strain() {
  Mat3 e = Mat3::Zero();
  e(kFlow, kGradient) = e(kGradient, kFlow) = 0.5;
  return e;
}

}  // namespace thicken
