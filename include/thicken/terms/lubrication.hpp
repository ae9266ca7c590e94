#pragma once
// Pairwise lubrication (M4) as an interaction term: resistance blocks, strain forcing and
// stresslets from the pure functions of terms/lubrication_functions.
#include "thicken/scene/scene.hpp"
#include "thicken/terms/interaction_term.hpp"

namespace thicken {

class Lubrication final : public InteractionTerm {
 public:
  explicit Lubrication(const LubricationParams& params) : params_(params) {}

  std::string_view name() const override { return "lubrication"; }
  std::string_view stress_part() const override { return "hydrodynamic"; }
  bool is_pair_term() const override { return true; }
  // Acts for reduced gaps s < s_max, i.e. h < s_max (a_i + a_j) / 2 (M4).
  double range(double radius_i, double radius_j) const override {
    return 0.5 * params_.max_gap * (radius_i + radius_j);
  }
  bool has_pair_resistance() const override { return true; }
  void pair_hydrodynamics(const PairGeometry& pair, PairHydrodynamics& out) const override;
  Mat3 pair_stresslet(const PairHydrodynamics& pair, const Vec6& velocity_i, const Vec6& velocity_j,
                      const Mat3& strain_rate) const override;
  const LubricationParams& params() const { return params_; }

 private:
  LubricationParams params_;
};

}  // namespace thicken
