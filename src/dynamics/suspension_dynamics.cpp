#include "thicken/dynamics/suspension_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "thicken/core/error.hpp"
#include "thicken/core/stopwatch.hpp"
#include "thicken/core/units.hpp"
#include "thicken/terms/contact_spring.hpp"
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

template <class Params>
std::optional<Params> find_term(const std::vector<TermParams>& terms) {
  for (const auto& t : terms)
    if (const auto* p = std::get_if<Params>(&t)) return *p;
  return std::nullopt;
}

double largest_neighbour_cutoff(const Scene& scene, const NeighbourSettings& neighbours,
                                std::span<const double> radii) {
  const auto terms = make_terms(scene.terms);
  double cutoff =
      NeighbourList::largest_cutoff(radii, range_of(pair_terms_of(terms)), neighbours.skin);
  if (find_term<FrictionParams>(scene.terms))
    cutoff = std::max(cutoff, NeighbourList::largest_cutoff(
                                  radii, [](double, double) { return 0.0; }, neighbours.slot_skin));
  return cutoff;
}

SuspensionDynamics::SuspensionDynamics(const Configuration& initial, const Scene& scene,
                                       const NeighbourSettings& neighbours,
                                       const ForceBalanceSettings& force_balance)
    : SuspensionDynamics(initial, scene.control, make_terms(scene.terms), neighbours, force_balance,
                         find_term<FrictionParams>(scene.terms),
                         find_term<ContactSpringParams>(scene.terms)
                             .value_or(ContactSpringParams{0.0})
                             .normal_stiffness) {}

SuspensionDynamics::SuspensionDynamics(const Configuration& initial, const Control& control,
                                       std::vector<std::unique_ptr<InteractionTerm>> terms,
                                       const NeighbourSettings& neighbours,
                                       const ForceBalanceSettings& force_balance,
                                       std::optional<FrictionParams> friction,
                                       double normal_stiffness)
    : particles_(initial.particles),
      box_(initial.box),
      time0_(initial.time),
      strain0_(initial.strain),
      control_(control),
      terms_(std::move(terms)),
      pair_terms_(pair_terms_of(terms_)),
      neighbours_(neighbours, range_of(pair_terms_)),
      drag_translational_(particles_.size(), 0.0),
      drag_rotational_(particles_.size(), 0.0),
      normal_stiffness_(normal_stiffness),
      slot_list_(NeighbourSettings{neighbours.slot_skin, neighbours.slot_skin},
                 [](double, double) { return 0.0; }) {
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
  freeze_probe_resistance_ = force_balance.freeze_probe_resistance;
  cg_tolerance_ = force_balance.cg_tolerance;
  shear_rate_ = control_values(control_).shear_rate;
  velocity_.setZero(6 * static_cast<Eigen::Index>(particles_.size()));
  neighbours_.build(particles_.position, particles_.radius, box_, strain0_);
  // mu = 0 is no friction at all: no slots, no root functions, no restarts.
  if (friction && friction->mu > 0.0) {
    if (!(normal_stiffness_ > 0.0))
      throw InputError("terms.friction", "(a table)",
                       "used together with [terms.contact_spring]: the critical load is a normal "
                       "contact force");
    friction_.emplace(*friction, normal_stiffness_);
    build_slots(particles_.position, strain0_);
    probe_over_slots_ = force_terms_act_in_contact_only();
    // A contact that starts at or above the critical load starts frictional, with a relaxed
    // spring (the configuration carries no spring state).
    slot_state_.assign(slots_.size(), FrictionState::frictionless);
    for (std::size_t k = 0; k < slots_.size(); ++k)
      if (friction_->switch_on_function(
              slot_geometry(particles_.position, strain0_, k).normal_force) >= 0.0)
        slot_state_[k] = FrictionState::sticking;
  }
}

