#include "thicken/dynamics/suspension_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "thicken/core/error.hpp"
#include "thicken/core/stopwatch.hpp"
#include "thicken/core/units.hpp"
#include "thicken/dynamics/make_stateful_contact_laws.hpp"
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

// The force balance of the terms' resistances: each particle's diagonal (Stokes) part, and
// whether any term adds pair resistances.
ForceBalance force_balance_of(const Control& control,
                              const std::vector<std::unique_ptr<InteractionTerm>>& terms,
                              std::span<const double> radius,
                              const ForceBalanceSettings& settings) {
  std::vector<double> translational(radius.size(), 0.0), rotational(radius.size(), 0.0);
  bool with_pair_resistance = false;
  for (const auto& t : terms) {
    if (t->has_diagonal_resistance()) t->add_diagonal_resistance(radius, translational, rotational);
    with_pair_resistance = with_pair_resistance || t->has_pair_resistance();
  }
  return ForceBalance(control, std::move(translational), std::move(rotational),
                      with_pair_resistance, settings);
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
                         scene.terms) {}

SuspensionDynamics::SuspensionDynamics(const Configuration& initial, const Control& control,
                                       std::vector<std::unique_ptr<InteractionTerm>> terms,
                                       const NeighbourSettings& neighbours,
                                       const ForceBalanceSettings& force_balance,
                                       const std::vector<TermParams>& stateful_terms)
    : particles_(initial.particles),
      box_(initial.box),
      time0_(initial.time),
      strain0_(initial.strain),
      terms_(std::move(terms)),
      pair_terms_(pair_terms_of(terms_)),
      neighbours_(neighbours, range_of(pair_terms_)),
      balance_(force_balance_of(control, terms_, particles_.radius, force_balance)) {
  for (const auto& t : terms_)
    if (const auto* spring = dynamic_cast<const ContactSpring*>(t.get())) contact_spring_ = spring;
  neighbours_.build(particles_.position, particles_.radius, box_, strain0_);
  laws_ = make_stateful_contact_laws(stateful_terms, contact_spring_, particles_, box_, strain0_,
                                     neighbours.slot_skin);
  for (const auto& law : laws_) {
    if (!friction_) friction_ = dynamic_cast<FrictionContacts*>(law.get());
    // When no force term reaches beyond contact, the pairs a frozen probe needs are those of a
    // law that tracks every pair that can touch.
    if (!probe_pairs_law_ && !law->contact_pairs().empty() && force_terms_act_in_contact_only())
      probe_pairs_law_ = law.get();
  }
  on_new_layout();
}

void SuspensionDynamics::on_new_layout() {
  if (probe_pairs_law_)
    force_reach_squared(probe_pairs_law_->contact_pairs(), probe_pairs_reach_squared_);
}

std::size_t SuspensionDynamics::dimension() const {
  std::size_t n = head_dimension();
  for (const auto& law : laws_) n += law->dimension();
  return n;
}

std::size_t SuspensionDynamics::root_count() const {
  std::size_t n = 0;
  for (const auto& law : laws_) n += law->root_count();
  return n;
}

template <class Laws, class F>
void SuspensionDynamics::for_each_law(Laws& laws, std::size_t head, F&& f) {
  std::size_t state = head, root = 0;
  for (auto& law : laws) {
    f(*law, state, root);
    state += law->dimension();
    root += law->root_count();
  }
}

bool SuspensionDynamics::needs_new_layout(std::span<const double> y) const {
  // Half the skin: trial states within the next steps stay covered by the current layouts.
  for (const auto& law : laws_)
    if (law->layout_is_stale(positions(y), strain(y), 0.5)) return true;
  return false;
}

