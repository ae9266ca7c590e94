#include "thicken/dynamics/suspension_dynamics.hpp"

#include <algorithm>

#include "thicken/core/error.hpp"
#include "thicken/core/units.hpp"
#include "thicken/terms/make_terms.hpp"

namespace thicken {
namespace {

std::vector<const InteractionTerm*> pair_terms_of(
    const std::vector<std::unique_ptr<InteractionTerm>>& terms) {
  std::vector<const InteractionTerm*> out;
  for (const auto& t : terms)
    if (t->is_pair_term()) out.push_back(t.get());
  return out;
}

PairRange range_of(std::vector<const InteractionTerm*> pair_terms) {
  return [pair_terms](double ai, double aj) {
    double r = 0.0;
    for (const auto* t : pair_terms) r = std::max(r, t->range(ai, aj));
    return r;
  };
}

// Target shear stress of stress control in code units (F*/a^2); NaN under rate control.
struct ControlValues {
  double shear_rate = 0.0;
  double stress = 0.0;
};
ControlValues control_values(const Control& c) {
  if (const auto* rate = std::get_if<RateControl>(&c)) return {rate->shear_rate, 0.0};
  return {0.0, std::get<StressControl>(c).shear_stress * units::sigma0};
}

}  // namespace

SuspensionDynamics::SuspensionDynamics(const Configuration& initial, const Scene& scene,
                                       const NeighbourSettings& neighbours,
                                       const ForceBalanceSettings& force_balance)
    : SuspensionDynamics(initial, scene.control, make_terms(scene.terms), neighbours,
                         force_balance) {}

SuspensionDynamics::SuspensionDynamics(const Configuration& initial, const Control& control,
                                       std::vector<std::unique_ptr<InteractionTerm>> terms,
                                       const NeighbourSettings& neighbours,
                                       const ForceBalanceSettings& force_balance)
    : particles_(initial.particles),
      box_(initial.box),
      time0_(initial.time),
      strain0_(initial.strain),
      control_(control),
      terms_(std::move(terms)),
      pair_terms_(pair_terms_of(terms_)),
      neighbours_(neighbours, range_of(pair_terms_)),
      drag_translational_(particles_.size(), 0.0),
      drag_rotational_(particles_.size(), 0.0) {
  for (const auto& t : terms_) {
    if (t->has_diagonal_resistance())
      t->add_diagonal_resistance(particles_.radius, drag_translational_, drag_rotational_);
    has_resistance_ = has_resistance_ || t->has_pair_resistance();
  }
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (!(drag_translational_[i] > 0.0) || !(drag_rotational_[i] > 0.0))
      throw InputError("terms.stokes_drag", "(missing)",
                       "present: the force balance (M3) needs a resistance on every particle");
  if (has_resistance_) solver_ = make_resistance_solver(force_balance);
  shear_rate_ = control_values(control_).shear_rate;
  velocity_.setZero(6 * static_cast<Eigen::Index>(particles_.size()));
  neighbours_.build(particles_.position, particles_.radius, box_, strain0_);
}

std::span<const Vec3> SuspensionDynamics::positions(std::span<const double> y) const {
  // Eigen::Vector3d is three packed doubles: the state is viewed in place, not copied.
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  return {reinterpret_cast<const Vec3*>(y.data()), particles_.size()};
}

std::vector<double> SuspensionDynamics::initial_state() const {
  std::vector<double> y(dimension());
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (int k = 0; k < 3; ++k) y[3 * i + k] = particles_.position[i][k];
  y[strain_index()] = strain0_;
  return y;
}

void SuspensionDynamics::component_scales(std::span<double> scale) const {
  // A position is accurate relative to its particle's size, the strain relative to 1
  // (IntegratorSettings::rtol).
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (int k = 0; k < 3; ++k) scale[3 * i + k] = particles_.radius[i];
  scale[strain_index()] = 1.0;
}

void SuspensionDynamics::evaluate(std::span<const double> y, bool want_stress) {
  const auto r = positions(y);
  const double gamma = strain(y);
  if (neighbours_.needs_rebuild(r, gamma)) neighbours_.build(r, particles_.radius, box_, gamma);
  contributions_.reset(particles_.size(), pair_terms_.size());
  const PairInputs in{r, particles_.radius, particles_.species, &box_, gamma};
  accumulate_pair_forces(pair_terms_, neighbours_.pairs(), in,
                         want_stress || is_stress_controlled(), contributions_);
  if (has_resistance_) {
    solve_hydrodynamic();
    return;
  }
  // Drag only: the force balance is diagonal (M3.1).
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    velocity_.segment<3>(6 * i) = contributions_.force[i] / drag_translational_[i];
    velocity_.segment<3>(6 * i + 3) = contributions_.torque[i] / drag_rotational_[i];
  }
  if (is_stress_controlled()) {
    // sigma_xz = eta0 gamma_dot + S_C: only the solvent is proportional to the rate.
    double contact_xz = 0.0;
    for (const Mat3& w : contributions_.virial) contact_xz += 0.5 * (w(0, 2) + w(2, 0));
    contact_xz /= box_.volume();
    shear_rate_ = (control_values(control_).stress - contact_xz) / units::eta0;
  }
}