void SuspensionDynamics::build_slots(std::span<const Vec3> r, double strain) {
  slot_list_.build(r, particles_.radius, box_, strain);
  slots_ = slot_list_.pairs();
  force_reach_squared(slots_, slot_force_reach_squared_);
  // A new layout restarts the integrator: springs are written relative to a zero anchor.
  spring_anchor_.assign(slots_.size(), Vec3::Zero());
  slot_layout_gap_.resize(slots_.size());
  for (std::size_t k = 0; k < slots_.size(); ++k)
    slot_layout_gap_[k] = slot_geometry(r, strain, k).distance -
                          (particles_.radius[slots_[k].i] + particles_.radius[slots_[k].j]);
}

bool SuspensionDynamics::needs_new_layout(std::span<const double> y) const {
  // Half the skin: trial states within the next steps stay covered by the current slots.
  return friction_ && slot_list_.needs_rebuild(positions(y), strain(y), 0.5);
}

std::vector<double> SuspensionDynamics::new_layout(std::span<const double> y) {
  const ScopedTimer timer(time_.relayout);
  const std::vector<NeighbourPair> old_slots = slots_;
  const std::vector<FrictionState> old_state = slot_state_;
  const std::vector<Vec3> old_anchor = spring_anchor_;
  const std::size_t old_offset = spring_offset();
  build_slots(positions(y), strain(y));
  std::vector<double> out(dimension(), 0.0);
  std::copy(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(old_offset), out.begin());
  slot_state_.assign(slots_.size(), FrictionState::frictionless);
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const auto it = std::lower_bound(old_slots.begin(), old_slots.end(), slots_[k]);
    if (it == old_slots.end() || *it != slots_[k]) continue;
    const auto old = static_cast<std::size_t>(it - old_slots.begin());
    slot_state_[k] = old_state[old];
    if (slot_state_[k] == FrictionState::frictionless) continue;  // its coordinates start at 0
    const Vec3 xi =
        Vec3(y[old_offset + 3 * old], y[old_offset + 3 * old + 1], y[old_offset + 3 * old + 2]) -
        old_anchor[old];
    for (int c = 0; c < 3; ++c) out[spring_offset() + 3 * k + c] = xi[c];
  }
  // A live spring whose pair left the layout would be lost: the half-skin rule prevents it.
  for (std::size_t old = 0; old < old_slots.size(); ++old)
    if (old_state[old] != FrictionState::frictionless &&
        !std::binary_search(slots_.begin(), slots_.end(), old_slots[old]))
      throw Error("relayout: the frictional contact (" + std::to_string(old_slots[old].i) + ", " +
                  std::to_string(old_slots[old].j) + ") is not in the new spring layout");
  ++events_.relayouts;
  last_relayout_state_ = out;
  return out;
}

SuspensionDynamics::SlotGeometry SuspensionDynamics::slot_geometry(std::span<const Vec3> r,
                                                                   double strain,
                                                                   std::size_t slot) const {
  const NeighbourPair& p = slots_[slot];
  SlotGeometry g;
  g.separation = box_.separation(r[p.i], r[p.j], strain);
  g.distance = g.separation.norm();
  g.normal = g.separation / g.distance;
  const double overlap = particles_.radius[p.i] + particles_.radius[p.j] - g.distance;
  g.normal_force = contact_normal_force(normal_stiffness_, -overlap);
  return g;
}

// Tangential spring forces and torques of the frictional slots (M5): F_t on i, -F_t on j,
// torques a_i n x F_t and a_j n x F_t; rate independent, so part of F_C.
void SuspensionDynamics::add_friction_forces(std::span<const double> y) {
  friction_virial_.setZero();
  if (!friction_) return;
  const ScopedTimer timer(time_.friction);
  const auto r = positions(y);
  const double gamma = strain(y);
  slot_geometry_.resize(slots_.size());
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slot_state_[k] == FrictionState::frictionless) continue;
    const SlotGeometry g = slot_geometry(r, gamma, k);
    slot_geometry_[k] = g;
    Vec3 xi = spring(y, k);
    xi -= xi.dot(g.normal) * g.normal;  // the tangential part only
    const Vec3 ft = friction_->tangential_force(xi, g.normal_force);
    const NeighbourPair& p = slots_[k];
    contributions_.force[p.i] += ft;
    contributions_.force[p.j] -= ft;
    contributions_.torque[p.i] += particles_.radius[p.i] * g.normal.cross(ft);
    contributions_.torque[p.j] += particles_.radius[p.j] * g.normal.cross(ft);
    friction_virial_.noalias() += g.separation * ft.transpose();
  }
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
  // A spring is accurate relative to (a multiple of) its length at the Coulomb limit of the
  // critical load.
  if (friction_) {
    const double spring_scale = spring_scale_ *
                                std::max(friction_->coulomb_limit(friction_->critical_load()),
                                         friction_->params().mu * friction_->critical_load()) /
                                friction_->tangential_stiffness();
    for (std::size_t k = spring_offset(); k < dimension(); ++k) scale[k] = spring_scale;
  }
}

