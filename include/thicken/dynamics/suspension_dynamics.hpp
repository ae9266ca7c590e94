#pragma once
// The overdamped suspension as an ODE system: y = unwrapped particle centres (3N), and
// dy/dt = U from the force balance (M3) at the configuration y.
//
// One right-hand side: keep the neighbour list valid for y (rebuild if the skin is used up; the
// list is a cache and the result does not depend on when it was built), evaluate the pair terms
// through the shared driver, solve the force balance, write velocities.
#include <memory>
#include <span>
#include <vector>

#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/force_balance.hpp"
#include "thicken/dynamics/observation.hpp"
#include "thicken/integrate/ode_system.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/scene/configuration.hpp"
#include "thicken/scene/scene.hpp"
#include "thicken/terms/interaction_term.hpp"

namespace thicken {

class SuspensionDynamics final : public OdeSystem {
 public:
  // The configuration fixes N, radii, species, the box and the initial time and strain.
  SuspensionDynamics(const Configuration& initial, const Scene& scene,
                     const NeighbourSettings& neighbours);

  std::size_t dimension() const override { return 3 * particles_.size(); }
  void rhs(double t, std::span<const double> y, std::span<double> ydot) override;
  void component_scales(std::span<double> scale) const override;

  std::vector<double> initial_state() const;
  double strain_at(double t) const;      // rate control: gamma_0 + gamma_dot (t - t_0)
  double shear_rate_at(double t) const;  // 1/t*
  double time_for_strain(double strain) const;

  // Stress by part, contact count, largest overlap at (t, y).
  Observation observe(double t, std::span<const double> y);
  // The configuration at (t, y), positions wrapped into the box.
  Configuration configuration(double t, std::span<const double> y) const;

  const Particles& particles() const { return particles_; }
  const LeesEdwardsBox& box() const { return box_; }
  std::size_t neighbour_builds() const { return neighbours_.build_count(); }
  std::size_t pair_count() const { return neighbours_.pairs().size(); }

 private:
  std::span<const Vec3> positions(std::span<const double> y) const;
  void evaluate(double t, std::span<const double> y, bool want_virial);

  Particles particles_;  // radius and species used; positions are in the ODE state
  LeesEdwardsBox box_;
  double time0_;
  double strain0_;
  double shear_rate_;
  std::vector<std::unique_ptr<InteractionTerm>> terms_;
  std::vector<const InteractionTerm*> pair_terms_;
  NeighbourList neighbours_;
  DiagonalForceBalance balance_;
  Contributions contributions_;  // scratch, reused: no allocation per right-hand side
  std::vector<Vec3> velocity_;
};

}  // namespace thicken