Mat3 SuspensionDynamics::stresslet_sum(std::size_t term, const Eigen::VectorXd& velocity,
                                       const Mat3& e) const {
  Mat3 s = Mat3::Zero();
  const auto& hydro = contributions_.hydrodynamics;
  for (std::size_t p = 0; p < hydro.size(); ++p) {
    if (contributions_.hydrodynamics_term[p] != term) continue;
    const auto& h = hydro[p];
    s += pair_terms_[term]->pair_stresslet(h, velocity.segment<6>(6 * h.i),
                                           velocity.segment<6>(6 * h.j), e);
  }
  return s;
}

double SuspensionDynamics::stresslet_xz(const Eigen::VectorXd& velocity,
                                        double strain_rate_scale) const {
  const Mat3 e = strain_rate_scale * unit_shear_strain();
  double xz = 0.0;
  for (std::size_t k = 0; k < pair_terms_.size(); ++k)
    if (pair_terms_[k]->has_pair_resistance()) xz += stresslet_sum(k, velocity, e)(0, 2);
  return xz;
}

void SuspensionDynamics::solve_hydrodynamic() {
  const auto n6 = 6 * static_cast<Eigen::Index>(particles_.size());
  resistance_.reset(drag_translational_, drag_rotational_);
  forcing_contact_.setZero(n6);
  forcing_strain_.setZero(n6);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    forcing_contact_.segment<3>(6 * i) = contributions_.force[i];
    forcing_contact_.segment<3>(6 * i + 3) = contributions_.torque[i];
  }
  for (const auto& h : contributions_.hydrodynamics) {
    resistance_.add_pair(h.i, h.j, h.resistance);
    forcing_strain_.segment<6>(6 * h.i) += h.unit_strain.on_i;
    forcing_strain_.segment<6>(6 * h.j) += h.unit_strain.on_j;
  }
  solver_->factorize(resistance_);
  if (!is_stress_controlled()) {
    forcing_contact_.noalias() += shear_rate_ * forcing_strain_;
    solver_->solve(forcing_contact_, velocity_, 0);
    return;
  }
  // Stress control (M8): U = gamma_dot (U_inf + dU_E) + dU_C, sigma_xz = gamma_dot S_H + S_C.
  solver_->solve(forcing_strain_, velocity_strain_, 0);
  solver_->solve(forcing_contact_, velocity_contact_, 1);
  const double volume = box_.volume();
  double contact_xz = 0.0;
  for (std::size_t k = 0; k < pair_terms_.size(); ++k) {
    if (pair_terms_[k]->has_pair_resistance()) continue;
    const Mat3& w = contributions_.virial[k];
    contact_xz += 0.5 * (w(0, 2) + w(2, 0));
  }
  const double s_h = units::eta0 + stresslet_xz(velocity_strain_, 1.0) / volume;
  const double s_c = (contact_xz + stresslet_xz(velocity_contact_, 0.0)) / volume;
  shear_rate_ = (control_values(control_).stress - s_c) / s_h;
  velocity_ = shear_rate_ * velocity_strain_ + velocity_contact_;
}

void SuspensionDynamics::rhs(double, std::span<const double> y, std::span<double> ydot) {
  evaluate(y, false);
  const auto r = positions(y);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec3 u = box_.affine_velocity(r[i], shear_rate_) + velocity_.segment<3>(6 * i);
    for (int k = 0; k < 3; ++k) ydot[3 * i + k] = u[k];
  }
  ydot[strain_index()] = shear_rate_;
}

Observation SuspensionDynamics::observe(double t, std::span<const double> y) {
  evaluate(y, true);
  Observation o;
  o.time = t;
  o.strain = strain(y);
  o.shear_rate = shear_rate_;
  o.particles = particles_.size();
  o.contacts = contributions_.contacts;
  o.largest_overlap = contributions_.largest_overlap;
  // Solvent: 2 eta0 E_inf with E_xz = E_zx = gamma_dot / 2 (M7, M1).
  const Mat3 e = shear_rate_ * unit_shear_strain();
  o.stress_parts.push_back({"solvent", 2.0 * units::eta0 * e / units::sigma0});
  const double scale = 1.0 / (box_.volume() * units::sigma0);
  for (std::size_t k = 0; k < pair_terms_.size(); ++k) {
    Mat3 part;
    if (pair_terms_[k]->has_pair_resistance()) {
      part = stresslet_sum(k, velocity_, e);  // -R_SU (U - U_inf) + R_SE : E (M7)
    } else {
      const Mat3& w = contributions_.virial[k];
      part = 0.5 * (w + w.transpose());
    }
    o.stress_parts.push_back({std::string(pair_terms_[k]->stress_part()), scale * part});
  }
  o.total_stress = Mat3::Zero();
  for (const auto& part : o.stress_parts) o.total_stress += part.stress;
  return o;
}

Configuration SuspensionDynamics::configuration(double t, std::span<const double> y) const {
  Configuration c{particles_, box_, strain(y), t};
  const auto r = positions(y);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    c.particles.position[i] = box_.wrap(r[i], c.strain);
  return c;
}

}  // namespace thicken