double SuspensionDynamics::largest_step(std::span<const double>, std::span<const double>,
                                        double displacement) const {
  // velocity_ holds the non-affine velocities of the right-hand side just evaluated.
  double fastest = std::abs(shear_rate_);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    fastest = std::max(fastest, velocity_.segment<3>(6 * i).norm());
    fastest = std::max(fastest, particles_.radius[i] * velocity_.segment<3>(6 * i + 3).norm());
  }
  return fastest > 0.0 ? displacement / fastest : std::numeric_limits<double>::infinity();
}

double SuspensionDynamics::force_reach_squared(double ai, double aj) const {
  double reach_squared = -1.0;  // no force term: no pair passes
  for (const InteractionTerm* term : pair_terms_) {
    if (term->has_pair_resistance()) continue;
    const double reach = ai + aj + term->range(ai, aj);
    reach_squared = std::max(reach_squared, reach * reach);
  }
  return reach_squared;
}

void SuspensionDynamics::force_reach_squared(std::span<const NeighbourPair> pairs,
                                             std::vector<double>& out) const {
  out.resize(pairs.size());
  for (std::size_t n = 0; n < pairs.size(); ++n)
    out[n] = force_reach_squared(particles_.radius[pairs[n].i], particles_.radius[pairs[n].j]);
}

const std::vector<double>& SuspensionDynamics::force_reach_squared() {
  if (force_reach_build_ == neighbours_.build_count()) return force_reach_squared_;
  force_reach_squared(neighbours_.pairs(), force_reach_squared_);
  force_reach_build_ = neighbours_.build_count();
  return force_reach_squared_;
}

bool SuspensionDynamics::force_terms_act_in_contact_only() const {
  std::vector<double> radii(particles_.radius.begin(), particles_.radius.end());
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  for (const double ai : radii)
    for (const double aj : radii)
      for (const InteractionTerm* term : pair_terms_)
        if (!term->has_pair_resistance() && term->range(ai, aj) > 0.0) return false;
  return true;
}

