#pragma once
// What a resistance term (lubrication) says about one pair: its scalar resistance functions and
// normal, and its stresslet's strain part. Its blocks of R_FU (pair_resistance) and its R_FE : E
// forcing (strain_coupling) follow from them and are made where they are assembled: stored,
// they would triple the bytes each pair writes and reads back (docs/performance.md).
#include <cstdint>

#include "thicken/terms/lubrication_functions.hpp"

namespace thicken {

struct PairHydrodynamics {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  Vec3 normal = Vec3::Zero();  // from i to j
  LubricationCoefficients coefficients;
  double unit_strain_stresslet_xz = 0.0;  // (R_SE : E_hat)_xz, the same shear's stresslet
};

// The rate of strain of unit simple shear (M1): E_xz = E_zx = 1/2.
inline Mat3 unit_shear_strain() {
  Mat3 e = Mat3::Zero();
  e(kFlow, kGradient) = e(kGradient, kFlow) = 0.5;
  return e;
}

}  // namespace thicken
