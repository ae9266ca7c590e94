#include "thicken/dynamics/force_balance.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "thicken/core/error.hpp"
#include "thicken/core/stopwatch.hpp"
#include "thicken/core/units.hpp"

namespace thicken {

ForceBalance::ForceBalance(const Control& control, std::vector<double> translational_drag,
                           std::vector<double> rotational_drag, bool with_pair_resistance,
                           const ForceBalanceSettings& settings)
    : control_(control),
      drag_translational_(std::move(translational_drag)),
      drag_rotational_(std::move(rotational_drag)),
      freeze_probe_resistance_(settings.freeze_probe_resistance),
      cg_tolerance_(settings.cg_tolerance) {
  for (std::size_t i = 0; i < drag_translational_.size(); ++i)
    if (!(drag_translational_[i] > 0.0) || !(drag_rotational_[i] > 0.0))
      throw InputError("terms.stokes_drag", "(missing)",
                       "present: the force balance (M3) needs a resistance on every particle");
  if (with_pair_resistance) solver_ = make_resistance_solver(settings);
  set_control(control);
  velocity_.setZero(6 * static_cast<Eigen::Index>(drag_translational_.size()));
}

void ForceBalance::set_control(const Control& control) {
  if (control.index() != control_.index())
    throw Error("the force balance's control cannot change mode (rate or stress) within a run");
  control_ = control;
  if (const auto* rate = std::get_if<RateControl>(&control_))
    shear_rate_ = rate->shear_rate;
  else
    target_stress_ = std::get<StressControl>(control_).shear_stress * units::sigma0;
  forget_history();
}

void ForceBalance::forget_history() {
  if (solver_) solver_->forget_history();
  rate_guess_ = 0.0;  // the next evaluation solves both parts to cg_tolerance
  base_.valid = false;
}

void ForceBalance::solve(const Contributions& c, double contact_virial_xz, double volume,
                         Evaluation e, DynamicsTimeSplit& time) {
  if (!solver_)
    solve_diagonal(c, contact_virial_xz, volume);
  else if (e == Evaluation::frozen_probe)
    solve_frozen(c, contact_virial_xz, volume, time);
  else
    solve_matrix(c, contact_virial_xz, volume, e == Evaluation::probe, time);
}

void ForceBalance::load_forcing(const Contributions& c, Eigen::VectorXd& out) const {
  out.resize(6 * static_cast<Eigen::Index>(drag_translational_.size()));
  for (std::size_t i = 0; i < drag_translational_.size(); ++i) {
    out.segment<3>(6 * i) = c.force[i];
    out.segment<3>(6 * i + 3) = c.torque[i];
  }
}

// Drag only: the balance is diagonal (M3.1).
void ForceBalance::solve_diagonal(const Contributions& c, double contact_virial_xz, double volume) {
  for (std::size_t i = 0; i < drag_translational_.size(); ++i) {
    velocity_.segment<3>(6 * i) = c.force[i] / drag_translational_[i];
    velocity_.segment<3>(6 * i + 3) = c.torque[i] / drag_rotational_[i];
  }
  // sigma_xz = eta0 gamma_dot + S_C: only the solvent is proportional to the rate.
  if (is_stress_controlled())
    shear_rate_ = (target_stress_ - contact_virial_xz / volume) / units::eta0;
}

void ForceBalance::solve_matrix(const Contributions& c, double contact_virial_xz, double volume,
                                bool probing, DynamicsTimeSplit& time) {
  const auto n6 = 6 * static_cast<Eigen::Index>(drag_translational_.size());
  std::optional<ScopedTimer> timer(std::in_place, time.assembly);
  resistance_.reset(drag_translational_, drag_rotational_);
  forcing_strain_.setZero(n6);
  load_forcing(c, forcing_contact_);
  const Mat3 unit_shear = unit_shear_strain();
  for (const auto& h : c.hydrodynamics) {
    resistance_.add_pair(h);
    const StrainCoupling unit_strain = strain_coupling(h.coefficients, h.normal, unit_shear);
    forcing_strain_.segment<6>(6 * h.i) += unit_strain.on_i;  // R_FE : E_hat, unit simple shear
    forcing_strain_.segment<6>(6 * h.j) += unit_strain.on_j;
  }
  timer.emplace(time.factorize);
  solver_->factorize(resistance_);
  timer.emplace(time.solve);
  // Any evaluation here replaces the matrix of the probes' base; set_base() validates a new base
  // once its evaluation is complete.
  base_.valid = false;
  if (!is_stress_controlled()) {
    if (!probing) base_.forcing_contact = forcing_contact_;
    forcing_contact_.noalias() += shear_rate_ * forcing_strain_;
    if (!probing) base_.forcing_norm = forcing_contact_.norm();
    solve(forcing_contact_, velocity_, 0, probing);
    if (!probing) base_.velocity = velocity_;
    return;
  }
  // Stress control (M8): U = gamma_dot (U_inf + dU_E) + dU_C, sigma_xz = gamma_dot S_H + S_C.
  // Stresslets by reciprocity (R_SU = R_FE^T): E_hat : (-R_SU dU) = -(R_FE : E_hat) . dU, so
  // each part costs a dot product; only R_SE : E_hat needs a pass over the pairs.
  double strain_stresslet_xz = 0.0;
  for (const auto& h : c.hydrodynamics) strain_stresslet_xz += h.unit_strain_stresslet_xz;
  if (probing) {  // a full probe: both parts to the probes' tolerance
    solve(forcing_strain_, velocity_strain_, 0, true);
    solve(forcing_contact_, velocity_contact_, 1, true);
    const double s_h =
        units::eta0 + (strain_stresslet_xz - forcing_strain_.dot(velocity_strain_)) / volume;
    const double s_c = (contact_virial_xz - forcing_strain_.dot(velocity_contact_)) / volume;
    shear_rate_ = (target_stress_ - s_c) / s_h;
    velocity_ = shear_rate_ * velocity_strain_ + velocity_contact_;
    return;
  }
  // One solve to cg_tolerance, W = R^-1 (g F_E + F_C) at the last shear rate g, and dU_E to
  // kLooseStrainSolve times it: U = W + (gamma_dot - g) dU_E carries dU_E's error times
  // (gamma_dot - g), small beside gamma_dot; where it is not (a start, a jump of the rate), dU_E
  // is solved again to cg_tolerance. The scalars F_E . dU_E are CG's energy products, accurate
  // to the square of its residual.
  const double g = rate_guess_;
  const double tolerance = cg_tolerance_;
  const double loose = std::min(0.1, kLooseStrainSolve * tolerance);
  solver_->solve_to(forcing_strain_, velocity_strain_, 0, loose);
  combined_forcing_ = forcing_contact_;
  combined_forcing_.noalias() += g * forcing_strain_;
  solver_->solve(combined_forcing_, combined_velocity_, 1);
  const double fw = forcing_strain_.dot(combined_velocity_);
  double s_h = 0.0;
  for (bool tight = false;; tight = true) {
    const double fu = forcing_strain_.dot(velocity_strain_);
    s_h = units::eta0 + (strain_stresslet_xz - fu) / volume;
    const double s_c = (contact_virial_xz - (fw - g * fu)) / volume;
    shear_rate_ = (target_stress_ - s_c) / s_h;
    if (tight || std::abs(shear_rate_ - g) * loose <= tolerance * std::abs(shear_rate_)) break;
    solver_->solve(forcing_strain_, velocity_strain_, 0);
  }
  velocity_contact_ = combined_velocity_;
  velocity_contact_.noalias() -= g * velocity_strain_;
  velocity_ = combined_velocity_;
  velocity_.noalias() += (shear_rate_ - g) * velocity_strain_;
  rate_guess_ = shear_rate_;
  // The probes' base (velocity_contact_ carries g times dU_E's error, which cancels in U).
  base_.forcing_contact = forcing_contact_;
  base_.velocity_contact = velocity_contact_;
  base_.velocity_strain = velocity_strain_;
  base_.forcing_strain = forcing_strain_;
  base_.strain_coefficient = s_h;
  base_.forcing_norm = forcing_contact_.norm();
}

void ForceBalance::solve_frozen(const Contributions& c, double contact_virial_xz, double volume,
                                DynamicsTimeSplit& time) {
  const ScopedTimer timer(time.solve);
  load_forcing(c, force_change_);
  force_change_ -= base_.forcing_contact;
  // Slot 2 is never a main solve's, so CG starts from M^-1 b; the accuracy asked is that of a
  // full probe, relative to the whole forcing.
  solver_->solve_probe_change(force_change_, velocity_change_, 2, base_.forcing_norm);
  if (!is_stress_controlled()) {  // the rate is fixed, and so is its forcing
    velocity_ = base_.velocity + velocity_change_;
    return;
  }
  velocity_contact_ = base_.velocity_contact + velocity_change_;
  const double s_c = (contact_virial_xz - base_.forcing_strain.dot(velocity_contact_)) / volume;
  shear_rate_ = (target_stress_ - s_c) / base_.strain_coefficient;
  velocity_ = shear_rate_ * base_.velocity_strain + velocity_contact_;
}

}  // namespace thicken
