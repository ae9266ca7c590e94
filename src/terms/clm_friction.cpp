#include "thicken/terms/clm_friction.hpp"

#include <algorithm>
#include <cmath>

namespace thicken {

std::string_view friction_state_name(FrictionState s) {
  switch (s) {
    case FrictionState::frictionless:
      return "frictionless";
    case FrictionState::sticking:
      return "sticking";
    case FrictionState::sliding:
      return "sliding";
  }
  return "unknown";
}

CriticalLoadFriction::CriticalLoadFriction(const FrictionParams& params, double normal_stiffness)
    : params_(params),
      kt_(params.tangential_stiffness > 0.0 ? params.tangential_stiffness
                                            : 0.5 * normal_stiffness) {}

double CriticalLoadFriction::coulomb_limit(double fn) const {
  const double load = params_.bound == CoulombBound::normal_load ? fn : fn - params_.critical_load;
  return std::max(0.0, params_.mu * load);
}

Vec3 CriticalLoadFriction::tangential_force(const Vec3& spring, double fn) const {
  const double limit = coulomb_limit(fn);
  const double force = kt_ * spring.norm();
  if (force <= limit || force == 0.0) return kt_ * spring;
  return (limit / force) * kt_ * spring;
}

Vec3 CriticalLoadFriction::spring_rate(FrictionState state, const Vec3& spring, const Vec3& n,
                                       const Vec3& n_dot, const Vec3& tangential_velocity,
                                       double fn, double fn_dot) const {
  if (state == FrictionState::frictionless) return Vec3::Zero();
  // d(xi . n)/dt = 0 keeps the spring in the tangent plane as the contact rotates.
  Vec3 rate = tangential_velocity - spring.dot(n_dot) * n;
  if (state == FrictionState::sliding) {
    const double length = spring.norm();
    if (length > 0.0) {
      const Vec3 radial = spring / length;
      // The Coulomb circle's radius changes at mu fn_dot / k_t (where the limit is positive).
      const double radius_rate = coulomb_limit(fn) > 0.0 ? coulomb_slope() * fn_dot / kt_ : 0.0;
      const double outward = radial.dot(tangential_velocity) - radius_rate;
      if (outward > 0.0) rate -= outward * radial;
    }
  }
  return rate;
}

}  // namespace thicken