void SuspensionDynamics::evaluate(std::span<const double> y, bool want_stress) {
  const auto r = positions(y);
  const double gamma = strain(y);
  {
    const ScopedTimer timer(time_.neighbours);
    if (neighbours_.needs_rebuild(r, gamma)) neighbours_.build(r, particles_.radius, box_, gamma);
  }
  {
    const ScopedTimer timer(time_.pair_terms);
    contributions_.reset(particles_.size(), pair_terms_.size());
    const PairInputs in{r, particles_.radius, particles_.species, &box_, gamma};
    const bool want_virial = want_stress || is_stress_controlled();
    // A frozen probe needs the contact forces alone, and every pair that can touch owns a slot:
    // its loop runs over the slots, fewer than the listed pairs. Both lists are sorted, so the
    // contacts are summed in the same order either way.
    if (frozen_ && probe_over_slots_)
      accumulate_pair_forces(pair_terms_, slots_, in, want_virial, contributions_, true,
                             slot_force_reach_squared_);
    else
      accumulate_pair_forces(pair_terms_, neighbours_.pairs(), in, want_virial, contributions_,
                             frozen_,
                             frozen_ ? force_reach_squared() : neighbours_.reach_squared());
  }
  // A trial state beyond the slots' skin: CVODE retries with a smaller step.
  if (friction_ && slot_list_.needs_rebuild(r, gamma))
    throw RecoverableError("the spring-slot layout is out of date at strain " +
                           std::to_string(gamma) + " (a step moved particles past the skin)");
  add_friction_forces(y);
  if (has_resistance_) {
    if (frozen_)
      solve_hydrodynamic_frozen();
    else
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
    const double contact_xz = contact_virial_xz() / box_.volume();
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

// The xz part of the rate-independent virial sum (contact and spring terms, not / V), symmetrised.
double SuspensionDynamics::contact_virial_xz() const {
  double xz = 0.0;
  for (std::size_t k = 0; k < pair_terms_.size(); ++k) {
    if (pair_terms_[k]->has_pair_resistance()) continue;
    const Mat3& w = contributions_.virial[k];
    xz += 0.5 * (w(0, 2) + w(2, 0));
  }
  return xz + 0.5 * (friction_virial_(0, 2) + friction_virial_(2, 0));
}

void SuspensionDynamics::solve_hydrodynamic() {
  const auto n6 = 6 * static_cast<Eigen::Index>(particles_.size());
  std::optional<ScopedTimer> timer(std::in_place, time_.assembly);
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
  timer.emplace(time_.factorize);
  solver_->factorize(resistance_);
  timer.emplace(time_.solve);
  // Any evaluation here replaces the matrix of the probes' base; rhs() validates a new base once
  // its evaluation is complete.
  base_.valid = false;
  if (!is_stress_controlled()) {
    if (!probing_) base_.forcing_contact = forcing_contact_;
    forcing_contact_.noalias() += shear_rate_ * forcing_strain_;
    if (!probing_) base_.forcing_norm = forcing_contact_.norm();
    solve(forcing_contact_, velocity_, 0);
    if (!probing_) base_.velocity = velocity_;
    return;
  }
  // Stress control (M8): U = gamma_dot (U_inf + dU_E) + dU_C, sigma_xz = gamma_dot S_H + S_C.
  const double volume = box_.volume();
  const double contact_xz = contact_virial_xz();
  // Stresslets by reciprocity (R_SU = R_FE^T): E_hat : (-R_SU dU) = -(R_FE : E_hat) . dU, so
  // each part costs a dot product; only R_SE : E_hat needs a pass over the pairs.
  double strain_stresslet_xz = 0.0;
  for (const auto& h : contributions_.hydrodynamics)
    strain_stresslet_xz += h.unit_strain_stresslet_xz;
  const double stress = control_values(control_).stress;
  if (probing_) {  // a full probe: both parts to the probes' tolerance
    solve(forcing_strain_, velocity_strain_, 0);
    solve(forcing_contact_, velocity_contact_, 1);
    const double s_h =
        units::eta0 + (strain_stresslet_xz - forcing_strain_.dot(velocity_strain_)) / volume;
    const double s_c = (contact_xz - forcing_strain_.dot(velocity_contact_)) / volume;
    shear_rate_ = (stress - s_c) / s_h;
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
    const double s_c = (contact_xz - (fw - g * fu)) / volume;
    shear_rate_ = (stress - s_c) / s_h;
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

void SuspensionDynamics::solve_hydrodynamic_frozen() {
  const auto n6 = 6 * static_cast<Eigen::Index>(particles_.size());
  const ScopedTimer timer(time_.solve);
  force_change_.resize(n6);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    force_change_.segment<3>(6 * i) = contributions_.force[i];
    force_change_.segment<3>(6 * i + 3) = contributions_.torque[i];
  }
  if (!is_stress_controlled()) {  // the rate is fixed, and so is its forcing
    force_change_ -= base_.forcing_contact;
    // Slot 2 is never a main solve's, so CG starts from M^-1 b; the accuracy asked is that of a
    // full probe, relative to the whole forcing.
    solver_->solve_probe_change(force_change_, velocity_change_, 2, base_.forcing_norm);
    velocity_ = base_.velocity + velocity_change_;
    return;
  }
  force_change_ -= base_.forcing_contact;
  solver_->solve_probe_change(force_change_, velocity_change_, 2, base_.forcing_norm);
  velocity_contact_ = base_.velocity_contact + velocity_change_;
  const double contact_xz = contact_virial_xz();
  const double s_c = (contact_xz - base_.forcing_strain.dot(velocity_contact_)) / box_.volume();
  shear_rate_ = (control_values(control_).stress - s_c) / base_.strain_coefficient;
  velocity_ = shear_rate_ * base_.velocity_strain + velocity_contact_;
}

namespace {

// Names component k of the state [centres (3N) | strain | springs (3 per slot)] for messages.
std::string component_name(std::size_t k, std::size_t particles) {
  const char* axis[] = {"x", "y", "z"};
  if (k < 3 * particles) return std::string(axis[k % 3]) + " of particle " + std::to_string(k / 3);
  if (k == 3 * particles) return "the strain";
  const std::size_t c = k - 3 * particles - 1;
  return "component " + std::string(axis[c % 3]) + " of tangential spring slot " +
         std::to_string(c / 3);
}

// A NaN or Inf anywhere is a fault, not a step too large: CVODE cannot recover from it, and
// every later number would be meaningless.
void require_finite(std::span<const double> v, std::size_t particles, const char* what,
                    double strain) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw NumericalError(std::string(what) + " is not finite (" + std::to_string(v[k]) + ") in " +
                           component_name(k, particles) + " near strain " + std::to_string(strain));
}

}  // namespace

void SuspensionDynamics::rhs(double t, std::span<const double> y, std::span<double> ydot) {
  require_finite(y, particles_.size(), "the state", y[strain_index()]);
  write_rates(y, ydot);
  if (!probing_ && has_resistance_) {  // a complete main evaluation: the probes' new base
    base_.valid = true;
    base_.time = t;
  }
  if (strain(y) >= nan_from_strain_) ydot[0] = std::numeric_limits<double>::quiet_NaN();
  require_finite(ydot, particles_.size(), "the right-hand side (a velocity or rate)", strain(y));
}

void SuspensionDynamics::jacobian_rhs(double t, std::span<const double> y, std::span<double> ydot) {
  struct Probing {
    bool& flag;
    bool& frozen;
    Probing(bool& f, bool& z, bool freeze) : flag(f), frozen(z) {
      flag = true;
      frozen = freeze;
    }
    ~Probing() { flag = frozen = false; }
  } probing(probing_, frozen_,
            freeze_probe_resistance_ && has_resistance_ && base_.valid && base_.time == t);
  rhs(t, y, ydot);
}

void SuspensionDynamics::write_rates(std::span<const double> y, std::span<double> ydot) {
  evaluate(y, false);
  const auto r = positions(y);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec3 u = box_.affine_velocity(r[i], shear_rate_) + velocity_.segment<3>(6 * i);
    for (int k = 0; k < 3; ++k) ydot[3 * i + k] = u[k];
  }
  ydot[strain_index()] = shear_rate_;
  if (!friction_) return;
  const ScopedTimer timer(time_.friction);
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const Vec3 rate = slot_state_[k] == FrictionState::frictionless
                          ? Vec3::Zero()
                          : slot_spring_rate(k, slot_geometry_[k], y, velocity_, shear_rate_);
    for (int c = 0; c < 3; ++c)
      ydot[spring_offset() + 3 * k + static_cast<std::size_t>(c)] = rate[c];
  }
  if (!probing_) {
    main_velocity_ = velocity_;
    main_shear_rate_ = shear_rate_;
  }
}

