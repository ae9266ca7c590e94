#pragma once
// Force and torque balance (M3): R_FU (U - U_inf) = F. With only one-body (drag) resistance R_FU is
// diagonal and the solve is a division per particle: no matrix is built.
#include <span>
#include <vector>

#include "thicken/core/lees_edwards_box.hpp"
#include "thicken/core/vector.hpp"

namespace thicken {

class DiagonalForceBalance {
 public:
  // Resistance per particle: translational (F* t*/a) and rotational (F* t* a), both > 0.
  DiagonalForceBalance(std::vector<double> translational, std::vector<double> rotational);

  // U_i = U_inf(r_i) + F_i / zeta_i and Omega_i = Omega_inf + T_i / zeta_r,i (M3, M1).
  void solve(std::span<const Vec3> position, std::span<const Vec3> force,
             std::span<const Vec3> torque, const LeesEdwardsBox& box, double shear_rate,
             std::span<Vec3> velocity, std::span<Vec3> angular_velocity) const;
  // The translational part only (all the skeleton's ODE needs).
  void solve_translation(std::span<const Vec3> position, std::span<const Vec3> force,
                         const LeesEdwardsBox& box, double shear_rate,
                         std::span<Vec3> velocity) const;

 private:
  std::vector<double> translational_;
  std::vector<double> rotational_;
};

}  // namespace thicken
