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

DiagonalForceBalance make_balance(const Particles& particles,
                                  const std::vector<std::unique_ptr<InteractionTerm>>& terms) {
  std::vector<double> translational(particles.size(), 0.0);
  std::vector<double> rotational(particles.size(), 0.0);
  for (const auto& t : terms)
    if (t->has_diagonal_resistance())
      t->add_diagonal_resistance(particles.radius, translational, rotational);
  return DiagonalForceBalance(std::move(translational), std::move(rotational));
}

}  // namespace

SuspensionDynamics::SuspensionDynamics(const Configuration& initial, const Scene& scene,
                                       const NeighbourSettings& neighbours)
    : particles_(initial.particles),
      box_(initial.box),
      time0_(initial.time),
      strain0_(initial.strain),
      shear_rate_(std::get<RateControl>(scene.control).shear_rate),
      terms_(make_terms(scene.terms)),
      pair_terms_(pair_terms_of(terms_)),
      neighbours_(neighbours, range_of(pair_terms_)),
      balance_(make_balance(particles_, terms_)),
      velocity_(particles_.size(), Vec3::Zero()) {
  neighbours_.build(particles_.position, particles_.radius, box_, strain0_);
}

std::span<const Vec3> SuspensionDynamics::positions(std::span<const double> y) const {
  // Eigen::Vector3d is three packed doubles: the state is viewed in place, not copied.
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  return {reinterpret_cast<const Vec3*>(y.data()), particles_.size()};
}

double SuspensionDynamics::strain_at(double t) const {
  return strain0_ + shear_rate_ * (t - time0_);
}
double SuspensionDynamics::shear_rate_at(double) const {
  return shear_rate_;
}
double SuspensionDynamics::time_for_strain(double strain) const {
  return time0_ + (strain - strain0_) / shear_rate_;
}

std::vector<double> SuspensionDynamics::initial_state() const {
  std::vector<double> y(dimension());
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (int k = 0; k < 3; ++k) y[3 * i + k] = particles_.position[i][k];
  return y;
}

void SuspensionDynamics::component_scales(std::span<double> scale) const {
  // A position is accurate relative to its particle's size (IntegratorSettings::rtol).
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (int k = 0; k < 3; ++k) scale[3 * i + k] = particles_.radius[i];
}

void SuspensionDynamics::evaluate(double t, std::span<const double> y, bool want_virial) {
  const auto r = positions(y);
  const double strain = strain_at(t);
  if (neighbours_.needs_rebuild(r, strain)) neighbours_.build(r, particles_.radius, box_, strain);
  contributions_.reset(particles_.size(), pair_terms_.size());
  const PairInputs in{r, particles_.radius, particles_.species, &box_, strain};
  accumulate_pair_forces(pair_terms_, neighbours_.pairs(), in, want_virial, contributions_);
}

void SuspensionDynamics::rhs(double t, std::span<const double> y, std::span<double> ydot) {
  evaluate(t, y, false);
  const auto r = positions(y);
  std::span<Vec3> u{reinterpret_cast<Vec3*>(ydot.data()), particles_.size()};
  balance_.solve_translation(r, contributions_.force, box_, shear_rate_at(t), u);
}

Observation SuspensionDynamics::observe(double t, std::span<const double> y) {
  evaluate(t, y, true);
  Observation o;
  o.time = t;
  o.strain = strain_at(t);
  o.shear_rate = shear_rate_at(t);
  o.particles = particles_.size();
  o.contacts = contributions_.contacts;
  o.largest_overlap = contributions_.largest_overlap;
  // Solvent: 2 eta0 E_inf with E_xz = E_zx = gamma_dot / 2 (M7, M1).
  Mat3 solvent = Mat3::Zero();
  solvent(kFlow, kGradient) = solvent(kGradient, kFlow) = units::eta0 * o.shear_rate;
  o.stress_parts.push_back({"solvent", solvent / units::sigma0});
  for (std::size_t k = 0; k < pair_terms_.size(); ++k) {
    const Mat3& w = contributions_.virial[k];
    const Mat3 sym = 0.5 * (w + w.transpose()) / box_.volume();
    o.stress_parts.push_back({std::string(pair_terms_[k]->stress_part()), sym / units::sigma0});
  }
  o.total_stress = Mat3::Zero();
  for (const auto& part : o.stress_parts) o.total_stress += part.stress;
  return o;
}

Configuration SuspensionDynamics::configuration(double t, std::span<const double> y) const {
  Configuration c{particles_, box_, strain_at(t), t};
  const auto r = positions(y);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    c.particles.position[i] = box_.wrap(r[i], c.strain);
  return c;
}

}  // namespace thicken
