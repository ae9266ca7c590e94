#pragma once
// Frictionless normal contact (M5): F_n = k_n * overlap along the line of centres, for h < 0.
// Repulsive: the force on i points from j to i.
#include "thicken/scene/scene.hpp"
#include "thicken/terms/interaction_term.hpp"

namespace thicken {

// The contact law (M5), the one place it is written: the normal force's magnitude at surface gap
// h, k_n (-h) in contact (h < 0) and 0 out of it. The friction state machine and the contact
// statistics read F_n through it too.
inline double contact_normal_force(double normal_stiffness, double gap) {
  return gap < 0.0 ? -normal_stiffness * gap : 0.0;
}

class ContactSpring final : public InteractionTerm {
 public:
  explicit ContactSpring(const ContactSpringParams& params) : params_(params) {}

  std::string_view name() const override { return "contact_spring"; }
  std::string_view stress_part() const override { return "contact_normal"; }
  bool is_pair_term() const override { return true; }
  double range(double, double) const override { return 0.0; }
  void add_pair_force(const PairGeometry& pair, PairForce& out) const override;

  // Magnitude of the normal force at surface gap h (0 when h >= 0).
  double normal_force(double gap) const {
    return contact_normal_force(params_.normal_stiffness, gap);
  }
  const ContactSpringParams& params() const { return params_; }

 private:
  ContactSpringParams params_;
};

}  // namespace thicken
