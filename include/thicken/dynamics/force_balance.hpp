#pragma once
// The overdamped force balance (M3, M8): from one evaluation's pair forces and pair resistances,
// the non-affine velocities U - U_inf (6 per particle) and the shear rate.
//   drag only:        R_FU is diagonal, U = U_inf + F / (6 pi eta0 a): no matrix is built.
//   with lubrication: R_FU is assembled in 6x6 blocks and factorised (dynamics/resistance_solver).
//   rate control:     one solve, R_FU dU = F_C + gamma_dot R_FE : E_hat.
//   stress control:   two solves with one factorisation, dU_E = R^-1 R_FE : E_hat and
//                     dU_C = R^-1 F_C, then gamma_dot = (sigma* - S_C) / S_H (M8).
//
// CVODE's Jacobian probes solve it too. A full probe solves as a main evaluation does, to the
// probes' tolerance, and leaves the main solutions alone. A frozen probe keeps the resistance of
// the last main evaluation (the probes' base) and solves only for the change of the contact
// forcing (ForceBalanceSettings::freeze_probe_resistance).
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/dynamics_snapshot.hpp"
#include "thicken/dynamics/resistance_matrix.hpp"
#include "thicken/dynamics/resistance_solver.hpp"
#include "thicken/scene/scene.hpp"

namespace thicken {

// What an evaluation of the right-hand side is for.
enum class Evaluation {
  main,          // the integrator's own: the probes' base
  probe,         // a Jacobian probe, solved in full to the probes' tolerance
  frozen_probe,  // a Jacobian probe with the resistance of the base (forces alone change)
};

class ForceBalance {
 public:
  // The diagonal (Stokes) resistances of each particle must be positive; with_pair_resistance:
  // some term adds pair resistances (lubrication), so R_FU is a matrix.
  ForceBalance(const Control& control, std::vector<double> translational_drag,
               std::vector<double> rotational_drag, bool with_pair_resistance,
               const ForceBalanceSettings& settings);

  bool is_stress_controlled() const { return std::holds_alternative<StressControl>(control_); }
  // A new imposed value of the same mode (a protocol's next stage); the warm starts go.
  void set_control(const Control& control);
  bool has_pair_resistance() const { return solver_ != nullptr; }
  std::span<const double> translational_drag() const { return drag_translational_; }

  // Solves for the forces and resistances in c. contact_virial_xz is the xz part of the
  // rate-independent virial sum (not / V, symmetrised), which stress control balances; volume is
  // the box's.
  void solve(const Contributions& c, double contact_virial_xz, double volume, Evaluation e,
             DynamicsTimeSplit& time);
  const Eigen::VectorXd& velocity() const { return velocity_; }
  double shear_rate() const { return shear_rate_; }

  // A main evaluation is complete at time t: its solve is the probes' base.
  void set_base(double t) {
    base_.valid = has_pair_resistance();
    base_.time = t;
  }
  // A probe at time t can keep the base's resistance.
  bool can_freeze_at(double t) const {
    return freeze_probe_resistance_ && base_.valid && base_.time == t;
  }
  // Forget every warm start and the base (a restored checkpoint starts afresh).
  void forget_history();
  const ResistanceSolverStatistics* solver_statistics() const {
    return solver_ ? &solver_->statistics() : nullptr;
  }

 private:
  void solve_diagonal(const Contributions& c, double contact_virial_xz, double volume);
  void solve_matrix(const Contributions& c, double contact_virial_xz, double volume, bool probing,
                    DynamicsTimeSplit& time);
  void solve_frozen(const Contributions& c, double contact_virial_xz, double volume,
                    DynamicsTimeSplit& time);
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, int slot, bool probing) {
    if (probing)
      solver_->solve_probe(b, x, slot);
    else
      solver_->solve(b, x, slot);
  }
  void load_forcing(const Contributions& c, Eigen::VectorXd& out) const;

  Control control_;
  double target_stress_ = 0.0;  // stress control's sigma* in code units (F*/a^2)
  std::vector<double> drag_translational_, drag_rotational_;
  std::unique_ptr<ResistanceSolver> solver_;  // only with pair resistances
  bool freeze_probe_resistance_ = false;
  double cg_tolerance_ = 1e-8;
  // dU_E is solved to this times cg_tolerance (at most 0.1) when the rate changes little.
  static constexpr double kLooseStrainSolve = 100.0;
  double rate_guess_ = 0.0;  // g: the last main evaluation's shear rate (0: none)

  // The last main evaluation, around which probes linearise: its time, its contact forcing and
  // velocities, and the stress-control coefficient S_H.
  struct ProbeBase {
    bool valid = false;
    double time = 0.0;
    Eigen::VectorXd forcing_contact, velocity_contact, velocity_strain, forcing_strain, velocity;
    double strain_coefficient = 0.0;
    double forcing_norm = 0.0;  // |F| of the main solve (the contact one under stress control)
  } base_;
  Eigen::VectorXd force_change_, velocity_change_;

  // Scratch of one evaluation, reused: no allocation per right-hand side once sized.
  ResistanceMatrix resistance_;
  Eigen::VectorXd forcing_contact_, forcing_strain_;    // F_C and R_FE : E_hat (6N)
  Eigen::VectorXd velocity_contact_, velocity_strain_;  // their solutions (non-affine, 6N)
  // Stress control's accurate solve, for g F_E + F_C at the last shear rate g, and its solution.
  Eigen::VectorXd combined_forcing_, combined_velocity_;
  Eigen::VectorXd velocity_;  // total non-affine velocity (6N)
  double shear_rate_ = 0.0;
};

}  // namespace thicken