Vec3 SuspensionDynamics::slot_spring_rate(std::size_t k, const SlotGeometry& g,
                                          std::span<const double> y,
                                          const Eigen::VectorXd& velocity,
                                          double shear_rate) const {
  const Vec3 vorticity(0.0, 0.5 * shear_rate, 0.0);  // Omega_inf (M1)
  const NeighbourPair& p = slots_[k];
  // Relative velocity of j's image: the affine part is gamma_dot d_z e_x exactly (M1).
  const Vec3 relative = Vec3(shear_rate * g.separation.z(), 0.0, 0.0) +
                        velocity.segment<3>(6 * p.j) - velocity.segment<3>(6 * p.i);
  const Vec3 omega_i = vorticity + velocity.segment<3>(6 * p.i + 3);
  const Vec3 omega_j = vorticity + velocity.segment<3>(6 * p.j + 3);
  // Relative tangential surface velocity u_t (M5).
  Vec3 surface =
      relative -
      (particles_.radius[p.i] * omega_i + particles_.radius[p.j] * omega_j).cross(g.normal);
  surface -= surface.dot(g.normal) * g.normal;
  const Vec3 n_dot = (relative - relative.dot(g.normal) * g.normal) / g.distance;
  const double fn_dot = g.normal_force > 0.0 ? -normal_stiffness_ * relative.dot(g.normal) : 0.0;
  return friction_->spring_rate(slot_state_[k], spring(y, k), g.normal, n_dot, surface,
                                g.normal_force, fn_dot);
}