std::vector<double> SuspensionDynamics::new_layout(std::span<const double> y) {
  const ScopedTimer timer(time_.relayout);
  std::vector<double> out(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(head_dimension()));
  for_each_law(laws_, head_dimension(), [&](StatefulContactLaw& law, std::size_t at, std::size_t) {
    const std::vector<double> slice =
        law.relayout(positions(y), strain(y), y.subspan(at, law.dimension()));
    out.insert(out.end(), slice.begin(), slice.end());
  });
  on_new_layout();
  last_relayout_state_ = out;
  return out;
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
  // A position is accurate relative to its particle's size, or finer where a contact law needs
  // it to resolve its switches; the strain relative to 1 (IntegratorSettings::rtol).
  double bound = std::numeric_limits<double>::infinity();
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t at, std::size_t) {
                 law.component_scales(scale.subspan(at, law.dimension()));
                 bound = std::min(bound, law.position_scale_bound());
               });
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (int k = 0; k < 3; ++k) scale[3 * i + k] = std::min(bound, particles_.radius[i]);
  scale[strain_index()] = 1.0;
}

double SuspensionDynamics::largest_step(std::span<const double>, std::span<const double>,
                                        double displacement) const {
  // The balance holds the non-affine velocities of the right-hand side just evaluated.
  const Eigen::VectorXd& velocity = balance_.velocity();
  double fastest = std::abs(balance_.shear_rate());
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    fastest = std::max(fastest, velocity.segment<3>(6 * i).norm());
    fastest = std::max(fastest, particles_.radius[i] * velocity.segment<3>(6 * i + 3).norm());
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
    contributions_.reset(particles_.size(), pair_terms_.size(), want_stress);
    const PairInputs in{r, particles_.radius, particles_.species, &box_, gamma};
    const bool want_virial = want_stress || is_stress_controlled();
    const bool frozen = evaluation_ == Evaluation::frozen_probe;
    // A frozen probe needs the contact forces alone, and every pair that can touch owns a slot:
    // its loop runs over the slots, fewer than the listed pairs. Both lists are sorted, so the
    // contacts are summed in the same order either way.
    if (frozen && probe_pairs_law_)
      accumulate_pair_forces(pair_terms_, probe_pairs_law_->contact_pairs(), in, want_virial,
                             contributions_, true, probe_pairs_reach_squared_);
    else
      accumulate_pair_forces(pair_terms_, neighbours_.pairs(), in, want_virial, contributions_,
                             frozen, frozen ? force_reach_squared() : neighbours_.reach_squared());
  }
  // A trial state beyond the slots' skin: CVODE retries with a smaller step.
  for_each_law(laws_, head_dimension(), [&](StatefulContactLaw& law, std::size_t at, std::size_t) {
    // A trial state beyond the layout's skin: CVODE retries with a smaller step.
    if (law.layout_is_stale(r, gamma, 1.0))
      throw RecoverableError("the spring-slot layout is out of date at strain " +
                             std::to_string(gamma) + " (a step moved particles past the skin)");
    const ScopedTimer timer(time_.friction);
    law.add_forces(r, gamma, y.subspan(at, law.dimension()), contributions_);
  });
  balance_.solve(contributions_, contact_virial_xz(), box_.volume(), evaluation_, time_);
}

Mat3 SuspensionDynamics::stresslet_sum(std::size_t term, const Eigen::VectorXd& velocity,
                                       const Mat3& e, ByType<Mat3>& by_type,
                                       const std::vector<NeighbourPair>* only) const {
  Mat3 s = Mat3::Zero();
  by_type = zero_stress_by_type();
  const auto& hydro = contributions_.hydrodynamics;
  for (std::size_t p = 0; p < hydro.size(); ++p) {
    if (contributions_.hydrodynamics_term[p] != term) continue;
    const auto& h = hydro[p];
    if (only && !std::binary_search(only->begin(), only->end(), NeighbourPair{h.i, h.j})) continue;
    const Mat3 pair = pair_terms_[term]->pair_stresslet(h, velocity.segment<6>(6 * h.i),
                                                        velocity.segment<6>(6 * h.j), e);
    s += pair;
    by_type[contact_type(particles_.species[h.i], particles_.species[h.j])] += pair;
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
  for (const auto& law : laws_) {
    const Mat3& w = law->virial();
    xz += 0.5 * (w(0, 2) + w(2, 0));
  }
  return xz;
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
  if (evaluation_ == Evaluation::main) balance_.set_base(t);  // the probes' new base
  if (strain(y) >= nan_from_strain_) ydot[0] = std::numeric_limits<double>::quiet_NaN();
  require_finite(ydot, particles_.size(), "the right-hand side (a velocity or rate)", strain(y));
}

void SuspensionDynamics::jacobian_rhs(double t, std::span<const double> y, std::span<double> ydot) {
  // The probe mode lasts for this evaluation only, whatever it throws.
  struct Probing {
    Evaluation& mode;
    Probing(Evaluation& m, Evaluation probe) : mode(m) { mode = probe; }
    ~Probing() { mode = Evaluation::main; }
  } probing(evaluation_, balance_.can_freeze_at(t) ? Evaluation::frozen_probe : Evaluation::probe);
  rhs(t, y, ydot);
}

void SuspensionDynamics::write_rates(std::span<const double> y, std::span<double> ydot) {
  evaluate(y, false);
  const auto r = positions(y);
  const Eigen::VectorXd& velocity = balance_.velocity();
  const double shear_rate = balance_.shear_rate();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec3 u = box_.affine_velocity(r[i], shear_rate) + velocity.segment<3>(6 * i);
    for (int k = 0; k < 3; ++k) ydot[3 * i + k] = u[k];
  }
  ydot[strain_index()] = shear_rate;
  if (laws_.empty()) return;
  const ScopedTimer timer(time_.friction);
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t at, std::size_t) {
                 law.write_rates(y.subspan(at, law.dimension()), velocity, shear_rate,
                                 ydot.subspan(at, law.dimension()));
               });
  if (evaluation_ == Evaluation::main) {
    main_velocity_ = velocity;
    main_shear_rate_ = shear_rate;
  }
}

