#pragma once
// Frictionless normal contact (M5): F_n = k_n * overlap along the line of centres, for h < 0.
// Repulsive: the force on i points from j to i.
#include "thicken/scene/scene.hpp"
#include "thicken/terms/interaction_term.hpp"

namespace thicken {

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
    return gap < 0.0 ? -params_.normal_stiffness * gap : 0.0;
  }
  const ContactSpringParams& params() const { return params_; }

 private:
  ContactSpringParams params_;
};

}  // namespace thicken
