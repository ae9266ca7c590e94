#pragma once
// A contact law with state of its own in the ODE system: a slice of y after the centres and the
// strain, root functions for its switches, and a layout of the pairs it tracks that changes only
// between steps. The critical-load friction (dynamics/friction_contacts) is one.
//
// The dynamics (dynamics/suspension_dynamics) composes any number of them without knowing which:
// it hands each its slice of y and of dy/dt, its range of root functions, the centres r and the
// strain, and adds each one's forces to the pair forces before the force balance. To add one
// (rolling resistance, say): implement this interface in a class of its own, construct it in
// make_stateful_contact_laws (dynamics/stateful_contact_laws.cpp) from its scene parameters, and
// give DynamicsSnapshot and io/checkpoint_file the state it must carry through a checkpoint.
// Nothing in the ODE system changes.
#include <limits>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "thicken/core/vector.hpp"
#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/dynamics_snapshot.hpp"
#include "thicken/dynamics/observation.hpp"
#include "thicken/integrate/ode_system.hpp"
#include "thicken/neighbours/neighbour_list.hpp"

namespace thicken {

class StatefulContactLaw {
 public:
  virtual ~StatefulContactLaw() = default;

  // Its coordinates in the state, and its root functions, in the current layout.
  virtual std::size_t dimension() const = 0;
  virtual std::size_t root_count() const = 0;
  // The name of its part of the stress (Observation::stress_parts).
  virtual std::string_view stress_part() const = 0;

  // True when a pair has moved past the given fraction of the layout's skin: the layout must be
  // rebuilt (at 1, a trial state it cannot describe).
  virtual bool layout_is_stale(std::span<const Vec3> r, double strain,
                               double skin_fraction) const = 0;
  // A new layout at (r, strain): returns its slice of the state in it, carried over from state
  // (the old layout's slice).
  virtual std::vector<double> relayout(std::span<const Vec3> r, double strain,
                                       std::span<const double> state) = 0;
  // If the pairs it tracks include every pair that can touch before the next layout: those
  // pairs, sorted (the frozen probes then sum the contact forces over them). Empty otherwise.
  virtual std::span<const NeighbourPair> contact_pairs() const { return {}; }

  // Adds its forces and torques (rate independent: part of the contact forcing) to out, and
  // keeps their virial sum (not / V) for virial().
  virtual void add_forces(std::span<const Vec3> r, double strain, std::span<const double> state,
                          Contributions& out) = 0;
  virtual const Mat3& virial() const = 0;
  // The rates of its slice at the last add_forces, from the non-affine velocities (6 per
  // particle) and the shear rate of the force balance.
  virtual void write_rates(std::span<const double> state, const Eigen::VectorXd& velocity,
                           double shear_rate, std::span<double> rates) const = 0;
  // The new rates, as (index in its slice, rate), of the coordinates whose rate the last
  // on_roots made jump, from the last main evaluation's velocities (OdeSystem::switched_rates).
  virtual void switched_rates(std::span<const Vec3> r, double strain, std::span<const double> state,
                              double step, const Eigen::VectorXd& velocity, double shear_rate,
                              std::span<const double> translational_drag,
                              std::vector<std::pair<std::size_t, double>>& rates) const = 0;

  // Its root functions, their directions and jumps, and the switches at the located roots
  // (OdeSystem); on_roots may not change the state.
  virtual void roots(std::span<const Vec3> r, double strain, std::span<const double> state,
                     std::span<double> g) const = 0;
  virtual void root_directions(std::span<int> direction) const = 0;
  virtual void root_jumps(std::span<EventJump> jump) const = 0;
  virtual EventJump on_roots(std::span<const double> state, std::span<const int> which) = 0;
  // The natural size of each coordinate of its slice in the error test.
  virtual void component_scales(std::span<double> scale) const = 0;
  // The largest natural size of a particle's position in the error test that resolves its
  // switches (infinite: the law asks nothing of the positions).
  virtual double position_scale_bound() const { return std::numeric_limits<double>::infinity(); }

  // Its counts at (r, strain) into o, its stress part split by contact type
  // (o.typed_stress_parts; its total comes from virial()), and its shares of the other parts
  // there.
  virtual void observe(std::span<const Vec3> r, double strain, std::span<const double> state,
                       Observation& o) const = 0;
  // Its state of contact c of pair p with unit normal n.
  virtual void describe(const NeighbourPair& p, const Vec3& n, std::span<const double> state,
                        ContactRecord& c) const = 0;

  // Checkpoints: what its slice does not hold into out; restore() rebuilds the layout at
  // (r, strain) and returns its slice.
  virtual void snapshot(std::span<const double> state, DynamicsSnapshot& out) const = 0;
  virtual std::vector<double> restore(std::span<const Vec3> r, double strain,
                                      const DynamicsSnapshot& snapshot) = 0;
};

}  // namespace thicken
