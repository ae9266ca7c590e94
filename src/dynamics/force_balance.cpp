#include "thicken/dynamics/force_balance.hpp"

#include <string>

#include "thicken/core/error.hpp"

namespace thicken {

DiagonalForceBalance::DiagonalForceBalance(std::vector<double> translational,
                                           std::vector<double> rotational)
    : translational_(std::move(translational)), rotational_(std::move(rotational)) {
  for (std::size_t i = 0; i < translational_.size(); ++i)
    if (!(translational_[i] > 0.0) || !(rotational_[i] > 0.0))
      throw Error("particle " + std::to_string(i) +
                  " has no resistance: the force balance (M3) needs terms.stokes_drag");
}

void DiagonalForceBalance::solve_translation(std::span<const Vec3> position,
                                             std::span<const Vec3> force, const LeesEdwardsBox& box,
                                             double shear_rate, std::span<Vec3> velocity) const {
  for (std::size_t i = 0; i < position.size(); ++i)
    velocity[i] = box.affine_velocity(position[i], shear_rate) + force[i] / translational_[i];
}

void DiagonalForceBalance::solve(std::span<const Vec3> position, std::span<const Vec3> force,
                                 std::span<const Vec3> torque, const LeesEdwardsBox& box,
                                 double shear_rate, std::span<Vec3> velocity,
                                 std::span<Vec3> angular_velocity) const {
  solve_translation(position, force, box, shear_rate, velocity);
  const Vec3 vorticity(0.0, 0.5 * shear_rate, 0.0);  // Omega_inf = (gamma_dot / 2) e_y (M1)
  for (std::size_t i = 0; i < position.size(); ++i)
    angular_velocity[i] = vorticity + torque[i] / rotational_[i];
}

}  // namespace thicken
