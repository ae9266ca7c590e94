#pragma once
// Units of docs/model.md (M1): length a = radius of the small species, force F*,
// time t* = 6 pi eta0 a^2 / F*, stress sigma0 = F* / (6 pi a^2).
#include <numbers>

namespace thicken::units {

// Solvent viscosity in F* t* / a^2: chosen so that a unit sphere has drag coefficient 1.
inline constexpr double eta0 = 1.0 / (6.0 * std::numbers::pi);
// The paper's stress unit sigma0 = F* / (6 pi a^2) in F*/a^2.
inline constexpr double sigma0 = 1.0 / (6.0 * std::numbers::pi);

// Stokes drag coefficients (M3): 6 pi eta0 a for force, 8 pi eta0 a^3 for torque.
inline constexpr double translational_drag(double radius) {
  return 6.0 * std::numbers::pi * eta0 * radius;
}
inline constexpr double rotational_drag(double radius) {
  return 8.0 * std::numbers::pi * eta0 * radius * radius * radius;
}

}  // namespace thicken::units