void SuspensionDynamics::switched_rates(std::span<const double> y, double step,
                                        std::vector<std::pair<std::size_t, double>>& rates) {
  rates.clear();
  if (main_velocity_.size() != 6 * static_cast<Eigen::Index>(particles_.size())) return;
  std::vector<std::pair<std::size_t, double>> law_rates;
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t at, std::size_t) {
                 law_rates.clear();
                 law.switched_rates(positions(y), strain(y), y.subspan(at, law.dimension()), step,
                                    main_velocity_, main_shear_rate_, balance_.translational_drag(),
                                    law_rates);
                 for (const auto& [index, rate] : law_rates) rates.emplace_back(at + index, rate);
               });
}

void SuspensionDynamics::roots(double, std::span<const double> y, std::span<double> g) {
  const ScopedTimer timer(time_.events);
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t at, std::size_t root) {
                 law.roots(positions(y), strain(y), y.subspan(at, law.dimension()),
                           g.subspan(root, law.root_count()));
               });
}

void SuspensionDynamics::root_directions(std::span<int> direction) const {
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t, std::size_t root) {
                 law.root_directions(direction.subspan(root, law.root_count()));
               });
}

void SuspensionDynamics::root_jumps(std::span<EventJump> jump) const {
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t, std::size_t root) {
                 law.root_jumps(jump.subspan(root, law.root_count()));
               });
}

EventJump SuspensionDynamics::on_roots(double, std::span<double> y, std::span<const int> which) {
  const ScopedTimer timer(time_.events);
  EventJump worst = EventJump::none;
  for_each_law(
      laws_, head_dimension(), [&](StatefulContactLaw& law, std::size_t at, std::size_t root) {
        const EventJump jump = law.on_roots(std::span<const double>(y).subspan(at, law.dimension()),
                                            which.subspan(root, law.root_count()));
        if (static_cast<int>(jump) > static_cast<int>(worst)) worst = jump;
      });
  return worst;
}