void SuspensionDynamics::switched_rates(std::span<const double> y, double step,
                                        std::vector<std::pair<std::size_t, double>>& rates) {
  rates.clear();
  if (!friction_ || main_velocity_.size() != 6 * static_cast<Eigen::Index>(particles_.size()))
    return;
  const auto r = positions(y);
  const double gamma = strain(y);
  for (const SwitchedSlot& s : switched_slots_) {
    // At a switch the forces are continuous (F_t starts at zero, or stays at the Coulomb limit),
    // so the last main evaluation's velocities hold on both sides and give the new rate exactly.
    Vec3 rate = slot_spring_rate(s.slot, slot_geometry(r, gamma, s.slot), y, main_velocity_,
                                 main_shear_rate_);
    if (s.switched_on) {
      // A new spring relaxes towards its sticking stretch at lambda = k_t times the contact's
      // relative tangential mobility, often within the step: the mean rate over the step is
      // then that of backward Euler, rate / (1 + step lambda). The mobility is a share of the
      // pair's Stokes mobility (lubrication and the contact network resist the rest).
      const NeighbourPair& p = slots_[s.slot];
      const double lambda = kSwitchOnMobilityShare * friction_->tangential_stiffness() *
                            (1.0 / drag_translational_[p.i] + 1.0 / drag_translational_[p.j]);
      rate /= 1.0 + step * lambda;
    }
    for (std::size_t c = 0; c < 3; ++c)
      rates.emplace_back(spring_offset() + 3 * s.slot + c, rate[c]);
  }
}

void SuspensionDynamics::roots(double, std::span<const double> y, std::span<double> g) {
  const ScopedTimer timer(time_.events);
  const auto r = positions(y);
  const double gamma = strain(y);
  // A frictionless slot whose gap at the layout exceeds every pair's drift since is still out of
  // contact: F_n = 0 and its functions are known without its geometry (most slots, most of the
  // time; the values are exactly those of the full evaluation).
  const double drift = slot_list_.largest_pair_drift(r, gamma);
  const double off_value = friction_->switch_on_function(0.0);
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slot_state_[k] == FrictionState::frictionless && slot_layout_gap_[k] > drift) {
      g[2 * k] = off_value;
      g[2 * k + 1] = -1.0;
      continue;
    }
    const SlotGeometry geo = slot_geometry(r, gamma, k);
    const double fn = geo.normal_force;
    const double length = spring(y, k).norm();
    switch (slot_state_[k]) {
      case FrictionState::frictionless:
        g[2 * k] = friction_->switch_on_function(fn);
        g[2 * k + 1] = -1.0;
        break;
      case FrictionState::sticking:
        g[2 * k] = friction_->switch_off_function(fn);
        g[2 * k + 1] = friction_->slip_function(length, fn);
        break;
      case FrictionState::sliding:
        g[2 * k] = friction_->switch_off_function(fn);
        g[2 * k + 1] = friction_->stick_function(length, fn);
        break;
    }
  }
}

void SuspensionDynamics::root_directions(std::span<int> direction) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const FrictionState s = slot_state_[k];
    direction[2 * k] = s == FrictionState::frictionless ? +1 : -1;
    // A frictionless slot's Coulomb function is -1: watched upwards, it never fires.
    direction[2 * k + 1] = s == FrictionState::sliding ? -1 : +1;
  }
}

