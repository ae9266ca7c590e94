#include "thicken/dynamics/friction_contacts.hpp"

#include <algorithm>
#include <string>

#include "thicken/core/error.hpp"
#include "thicken/core/units.hpp"

namespace thicken {

FrictionContacts::FrictionContacts(const FrictionParams& params, const ContactSpring& contact,
                                   const Particles& particles, const LeesEdwardsBox& box,
                                   double strain, double slot_skin)
    : law_(params, contact.params().normal_stiffness),
      contact_(contact),
      radius_(particles.radius.begin(), particles.radius.end()),
      species_(particles.species.begin(), particles.species.end()),
      box_(box),
      slot_list_(NeighbourSettings{slot_skin, slot_skin}, [](double, double) { return 0.0; }) {
  build(particles.position, strain);
  state_.assign(slots_.size(), FrictionState::frictionless);
  for (std::size_t k = 0; k < slots_.size(); ++k)
    if (law_.switch_on_function(geometry(particles.position, strain, k).normal_force) >= 0.0)
      state_[k] = FrictionState::sticking;
}

void FrictionContacts::build(std::span<const Vec3> r, double strain) {
  slot_list_.build(r, radius_, box_, strain);
  slots_ = slot_list_.pairs();
  // A new layout restarts the integrator: springs are written relative to a zero anchor.
  anchor_.assign(slots_.size(), Vec3::Zero());
  layout_gap_.resize(slots_.size());
  for (std::size_t k = 0; k < slots_.size(); ++k)
    layout_gap_[k] =
        geometry(r, strain, k).distance - (radius_[slots_[k].i] + radius_[slots_[k].j]);
}

std::vector<double> FrictionContacts::relayout(std::span<const Vec3> r, double strain,
                                               std::span<const double> springs) {
  const std::vector<NeighbourPair> old_slots = slots_;
  const std::vector<FrictionState> old_state = state_;
  const std::vector<Vec3> old_anchor = anchor_;
  build(r, strain);
  std::vector<double> out(dimension(), 0.0);
  state_.assign(slots_.size(), FrictionState::frictionless);
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const auto it = std::lower_bound(old_slots.begin(), old_slots.end(), slots_[k]);
    if (it == old_slots.end() || *it != slots_[k]) continue;
    const auto old = static_cast<std::size_t>(it - old_slots.begin());
    state_[k] = old_state[old];
    if (state_[k] == FrictionState::frictionless) continue;  // its coordinates start at 0
    const Vec3 xi = coordinates(springs, old) - old_anchor[old];
    for (int c = 0; c < 3; ++c) out[3 * k + static_cast<std::size_t>(c)] = xi[c];
  }
  // A live spring whose pair left the layout would be lost: the half-skin rule prevents it.
  for (std::size_t old = 0; old < old_slots.size(); ++old)
    if (old_state[old] != FrictionState::frictionless &&
        !std::binary_search(slots_.begin(), slots_.end(), old_slots[old]))
      throw Error("relayout: the frictional contact (" + std::to_string(old_slots[old].i) + ", " +
                  std::to_string(old_slots[old].j) + ") is not in the new spring layout");
  ++events_.relayouts;
  return out;
}

FrictionContacts::SlotGeometry FrictionContacts::geometry(std::span<const Vec3> r, double strain,
                                                          std::size_t slot) const {
  const NeighbourPair& p = slots_[slot];
  SlotGeometry g;
  g.separation = box_.separation(r[p.i], r[p.j], strain);
  g.distance = g.separation.norm();
  g.normal = g.separation / g.distance;
  g.normal_force = contact_.normal_force(g.distance - (radius_[p.i] + radius_[p.j]));
  return g;
}

