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
#include <cmath>
#include <cstdint>

#include "thicken/core/vector.hpp"

namespace thicken {

// The integer nearest to x, halves away from zero, for |x| < 2^62, inline: baseline x86-64 has no
// rounding instruction, and std::round's library call was a quarter of the minimum image's cost.
inline double nearest_integer(double x) {
  return static_cast<double>(static_cast<std::int64_t>(x + std::copysign(0.5, x)));
}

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
  Vec3 separation(const Vec3& ri, const Vec3& rj, double strain) const {
    return images(strain).separation(ri, rj);
  }

  // The minimum-image rule at one strain, for loops over many pairs: the shift and the inverse
  // edge are computed once.
  class Images {
   public:
    Vec3 separation(const Vec3& ri, const Vec3& rj) const {
      Vec3 d = rj - ri;
      const double images = nearest_integer(d.z() * inverse_edge_);
      d.z() -= images * edge_;
      d.x() -= images * shift_;
      d.x() -= edge_ * nearest_integer(d.x() * inverse_edge_);
      d.y() -= edge_ * nearest_integer(d.y() * inverse_edge_);
      return d;
    }

   private:
    friend class LeesEdwardsBox;
    Images(double edge, double shift) : edge_(edge), inverse_edge_(1.0 / edge), shift_(shift) {}
    double edge_, inverse_edge_, shift_;
  };
  Images images(double strain) const { return Images(edge_, shift(strain)); }

  // Affine velocity U_inf at (unwrapped) position r for shear rate gamma_dot.
  Vec3 affine_velocity(const Vec3& r, double shear_rate) const {
    return Vec3(shear_rate * (r.z() - 0.5 * edge_), 0.0, 0.0);
  }

 private:
  double edge_;
};

}  // namespace thicken
