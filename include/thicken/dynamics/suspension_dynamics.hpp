#pragma once
// The overdamped suspension as an ODE system (M3, M8). State y = [unwrapped centres (3N) | strain];
// dy/dt = [U from the force balance | gamma_dot].
//
// One right-hand side: keep the neighbour list valid for y (rebuild if the skin is used up; the
// list is a cache and the result does not depend on when it was built), evaluate the pair terms
// through the shared driver, solve the force balance, write velocities.
//   drag only:        R_FU is diagonal, U = U_inf + F / (6 pi eta0 a): no matrix is built.
//   with lubrication: R_FU is assembled in 6x6 blocks and factorised (dynamics/resistance_solver).
//   rate control:     one solve, R_FU dU = F_C + gamma_dot R_FE : E_hat.
//   stress control:   two solves with one factorisation, dU_E = R^-1 R_FE : E_hat and
//                     dU_C = R^-1 F_C, then gamma_dot = (sigma* - S_C) / S_H (M8).
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/observation.hpp"
#include "thicken/dynamics/resistance_matrix.hpp"
#include "thicken/dynamics/resistance_solver.hpp"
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
                     const NeighbourSettings& neighbours,
                     const ForceBalanceSettings& force_balance = {});
  // The same with the terms given directly (tests use terms of their own).
  SuspensionDynamics(const Configuration& initial, const Control& control,
                     std::vector<std::unique_ptr<InteractionTerm>> terms,
                     const NeighbourSettings& neighbours,
                     const ForceBalanceSettings& force_balance = {});

  std::size_t dimension() const override { return 3 * particles_.size() + 1; }
  void rhs(double t, std::span<const double> y, std::span<double> ydot) override;
  void component_scales(std::span<double> scale) const override;

  std::vector<double> initial_state() const;
  std::size_t strain_index() const { return 3 * particles_.size(); }
  double strain(std::span<const double> y) const { return y[strain_index()]; }
  bool is_stress_controlled() const { return std::holds_alternative<StressControl>(control_); }

  // Stress by part, shear rate, contact count, largest overlap at (t, y).
  Observation observe(double t, std::span<const double> y);
  // The configuration at (t, y), positions wrapped into the box.
  Configuration configuration(double t, std::span<const double> y) const;

  const Particles& particles() const { return particles_; }
  const LeesEdwardsBox& box() const { return box_; }
  std::size_t neighbour_builds() const { return neighbours_.build_count(); }
  std::size_t pair_count() const { return neighbours_.pairs().size(); }
  bool has_resistance_terms() const { return has_resistance_; }
  const ResistanceSolverStatistics* solver_statistics() const {
    return solver_ ? &solver_->statistics() : nullptr;
  }

 private:
  std::span<const Vec3> positions(std::span<const double> y) const;
  // Everything a right-hand side or an observation needs: forces, velocities, rate, stress parts.
  void evaluate(std::span<const double> y, bool want_stress);
  void solve_hydrodynamic();
  double stresslet_xz(const Eigen::VectorXd& velocity, double strain_rate_scale) const;
  Mat3 stresslet_sum(std::size_t term, const Eigen::VectorXd& velocity, const Mat3& e) const;

  Particles particles_;  // radius and species used; positions are in the ODE state
  LeesEdwardsBox box_;
  double time0_;
  double strain0_;
  Control control_;
  std::vector<std::unique_ptr<InteractionTerm>> terms_;
  std::vector<const InteractionTerm*> pair_terms_;
  bool has_resistance_ = false;
  NeighbourList neighbours_;
  std::vector<double> drag_translational_, drag_rotational_;
  std::unique_ptr<ResistanceSolver> solver_;  // only with resistance terms

  // Scratch of one evaluation, reused: no allocation per right-hand side once sized.
  Contributions contributions_;
  ResistanceMatrix resistance_;
  Eigen::VectorXd forcing_contact_, forcing_strain_;    // F_C and R_FE : E_hat (6N)
  Eigen::VectorXd velocity_contact_, velocity_strain_;  // their solutions (non-affine, 6N)
  Eigen::VectorXd velocity_;                            // total non-affine velocity (6N)
  double shear_rate_ = 0.0;
};

}  // namespace thicken