Observation SuspensionDynamics::observe(double t, std::span<const double> y, bool want_contacts) {
  evaluate(y, true);
  Observation o;
  o.time = t;
  o.strain = strain(y);
  o.shear_rate = balance_.shear_rate();
  o.particles = particles_.size();
  o.contacts = contributions_.contacts;
  o.contact_types = contact_types(particles_.labels());
  o.contacts_by_type = contributions_.contacts_by_type;
  o.largest_overlap = contributions_.largest_overlap;
  // Solvent: 2 eta0 E_inf with E_xz = E_zx = gamma_dot / 2 (M7, M1).
  const Mat3 e = o.shear_rate * unit_shear_strain();
  o.stress_parts.push_back({"solvent", 2.0 * units::eta0 * e / units::sigma0});
  const double scale = 1.0 / (box_.volume() * units::sigma0);
  for (std::size_t k = 0; k < pair_terms_.size(); ++k) {
    Mat3 part;
    TypedStressPart& typed = o.typed_stress_parts.emplace_back();
    typed.name = pair_terms_[k]->stress_part();
    if (pair_terms_[k]->has_pair_resistance()) {
      // -R_SU (U - U_inf) + R_SE : E (M7)
      part = stresslet_sum(k, balance_.velocity(), e, typed.by_type);
    } else {
      const Mat3& w = contributions_.virial[k];
      part = 0.5 * (w + w.transpose());
      for (std::size_t type = 0; type < kMostContactTypes; ++type) {
        const Mat3& wt = contributions_.virial_by_type[k][type];
        typed.by_type[type] = 0.5 * (wt + wt.transpose());
      }
    }
    for (Mat3& m : typed.by_type) m *= scale;
    o.stress_parts.push_back({typed.name, scale * part});
  }
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t at, std::size_t) {
                 const Mat3& w = law.virial();
                 o.stress_parts.push_back(
                     {std::string(law.stress_part()), scale * 0.5 * (w + w.transpose())});
                 law.observe(positions(y), o.strain, y.subspan(at, law.dimension()), o);
               });
  // The lubrication of the pairs that are frictional contacts, now that the laws named them.
  std::sort(o.frictional_pairs.begin(), o.frictional_pairs.end());
  if (has_friction())
    for (std::size_t k = 0; k < pair_terms_.size(); ++k)
      if (pair_terms_[k]->has_pair_resistance()) {
        stresslet_sum(k, balance_.velocity(), e, o.typed_stress_parts[k].frictional,
                      &o.frictional_pairs);
        for (Mat3& m : o.typed_stress_parts[k].frictional) m *= scale;
      }
  o.fabric_xz = contact_fabric_xz(y);
  o.total_stress = Mat3::Zero();
  for (const auto& part : o.stress_parts) o.total_stress += part.stress;
  if (want_contacts) o.contact_records = contact_records(y);
  return o;
}

ByType<double> SuspensionDynamics::contact_fabric_xz(std::span<const double> y) const {
  ByType<double> sum{}, count{};
  const auto r = positions(y);
  const LeesEdwardsBox::Images images = box_.images(strain(y));
  for (const NeighbourPair& p : neighbours_.pairs()) {
    const Vec3 d = images.separation(r[p.i], r[p.j]);
    const double distance = d.norm();
    if (!(distance < particles_.radius[p.i] + particles_.radius[p.j])) continue;
    const int type = contact_type(particles_.species[p.i], particles_.species[p.j]);
    sum[type] += d.x() * d.z() / (distance * distance);
    count[type] += 1.0;
  }
  for (std::size_t t = 0; t < sum.size(); ++t) sum[t] = count[t] > 0.0 ? sum[t] / count[t] : 0.0;
  return sum;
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
    c.normal_force = contact_spring_ ? contact_spring_->normal_force(gap) : 0.0;
    for_each_law(laws_, head_dimension(),
                 [&](const StatefulContactLaw& law, std::size_t at, std::size_t) {
                   law.describe(p, d.normalized(), y.subspan(at, law.dimension()), c);
                 });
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
  out.coordinates.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(head_dimension()));
  for_each_law(laws_, head_dimension(),
               [&](const StatefulContactLaw& law, std::size_t at, std::size_t) {
                 law.snapshot(y.subspan(at, law.dimension()), out);
               });
  out.time_split = time_;
  out.neighbour_builds = static_cast<long>(neighbour_builds());
  return out;
}

std::vector<double> SuspensionDynamics::restore(const DynamicsSnapshot& snapshot) {
  const std::size_t head = head_dimension();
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
  balance_.forget_history();
  main_velocity_.resize(0);
  time_ = snapshot.time_split;
  std::vector<double> slices;
  for (const auto& law : laws_) {
    const std::vector<double> slice = law->restore(r, strain(y), snapshot);
    slices.insert(slices.end(), slice.begin(), slice.end());
  }
  on_new_layout();
  y.insert(y.end(), slices.begin(), slices.end());
  return y;
}

}  // namespace thicken
