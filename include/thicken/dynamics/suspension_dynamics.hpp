#pragma once
// The overdamped suspension as an ODE system (M3, M6, M8). State
//   y = [unwrapped centres (3N) | strain | the stateful contact laws' slices],
//   dy/dt = [U from the force balance | gamma_dot | their rates].
// The stateful contact laws (dynamics/stateful_contact_law: the critical-load friction's springs,
// dynamics/friction_contacts) are composed without the dynamics knowing which: their layouts
// change only in new_layout(), called by the driver between steps, which makes the integrator
// restart with the new state; the root functions are theirs, in order.
//
// One right-hand side: keep the neighbour list valid for y (rebuild if the skin is used up; the
// list is a cache and the result does not depend on when it was built), evaluate the pair terms
// through the shared driver, add the friction forces, solve the force balance
// (dynamics/force_balance), write the rates. CVODE's Jacobian probes (jacobian_rhs) are the same
// evaluation in a probe mode (Evaluation), which the force balance and the pair loop read.
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/dynamics_snapshot.hpp"
#include "thicken/dynamics/force_balance.hpp"
#include "thicken/dynamics/friction_contacts.hpp"
#include "thicken/dynamics/observation.hpp"
#include "thicken/dynamics/resistance_solver.hpp"
#include "thicken/dynamics/stateful_contact_law.hpp"
#include "thicken/integrate/integrator_settings.hpp"
#include "thicken/integrate/ode_system.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/scene/configuration.hpp"
#include "thicken/scene/scene.hpp"
#include "thicken/terms/clm_friction.hpp"
#include "thicken/terms/interaction_term.hpp"

namespace thicken {

// The largest neighbour cutoff the dynamics of scene would use for spheres of these radii: of the
// pair list (a_i + a_j + the terms' range + skin) and, with friction, of the spring slots' list.
// The box edge must be at least twice it (NeighbourList::build), which a scene of generated
// particles can be checked against before any is placed.
double largest_neighbour_cutoff(const Scene& scene, const NeighbourSettings& neighbours,
                                std::span<const double> radii);

class SuspensionDynamics final : public OdeSystem {
 public:
  // The configuration fixes N, radii, species, the box and the initial time and strain.
  SuspensionDynamics(const Configuration& initial, const Scene& scene,
                     const NeighbourSettings& neighbours,
                     const ForceBalanceSettings& force_balance = {});
  // The same with the terms given directly (tests use terms of their own); the stateful
  // contact laws are made of stateful_terms (friction, acting on the contacts of the terms'
  // contact spring), the other parameters there are ignored.
  SuspensionDynamics(const Configuration& initial, const Control& control,
                     std::vector<std::unique_ptr<InteractionTerm>> terms,
                     const NeighbourSettings& neighbours,
                     const ForceBalanceSettings& force_balance = {},
                     const std::vector<TermParams>& stateful_terms = {});

  std::size_t dimension() const override;
  void rhs(double t, std::span<const double> y, std::span<double> ydot) override;
  // rhs with the force balance solved to force_balance.cg_probe_tolerance from the last main
  // solutions (which it leaves alone): CVODE's Jacobian probes.
  void jacobian_rhs(double t, std::span<const double> y, std::span<double> ydot) override;
  void component_scales(std::span<double> scale) const override;
  // A friction spring's natural size in the error test (FrictionContacts::set_spring_scale).
  void set_spring_scale(double factor) {
    if (friction_) friction_->set_spring_scale(factor);
  }
  // The fixed-step baseline's rule (LF-DEM's): dt = displacement / (the largest non-affine speed,
  // translational or a_i |Omega_i - Omega_inf|), and dt <= displacement / gamma_dot; lengths in a.
  double largest_step(std::span<const double> y, std::span<const double> ydot,
                      double displacement) const override;
  std::size_t root_count() const override;
  void roots(double t, std::span<const double> y, std::span<double> g) override;
  void root_directions(std::span<int> direction) const override;
  void root_jumps(std::span<EventJump> jump) const override;
  EventJump on_roots(double t, std::span<double> y, std::span<const int> which) override;
  // The new spring rates of the last on_roots' friction-on and stick-to-slide switches.
  void switched_rates(std::span<const double> y, double step,
                      std::vector<std::pair<std::size_t, double>>& rates) override;

  using EventCounts = FrictionEventCounts;
  // Friction events so far (all zero without friction).
  const EventCounts& events() const { return friction_ ? friction_->events() : no_events_; }
  using TimeSplit = DynamicsTimeSplit;
  const TimeSplit& time_split() const { return time_; }
  bool has_friction() const { return friction_ != nullptr; }
  // True when a law's layout must be rebuilt before the next step (half its skin used).
  bool needs_new_layout(std::span<const double> y) const override;
  // The state in the laws' new layouts built at y, carried over from y.
  std::vector<double> new_layout(std::span<const double> y) override;
  // What the last new_layout returned: the state it was given, in the layout now in use.
  const std::vector<double>& last_relayout_state() const { return last_relayout_state_; }

  std::vector<double> initial_state() const;

