#pragma once
// Cubic periodic box [0, L)^3 with Lees-Edwards boundaries (model M2).
//
// The image of a particle across the +z face is shifted by +gamma L in x (mod L), where gamma is
// the accumulated strain, and moves with +gamma_dot L in x. The affine flow is
// U_inf(r) = gamma_dot (z - L/2) e_x (eq. M1), zero in the mid-plane of the box.
//
// Positions in the ODE state are unwrapped (continuous in time); wrap() maps them into the box.
// Because U_inf is evaluated at the unwrapped z, an unwrapped trajectory is always an image of the
// wrapped one, whatever the history.
#include "thicken/core/vector.hpp"

namespace thicken {

class LeesEdwardsBox {
 public:
  explicit LeesEdwardsBox(double edge = 1.0);

  double edge() const { return edge_; }
  double volume() const { return edge_ * edge_ * edge_; }

  // x offset of the image across the +z face at strain gamma, in [0, L).
  double shift(double strain) const;

  // The image of r inside [0, L)^3.
  Vec3 wrap(const Vec3& r, double strain) const;

  // Separation r_j - r_i of the nearest images (minimum image with the Lees-Edwards shift).
  // Exact when |result| < L/2 in each direction, which the neighbour list guarantees.
  Vec3 separation(const Vec3& ri, const Vec3& rj, double strain) const;

  // Affine velocity U_inf at (unwrapped) position r for shear rate gamma_dot.
  Vec3 affine_velocity(const Vec3& r, double shear_rate) const {
    return Vec3(shear_rate * (r.z() - 0.5 * edge_), 0.0, 0.0);
  }

 private:
  double edge_;
};

}  // namespace thicken
