#pragma once
// Critical-load friction (M5, M6) as the stateful part of the ODE system: the friction state and
// tangential spring of every pair that can come into contact before the next relayout.
//
// Each such pair owns a spring slot, three coordinates in this part's slice of the state (the
// slice after the centres and the strain). The slot layout changes only in relayout(), called
// between steps, which carries live springs over. Two root functions per slot locate the
// critical-load and Coulomb switches; on_roots() applies them.
//
// The normal force comes from the contact spring term (terms/contact_spring), the one source of
// k_n. The dynamics gives this part the centres r, the strain and the springs' slice of y; it
// adds the tangential forces to the pair forces before the force balance, and writes the spring
// rates from the balance's velocities.
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "thicken/core/vector.hpp"
#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/dynamics_snapshot.hpp"
#include "thicken/dynamics/observation.hpp"
#include "thicken/integrate/ode_system.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/scene/configuration.hpp"
#include "thicken/terms/clm_friction.hpp"
#include "thicken/terms/contact_spring.hpp"

namespace thicken {

class FrictionContacts {
 public:
  // The layout is built at the particles' positions and the strain; a contact at or above the
  // critical load there starts sticking with a relaxed spring (a configuration carries no
  // spring state). slot_skin: how far pairs beyond contact are taken into the layout.
  FrictionContacts(const FrictionParams& params, const ContactSpring& contact,
                   const Particles& particles, const LeesEdwardsBox& box, double strain,
                   double slot_skin);

  const CriticalLoadFriction& law() const { return law_; }
  // Springs in the state: three per slot. Root functions: two per slot.
  std::size_t dimension() const { return 3 * slots_.size(); }
  std::size_t root_count() const { return 2 * slots_.size(); }
  // The pairs owning slots, sorted.
  const std::vector<NeighbourPair>& slots() const { return slots_; }
  const FrictionEventCounts& events() const { return events_; }

  // True when a pair has moved past the given fraction of the slots' skin since the layout.
  bool layout_is_stale(std::span<const Vec3> r, double strain, double skin_fraction = 1.0) const {
    return slot_list_.needs_rebuild(r, strain, skin_fraction);
  }
  // A new layout at (r, strain): returns the springs in it, those of pairs in both layouts
  // carried over from springs (the old layout's slice).
  std::vector<double> relayout(std::span<const Vec3> r, double strain,
                               std::span<const double> springs);

  // Adds the tangential spring forces and torques of the frictional slots to out (rate
  // independent, so part of the contact forcing) and records their virial.
  void add_forces(std::span<const Vec3> r, double strain, std::span<const double> springs,
                  Contributions& out);
  // The virial sum of the last add_forces (not / V).
  const Mat3& virial() const { return virial_; }
  // d xi / dt of every slot (zero while frictionless) at the geometry of the last add_forces,
  // from the non-affine velocities (6 per particle) and the shear rate.
  void write_rates(std::span<const double> springs, const Eigen::VectorXd& velocity,
                   double shear_rate, std::span<double> rates) const;
  // The new spring rates of the last on_roots' friction-on and stick-to-slide switches, as
  // (index in the slice, rate), from the velocities of the last main evaluation. A new spring's
  // rate is its mean over a step of the given length (backward Euler); translational_drag is
  // each particle's Stokes drag coefficient.
  void switched_rates(std::span<const Vec3> r, double strain, std::span<const double> springs,
                      double step, const Eigen::VectorXd& velocity, double shear_rate,
                      std::span<const double> translational_drag,
                      std::vector<std::pair<std::size_t, double>>& rates) const;

  void roots(std::span<const Vec3> r, double strain, std::span<const double> springs,
             std::span<double> g) const;
  void root_directions(std::span<int> direction) const;
  void root_jumps(std::span<EventJump> jump) const;
  EventJump on_roots(std::span<const double> springs, std::span<const int> which);

  // A spring's natural size in the error test: factor times its length at the Coulomb limit of
  // the critical load.
  double spring_scale(double factor) const;
  // Counts the frictional and the sliding contacts at (r, strain) into o.
  void count_frictional(std::span<const Vec3> r, double strain, Observation& o) const;
  // The friction state and tangential force of contact c of pair p with unit normal n.
  void describe(const NeighbourPair& p, const Vec3& n, std::span<const double> springs,
                ContactRecord& c) const;

  // Checkpoints: the frictional contacts and their springs into out; restore() rebuilds the
  // layout at (r, strain) and returns the springs of the snapshot in it.
  void snapshot(std::span<const double> springs, DynamicsSnapshot& out) const;
  std::vector<double> restore(std::span<const Vec3> r, double strain,
                              const DynamicsSnapshot& snapshot);

 private:
  struct SlotGeometry {
    Vec3 separation;  // r_j - r_i, nearest image
    Vec3 normal;
    double distance = 0.0;
    double normal_force = 0.0;  // k_n overlap, 0 out of contact
  };
  SlotGeometry geometry(std::span<const Vec3> r, double strain, std::size_t slot) const;
  // A slot's spring coordinates are continuous through every switch: friction off leaves them
  // (frozen, no force), friction on anchors them, and the spring xi_t is their displacement from
  // the anchor. So no switch makes the state jump, and CVODE need not restart at any (M6).
  static Vec3 coordinates(std::span<const double> springs, std::size_t slot) {
    return Vec3(springs[3 * slot], springs[3 * slot + 1], springs[3 * slot + 2]);
  }
  Vec3 spring(std::span<const double> springs, std::size_t slot) const {
    return coordinates(springs, slot) - anchor_[slot];
  }
  Vec3 spring_rate(std::size_t slot, const SlotGeometry& g, std::span<const double> springs,
                   const Eigen::VectorXd& velocity, double shear_rate) const;
  void build(std::span<const Vec3> r, double strain);

  CriticalLoadFriction law_;
  const ContactSpring contact_;
  std::vector<double> radius_;
  std::vector<Species> species_;
  LeesEdwardsBox box_;
  NeighbourList slot_list_;           // pairs within contact reach (range 0) + skin
  std::vector<NeighbourPair> slots_;  // the pairs owning spring slots, sorted
  std::vector<FrictionState> state_;
  std::vector<Vec3> anchor_;        // each slot's spring coordinates at its last friction on
  std::vector<double> layout_gap_;  // each slot's surface gap when the layout was built
  FrictionEventCounts events_;
  // The switches of the last on_roots whose spring rate jumps (friction on, stick to slide).
  struct SwitchedSlot {
    std::size_t slot;
    bool switched_on;
  };
  std::vector<SwitchedSlot> switched_;
  // The share of a pair's Stokes mobility that a new spring relaxes with (switched_rates):
  // 0.1 and 0.3 took 1.7x fewer right-hand sides on the paper's N = 2000 scene at 10 sigma0,
  // 1 (Stokes drag alone) 1.3x (docs/performance.md).
  static constexpr double kSwitchOnMobilityShare = 0.3;
  std::vector<SlotGeometry> geometry_;  // of the frictional slots at the last add_forces
  Mat3 virial_ = Mat3::Zero();
};

}  // namespace thicken