// F_t on i, -F_t on j, torques a_i n x F_t and a_j n x F_t (M5).
void FrictionContacts::add_forces(std::span<const Vec3> r, double strain,
                                  std::span<const double> springs, Contributions& out) {
  virial_.setZero();
  geometry_.resize(slots_.size());
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (state_[k] == FrictionState::frictionless) continue;
    const SlotGeometry g = geometry(r, strain, k);
    geometry_[k] = g;
    Vec3 xi = spring(springs, k);
    xi -= xi.dot(g.normal) * g.normal;  // the tangential part only
    const Vec3 ft = law_.tangential_force(xi, g.normal_force);
    const NeighbourPair& p = slots_[k];
    out.force[p.i] += ft;
    out.force[p.j] -= ft;
    out.torque[p.i] += radius_[p.i] * g.normal.cross(ft);
    out.torque[p.j] += radius_[p.j] * g.normal.cross(ft);
    virial_.noalias() += g.separation * ft.transpose();
  }
}

void FrictionContacts::write_rates(std::span<const double> springs, const Eigen::VectorXd& velocity,
                                   double shear_rate, std::span<double> rates) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const Vec3 rate = state_[k] == FrictionState::frictionless
                          ? Vec3::Zero()
                          : spring_rate(k, geometry_[k], springs, velocity, shear_rate);
    for (int c = 0; c < 3; ++c) rates[3 * k + static_cast<std::size_t>(c)] = rate[c];
  }
}

Vec3 FrictionContacts::spring_rate(std::size_t k, const SlotGeometry& g,
                                   std::span<const double> springs, const Eigen::VectorXd& velocity,
                                   double shear_rate) const {
  const Vec3 vorticity(0.0, 0.5 * shear_rate, 0.0);  // Omega_inf (M1)
  const NeighbourPair& p = slots_[k];
  // Relative velocity of j's image: the affine part is gamma_dot d_z e_x exactly (M1).
  const Vec3 relative = Vec3(shear_rate * g.separation.z(), 0.0, 0.0) +
                        velocity.segment<3>(6 * p.j) - velocity.segment<3>(6 * p.i);
  const Vec3 omega_i = vorticity + velocity.segment<3>(6 * p.i + 3);
  const Vec3 omega_j = vorticity + velocity.segment<3>(6 * p.j + 3);
  // Relative tangential surface velocity u_t (M5).
  Vec3 surface = relative - (radius_[p.i] * omega_i + radius_[p.j] * omega_j).cross(g.normal);
  surface -= surface.dot(g.normal) * g.normal;
  const Vec3 n_dot = (relative - relative.dot(g.normal) * g.normal) / g.distance;
  const double fn_dot =
      g.normal_force > 0.0 ? -contact_.params().normal_stiffness * relative.dot(g.normal) : 0.0;
  return law_.spring_rate(state_[k], spring(springs, k), g.normal, n_dot, surface, g.normal_force,
                          fn_dot);
}

void FrictionContacts::switched_rates(std::span<const Vec3> r, double strain,
                                      std::span<const double> springs, double step,
                                      const Eigen::VectorXd& velocity, double shear_rate,
                                      std::span<const double> translational_drag,
                                      std::vector<std::pair<std::size_t, double>>& rates) const {
  for (const SwitchedSlot& s : switched_) {
    // At a switch the forces are continuous (F_t starts at zero, or stays at the Coulomb limit),
    // so the last main evaluation's velocities hold on both sides and give the new rate exactly.
    Vec3 rate = spring_rate(s.slot, geometry(r, strain, s.slot), springs, velocity, shear_rate);
    if (s.switched_on) {
      // A new spring relaxes towards its sticking stretch at lambda = k_t times the contact's
      // relative tangential mobility, often within the step: the mean rate over the step is
      // then that of backward Euler, rate / (1 + step lambda). The mobility is a share of the
      // pair's Stokes mobility (lubrication and the contact network resist the rest).
      const NeighbourPair& p = slots_[s.slot];
      const double lambda = kSwitchOnMobilityShare * law_.tangential_stiffness() *
                            (1.0 / translational_drag[p.i] + 1.0 / translational_drag[p.j]);
      rate /= 1.0 + step * lambda;
    }
    for (std::size_t c = 0; c < 3; ++c) rates.emplace_back(3 * s.slot + c, rate[c]);
  }
}