  // Checkpoints (io/checkpoint_file): snapshot() records what the state y at time t does not
  // hold; restore() continues from a snapshot taken by this scene's dynamics (in this process
  // or another) and returns the state to integrate from. restore() starts afresh: neighbour
  // list, spring-slot layout and the linear solver's warm start are rebuilt from the snapshot
  // alone, so a run restored in a new process continues exactly as one restored in place
  // (restart_at).
  DynamicsSnapshot snapshot(std::span<const double> y) const;
  std::vector<double> restore(const DynamicsSnapshot& snapshot);
  std::vector<double> restart_at(std::span<const double> y) { return restore(snapshot(y)); }

  // A fault for tests of the failure handling: from this strain on, every right-hand side
  // returns a NaN velocity (which the finite-value check then reports). Infinite: never.
  void inject_nan_from_strain(double strain) { nan_from_strain_ = strain; }
  std::size_t strain_index() const { return 3 * particles_.size(); }
  double strain(std::span<const double> y) const { return y[strain_index()]; }
  bool is_stress_controlled() const { return balance_.is_stress_controlled(); }
  // The next stage of a protocol: a new value of the same mode. Call restart_at after it.
  void set_control(const Control& control) { balance_.set_control(control); }

  // Stress by part, shear rate, contact statistics, largest overlap at (t, y); per-contact
  // records too when want_contacts.
  Observation observe(double t, std::span<const double> y, bool want_contacts = false);
  // Every pair in contact at y, with its forces and friction state.
  std::vector<ContactRecord> contact_records(std::span<const double> y) const;
  // The configuration at (t, y), positions wrapped into the box.
  Configuration configuration(double t, std::span<const double> y) const;

  const Particles& particles() const { return particles_; }
  const LeesEdwardsBox& box() const { return box_; }
  long neighbour_builds() const {
    return neighbour_builds_before_ + static_cast<long>(neighbours_.build_count());
  }
  bool has_resistance_terms() const { return balance_.has_pair_resistance(); }
  const ResistanceSolverStatistics* solver_statistics() const {
    return balance_.solver_statistics();
  }

 private:
  std::span<const Vec3> positions(std::span<const double> y) const;
  // Everything a right-hand side or an observation needs: forces, velocities, rate, stress parts.
  void evaluate(std::span<const double> y, bool want_stress);
  void write_rates(std::span<const double> y, std::span<double> ydot);
  // The xz part of the rate-independent virial sum (contact and spring terms, not / V).
  double contact_virial_xz() const;
  // The stresslet sum of term's pairs (M7), and into by_type its split by contact type; over the
  // pairs in *only (sorted) if given, else over all.
  Mat3 stresslet_sum(std::size_t term, const Eigen::VectorXd& velocity, const Mat3& e,
                     ByType<Mat3>& by_type, const std::vector<NeighbourPair>* only = nullptr) const;
  // <n_x n_z> over the contacts of each type at y (0 for a type with none).
  ByType<double> contact_fabric_xz(std::span<const double> y) const;
  // The centres and the strain; the laws' slices follow.
  std::size_t head_dimension() const { return 3 * particles_.size() + 1; }
  // Calls f(law, its slice's offset in y, its first root function) for each law, in order.
  template <class Laws, class F>
  static void for_each_law(Laws& laws, std::size_t head, F&& f);
  // The frozen probes' reach of their law's pairs, made again after each new layout.
  void on_new_layout();

  Particles particles_;  // radius and species used; positions are in the ODE state
  LeesEdwardsBox box_;
  double time0_;
  double strain0_;
  std::vector<std::unique_ptr<InteractionTerm>> terms_;
  std::vector<const InteractionTerm*> pair_terms_;
  // A frozen probe needs the forces of the terms without a pair resistance only (the contact
  // springs): their reach squared per listed pair, for the pair loop's screen, made again after
  // each neighbour build.
  const std::vector<double>& force_reach_squared();
  double force_reach_squared(double ai, double aj) const;
  void force_reach_squared(std::span<const NeighbourPair> pairs, std::vector<double>& out) const;
  std::vector<double> force_reach_squared_;
  // When no force term reaches beyond contact and a law tracks every pair that can touch, the
  // probes' pair loop runs over that law's pairs (their reach in probe_pairs_reach_squared_).
  bool force_terms_act_in_contact_only() const;
  const StatefulContactLaw* probe_pairs_law_ = nullptr;
  std::vector<double> probe_pairs_reach_squared_;
  std::size_t force_reach_build_ = 0;  // the build it belongs to (builds count from 1)
  NeighbourList neighbours_;
  ForceBalance balance_;
  Evaluation evaluation_ = Evaluation::main;  // jacobian_rhs sets a probe's for its evaluation

  // The contact spring among the terms (contact records' F_n), if any.
  const ContactSpring* contact_spring_ = nullptr;
  std::vector<std::unique_ptr<StatefulContactLaw>> laws_;
  // The critical-load friction among them (M5, M6; a friction term of mu > 0), for its counts.
  FrictionContacts* friction_ = nullptr;
  EventCounts no_events_;
  std::vector<double> last_relayout_state_;
  TimeSplit time_;
  // The velocities and shear rate of the last main evaluation (switched_rates).
  Eigen::VectorXd main_velocity_;
  double main_shear_rate_ = 0.0;
  long neighbour_builds_before_ = 0;  // by the dynamics a restored snapshot came from
  double nan_from_strain_ = std::numeric_limits<double>::infinity();
  // Scratch of one evaluation, reused: no allocation per right-hand side once sized.
  Contributions contributions_;
};

}  // namespace thicken
