#pragma once
// The critical-load friction model (M6) as small pure rules, shared by the dynamics, its events
// and the tests. A contact is frictionless while its normal force F_n is below F*, and frictional
// (sticking or sliding) above; a frictional contact carries a tangential spring xi_t with
// F_t = k_t xi_t bounded by the Coulomb limit.
#include <cstdint>
#include <string_view>

#include "thicken/core/vector.hpp"
#include "thicken/scene/scene.hpp"

namespace thicken {

enum class FrictionState : std::uint8_t { frictionless, sticking, sliding };

std::string_view friction_state_name(FrictionState s);

class CriticalLoadFriction {
 public:
  // normal_stiffness is the contact spring's k_n (for the default k_t = 0.5 k_n).
  CriticalLoadFriction(const FrictionParams& params, double normal_stiffness);

  const FrictionParams& params() const { return params_; }
  double tangential_stiffness() const { return kt_; }
  double critical_load() const { return params_.critical_load; }

  // Largest tangential force of a frictional contact with normal force fn (M6): mu F_n, or
  // mu (F_n - F*) with CoulombBound::excess_load; never negative.
  double coulomb_limit(double fn) const;
  // d(coulomb_limit)/d(F_n) where the limit is positive.
  double coulomb_slope() const { return params_.mu; }

  // Root functions, of order one (scaled by F*): friction switches on when
  // switch_on_function crosses 0 upwards, off when switch_off_function crosses 0 downwards;
  // the hysteresis band between them stops chattering where F_n hovers at F*.
  double switch_on_function(double fn) const {
    return (fn - params_.critical_load) / params_.critical_load;
  }
  double switch_off_function(double fn) const {
    return (fn - params_.critical_load * (1.0 - params_.hysteresis)) / params_.critical_load;
  }
  // Stick -> slide when k_t |xi| reaches the limit (crossing upwards); slide -> stick when it falls
  // below the limit by the hysteresis band (crossing downwards). The slip threshold sits
  // 1e-12 F* above the limit so that a spring starting at zero with a zero limit (mu (F_n - F*)
  // at F_n = F*) does not start on its root; the force is clamped to the limit regardless.
  double slip_function(double spring_length, double fn) const {
    return (kt_ * spring_length - coulomb_limit(fn)) / params_.critical_load - 1e-12;
  }
  double stick_function(double spring_length, double fn) const {
    return (kt_ * spring_length - coulomb_limit(fn) * (1.0 - params_.hysteresis)) /
           params_.critical_load;
  }

  // The tangential force on i (j gets the opposite) of spring xi, clamped to the Coulomb limit
  // so that it never exceeds it, even between events.
  Vec3 tangential_force(const Vec3& spring, double fn) const;

  // d xi / dt (M5, M6) for a frictional contact, given the relative tangential surface velocity
  // u_t (in the tangent plane), the rate of change of the contact normal n_dot and of the normal
  // force fn_dot. Keeps xi perpendicular to n; while sliding, the outward radial part of u_t is
  // dropped and the radius follows the Coulomb limit.
  Vec3 spring_rate(FrictionState state, const Vec3& spring, const Vec3& n, const Vec3& n_dot,
                   const Vec3& tangential_velocity, double fn, double fn_dot) const;

 private:
  FrictionParams params_;
  double kt_;
};

}  // namespace thicken