void FrictionContacts::roots(std::span<const Vec3> r, double strain,
                             std::span<const double> springs, std::span<double> g) const {
  // A frictionless slot whose gap at the layout exceeds every pair's drift since is still out of
  // contact: F_n = 0 and its functions are known without its geometry (most slots, most of the
  // time; the values are exactly those of the full evaluation).
  const double drift = slot_list_.largest_pair_drift(r, strain);
  const double off_value = law_.switch_on_function(0.0);
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (state_[k] == FrictionState::frictionless && layout_gap_[k] > drift) {
      g[2 * k] = off_value;
      g[2 * k + 1] = -1.0;
      continue;
    }
    const double fn = geometry(r, strain, k).normal_force;
    const double length = spring(springs, k).norm();
    switch (state_[k]) {
      case FrictionState::frictionless:
        g[2 * k] = law_.switch_on_function(fn);
        g[2 * k + 1] = -1.0;
        break;
      case FrictionState::sticking:
        g[2 * k] = law_.switch_off_function(fn);
        g[2 * k + 1] = law_.slip_function(length, fn);
        break;
      case FrictionState::sliding:
        g[2 * k] = law_.switch_off_function(fn);
        g[2 * k + 1] = law_.stick_function(length, fn);
        break;
    }
  }
}

void FrictionContacts::root_directions(std::span<int> direction) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const FrictionState s = state_[k];
    direction[2 * k] = s == FrictionState::frictionless ? +1 : -1;
    // A frictionless slot's Coulomb function is -1: watched upwards, it never fires.
    direction[2 * k + 1] = s == FrictionState::sliding ? -1 : +1;
  }
}

void FrictionContacts::root_jumps(std::span<EventJump> jump) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const FrictionState s = state_[k];
    // On: the spring's rate jumps; off: F_t drops to zero, the spring's coordinates stay.
    jump[2 * k] = s == FrictionState::frictionless ? EventJump::rate : EventJump::force;
    // Slip drops the outward rate; re-sticking is smooth.
    jump[2 * k + 1] = s == FrictionState::sticking ? EventJump::rate : EventJump::none;
  }
}