void SuspensionDynamics::root_jumps(std::span<EventJump> jump) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const FrictionState s = slot_state_[k];
    // On: the spring's rate jumps; off: F_t drops to zero, the spring's coordinates stay.
    jump[2 * k] = s == FrictionState::frictionless ? EventJump::rate : EventJump::force;
    // Slip drops the outward rate; re-sticking is smooth.
    jump[2 * k + 1] = s == FrictionState::sticking ? EventJump::rate : EventJump::none;
  }
}

EventJump SuspensionDynamics::on_roots(double, std::span<double> y, std::span<const int> which) {
  const ScopedTimer timer(time_.events);
  EventJump jump = EventJump::none;
  switched_slots_.clear();
  auto worst = [&jump](EventJump j) {
    if (static_cast<int>(j) > static_cast<int>(jump)) jump = j;
  };
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    FrictionState& s = slot_state_[k];
    if (which[2 * k] != 0) {
      if (s == FrictionState::frictionless) {
        // Friction on: the spring starts at zero (anchored where its coordinates are), sticking,
        // so F_t is continuous; its rate is not. (Under the mu (F_n - F*) bound the limit is zero
        // here too; the slip function's offset makes the first slip a clean upward crossing.)
        s = FrictionState::sticking;
        spring_anchor_[k] = spring_coordinates(y, k);
        switched_slots_.push_back({k, true});
        ++events_.friction_on;
        worst(EventJump::rate);
      } else {
        // Friction off: F_t drops to zero (the velocities jump); the coordinates stay frozen
        // until the next friction on anchors them again.
        s = FrictionState::frictionless;
        ++events_.friction_off;
        worst(EventJump::force);
      }
      continue;  // a contact switched on or off needs no Coulomb switch at the same instant
    }
    if (which[2 * k + 1] != 0) {
      if (s == FrictionState::sticking) {
        s = FrictionState::sliding;  // the outward radial rate is dropped: a jump in d xi/dt
        switched_slots_.push_back({k, false});
        ++events_.stick_to_slide;
        worst(EventJump::rate);
      } else if (s == FrictionState::sliding) {
        s = FrictionState::sticking;  // moving inward: the rate is the same on both sides
        ++events_.slide_to_stick;
      }
    }
  }
  return jump;
}

Observation SuspensionDynamics::observe(double t, std::span<const double> y, bool want_contacts) {
  evaluate(y, true);
  Observation o;
  o.time = t;
  o.strain = strain(y);
  o.shear_rate = shear_rate_;
  o.particles = particles_.size();
  o.contacts = contributions_.contacts;
  o.contacts_by_type = contributions_.contacts_by_type;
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
  if (friction_) {
    o.stress_parts.push_back(
        {"contact_tangential", scale * 0.5 * (friction_virial_ + friction_virial_.transpose())});
    o.has_friction = true;
    const auto r = positions(y);
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      if (slot_state_[k] == FrictionState::frictionless) continue;
      const NeighbourPair& p = slots_[k];
      const SlotGeometry g = slot_geometry(r, o.strain, k);
      if (!(g.normal_force > 0.0)) continue;  // only contacts count (M9)
      ++o.frictional_by_type[contact_type(particles_.species[p.i], particles_.species[p.j])];
      if (slot_state_[k] == FrictionState::sliding) ++o.sliding;
    }
  }
  o.total_stress = Mat3::Zero();
  for (const auto& part : o.stress_parts) o.total_stress += part.stress;
  if (want_contacts) o.contact_records = contact_records(y);
  return o;
}

std::vector<ContactRecord> SuspensionDynamics::contact_records(std::span<const double> y) const {
  std::vector<ContactRecord> out;
  const auto r = positions(y);
  const LeesEdwardsBox::Images images = box_.images(strain(y));
  for (const NeighbourPair& p : neighbours_.pairs()) {
    const Vec3 d = images.separation(r[p.i], r[p.j]);
    const double gap = d.norm() - particles_.radius[p.i] - particles_.radius[p.j];
    if (!(gap < 0.0)) continue;
    ContactRecord c;
    c.i = p.i;
    c.j = p.j;
    c.type = contact_type(particles_.species[p.i], particles_.species[p.j]);
    c.gap = gap;
    c.normal_force = contact_normal_force(normal_stiffness_, gap);
    if (friction_) {
      const auto it = std::lower_bound(slots_.begin(), slots_.end(), p);
      if (it != slots_.end() && *it == p) {
        const auto k = static_cast<std::size_t>(it - slots_.begin());
        c.state = slot_state_[k];
        if (c.state != FrictionState::frictionless) {
          const Vec3 n = d.normalized();
          Vec3 xi = spring(y, k);
          xi -= xi.dot(n) * n;
          c.tangential_force = friction_->tangential_force(xi, c.normal_force);
        }
      }
    }
    out.push_back(c);
  }
  return out;
}

