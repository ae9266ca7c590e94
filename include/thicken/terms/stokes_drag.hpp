#pragma once
// Stokes drag (M3): 6 pi eta0 a on translation, 8 pi eta0 a^3 on rotation, relative to the
// affine flow. A one-body resistance, no pair force.
#include "thicken/terms/interaction_term.hpp"

namespace thicken {

class StokesDrag final : public InteractionTerm {
 public:
  std::string_view name() const override { return "stokes_drag"; }
  bool has_diagonal_resistance() const override { return true; }
  void add_diagonal_resistance(std::span<const double> radius, std::span<double> translational,
                               std::span<double> rotational) const override;
};

}  // namespace thicken