EventJump FrictionContacts::on_roots(std::span<const double> springs, std::span<const int> which) {
  EventJump jump = EventJump::none;
  switched_.clear();
  auto worst = [&jump](EventJump j) {
    if (static_cast<int>(j) > static_cast<int>(jump)) jump = j;
  };
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    FrictionState& s = state_[k];
    if (which[2 * k] != 0) {
      if (s == FrictionState::frictionless) {
        // Friction on: the spring starts at zero (anchored where its coordinates are), sticking,
        // so F_t is continuous; its rate is not. (Under the mu (F_n - F*) bound the limit is zero
        // here too; the slip function's offset makes the first slip a clean upward crossing.)
        s = FrictionState::sticking;
        anchor_[k] = coordinates(springs, k);
        switched_.push_back({k, true});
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
        switched_.push_back({k, false});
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

// A spring is accurate relative to (a multiple of) its length at the Coulomb limit of the critical
// load.
void FrictionContacts::component_scales(std::span<double> scale) const {
  const double length =
      spring_scale_ *
      std::max(law_.coulomb_limit(law_.critical_load()), law_.params().mu * law_.critical_load()) /
      law_.tangential_stiffness();
  std::fill(scale.begin(), scale.end(), length);
}

double FrictionContacts::position_scale_bound() const {
  return IntegratorSettings::position_scale * law_.critical_load() /
         contact_.params().normal_stiffness;
}

void FrictionContacts::observe(std::span<const Vec3> r, double strain,
                               std::span<const double> springs, Observation& o) const {
  o.has_friction = true;
  const double scale = 1.0 / (box_.volume() * units::sigma0);
  TypedStressPart tangential{std::string(stress_part())};
  // The contact spring's stress part, whose frictional share this adds (M7: r_ij (x) F_ij).
  TypedStressPart* normal = nullptr;
  for (auto& part : o.typed_stress_parts)
    if (part.name == contact_.stress_part()) normal = &part;
  auto symmetric = [scale](const Mat3& w) -> Mat3 { return scale * 0.5 * (w + w.transpose()); };
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (state_[k] == FrictionState::frictionless) continue;
    const NeighbourPair& p = slots_[k];
    const SlotGeometry g = geometry(r, strain, k);
    if (!(g.normal_force > 0.0)) continue;  // only contacts count (M9)
    const int type = contact_type(species_[p.i], species_[p.j]);
    ++o.frictional_by_type[type];
    if (state_[k] == FrictionState::sliding) ++o.sliding;
    o.frictional_pairs.push_back(p);
    Vec3 xi = spring(springs, k);
    xi -= xi.dot(g.normal) * g.normal;
    tangential.by_type[type] +=
        symmetric(g.separation * law_.tangential_force(xi, g.normal_force).transpose());
    if (normal) {
      PairGeometry pair;
      pair.i = p.i;
      pair.j = p.j;
      pair.separation = g.separation;
      pair.distance = g.distance;
      pair.normal = g.normal;
      pair.radius_i = radius_[p.i];
      pair.radius_j = radius_[p.j];
      pair.gap = g.distance - (radius_[p.i] + radius_[p.j]);
      pair.species_i = species_[p.i];
      pair.species_j = species_[p.j];
      PairForce f;
      contact_.add_pair_force(pair, f);
      normal->frictional[type] += symmetric(g.separation * f.force_on_i.transpose());
    }
  }
  tangential.frictional = tangential.by_type;  // a tangential force is a frictional contact's
  tangential.wholly_frictional = true;
  o.typed_stress_parts.push_back(std::move(tangential));
}

void FrictionContacts::describe(const NeighbourPair& p, const Vec3& n,
                                std::span<const double> springs, ContactRecord& c) const {
  const auto it = std::lower_bound(slots_.begin(), slots_.end(), p);
  if (it == slots_.end() || *it != p) return;
  const auto k = static_cast<std::size_t>(it - slots_.begin());
  c.state = state_[k];
  if (c.state == FrictionState::frictionless) return;
  Vec3 xi = spring(springs, k);
  xi -= xi.dot(n) * n;
  c.tangential_force = law_.tangential_force(xi, c.normal_force);
}

void FrictionContacts::snapshot(std::span<const double> springs, DynamicsSnapshot& out) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (state_[k] == FrictionState::frictionless) continue;
    out.frictional_pairs.push_back(slots_[k]);
    out.frictional_states.push_back(state_[k]);
    const Vec3 xi = spring(springs, k);
    out.springs.insert(out.springs.end(), {xi.x(), xi.y(), xi.z()});
  }
  out.events = events_;
}

std::vector<double> FrictionContacts::restore(std::span<const Vec3> r, double strain,
                                              const DynamicsSnapshot& snapshot) {
  switched_.clear();
  events_ = snapshot.events;
  build(r, strain);
  state_.assign(slots_.size(), FrictionState::frictionless);
  std::vector<double> springs(dimension(), 0.0);
  for (std::size_t c = 0; c < snapshot.frictional_pairs.size(); ++c) {
    const NeighbourPair& p = snapshot.frictional_pairs[c];
    const auto it = std::lower_bound(slots_.begin(), slots_.end(), p);
    if (p.i >= p.j || p.j >= radius_.size() || it == slots_.end() || *it != p)
      throw InputError("checkpoint: frictional contact",
                       "(" + std::to_string(p.i) + ", " + std::to_string(p.j) + ")",
                       "a pair of particles within contact reach in the checkpoint's state");
    const auto k = static_cast<std::size_t>(it - slots_.begin());
    if (snapshot.frictional_states[c] == FrictionState::frictionless)
      throw InputError("checkpoint: friction state", "frictionless", "sticking or sliding");
    state_[k] = snapshot.frictional_states[c];
    for (std::size_t d = 0; d < 3; ++d) springs[3 * k + d] = snapshot.springs[3 * c + d];
  }
  return springs;
}

}  // namespace thicken