Configuration SuspensionDynamics::configuration(double t, std::span<const double> y) const {
  Configuration c{particles_, box_, strain(y), t};
  const auto r = positions(y);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    c.particles.position[i] = box_.wrap(r[i], c.strain);
  return c;
}

DynamicsSnapshot SuspensionDynamics::snapshot(std::span<const double> y) const {
  DynamicsSnapshot out;
  out.coordinates.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(spring_offset()));
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slot_state_[k] == FrictionState::frictionless) continue;
    out.frictional_pairs.push_back(slots_[k]);
    out.frictional_states.push_back(slot_state_[k]);
    const Vec3 xi = spring(y, k);
    out.springs.insert(out.springs.end(), {xi.x(), xi.y(), xi.z()});
  }
  out.events = events_;
  out.time_split = time_;
  out.neighbour_builds = static_cast<long>(neighbour_builds());
  return out;
}

std::vector<double> SuspensionDynamics::restore(const DynamicsSnapshot& snapshot) {
  const std::size_t head = spring_offset();
  const std::size_t frictional = snapshot.frictional_pairs.size();
  if (snapshot.coordinates.size() != head || snapshot.frictional_states.size() != frictional ||
      snapshot.springs.size() != 3 * frictional)
    throw InputError("checkpoint: dynamics",
                     std::to_string(snapshot.coordinates.size()) + " coordinates, " +
                         std::to_string(frictional) + " frictional contacts",
                     std::to_string(head) + " coordinates (3 N + 1) and 3 springs per contact");
  if (!friction_ && frictional > 0)
    throw InputError("checkpoint: frictional contacts", std::to_string(frictional),
                     "none: this scene has no friction");
  std::vector<double> y(snapshot.coordinates);
  require_finite(y, particles_.size(), "the checkpoint's state", y.back());
  const auto r = positions(y);
  neighbours_.build(r, particles_.radius, box_, strain(y));
  // The count goes on from the snapshot's, with this rebuild counted once wherever it happens.
  neighbour_builds_before_ =
      snapshot.neighbour_builds + 1 - static_cast<long>(neighbours_.build_count());
  if (solver_) solver_->forget_history();
  rate_guess_ = 0.0;  // the next evaluation solves both parts to cg_tolerance
  base_.valid = false;
  switched_slots_.clear();
  main_velocity_.resize(0);
  events_ = snapshot.events;
  time_ = snapshot.time_split;
  if (!friction_) return y;
  build_slots(r, strain(y));
  slot_state_.assign(slots_.size(), FrictionState::frictionless);
  y.resize(dimension(), 0.0);
  for (std::size_t c = 0; c < frictional; ++c) {
    const NeighbourPair& p = snapshot.frictional_pairs[c];
    const auto it = std::lower_bound(slots_.begin(), slots_.end(), p);
    if (p.i >= p.j || p.j >= particles_.size() || it == slots_.end() || *it != p)
      throw InputError("checkpoint: frictional contact",
                       "(" + std::to_string(p.i) + ", " + std::to_string(p.j) + ")",
                       "a pair of particles within contact reach in the checkpoint's state");
    const auto k = static_cast<std::size_t>(it - slots_.begin());
    if (snapshot.frictional_states[c] == FrictionState::frictionless)
      throw InputError("checkpoint: friction state", "frictionless", "sticking or sliding");
    slot_state_[k] = snapshot.frictional_states[c];
    for (std::size_t d = 0; d < 3; ++d)
      y[spring_offset() + 3 * k + d] = snapshot.springs[3 * c + d];
  }
  return y;
}

}  // namespace thicken
