#pragma once
// Critical-load friction (M5, M6) as a stateful contact law (dynamics/stateful_contact_law): the
// friction state and tangential spring of every pair that can come into contact before the next
// relayout.
//
// Each such pair owns a spring slot, three coordinates in this part's slice of the state (the
// slice after the centres and the strain). The slot layout changes only in relayout(), called
// between steps, which carries live springs over. Two root functions per slot locate the
// critical-load and Coulomb switches; on_roots() applies them.
//
// The normal force comes from the contact spring term (terms/contact_spring), the one source of
// k_n.
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "thicken/core/vector.hpp"
#include "thicken/dynamics/stateful_contact_law.hpp"
#include "thicken/integrate/integrator_settings.hpp"
#include "thicken/scene/configuration.hpp"
#include "thicken/terms/clm_friction.hpp"
#include "thicken/terms/contact_spring.hpp"

namespace thicken {

class FrictionContacts final : public StatefulContactLaw {
 public:
  // The layout is built at the particles' positions and the strain; a contact at or above the
  // critical load there starts sticking with a relaxed spring (a configuration carries no
  // spring state). slot_skin: how far pairs beyond contact are taken into the layout.
  FrictionContacts(const FrictionParams& params, const ContactSpring& contact,
                   const Particles& particles, const LeesEdwardsBox& box, double strain,
                   double slot_skin);

  const CriticalLoadFriction& law() const { return law_; }
  const FrictionEventCounts& events() const { return events_; }
  // A spring's natural size in the error test, in units of its length at the Coulomb limit of
  // the critical load (IntegratorSettings::spring_scale).
  void set_spring_scale(double factor) { spring_scale_ = factor; }

  // Springs in the state: three per slot. Root functions: two per slot.
  std::size_t dimension() const override { return 3 * slots_.size(); }
  std::size_t root_count() const override { return 2 * slots_.size(); }
  std::string_view stress_part() const override { return "contact_tangential"; }
  bool layout_is_stale(std::span<const Vec3> r, double strain,
                       double skin_fraction) const override {
    return slot_list_.needs_rebuild(r, strain, skin_fraction);
  }
  // Springs of pairs in both layouts are carried over; a new pair starts frictionless.
  std::vector<double> relayout(std::span<const Vec3> r, double strain,
                               std::span<const double> springs) override;
  // Every pair within contact reach plus the skin owns a slot.
  std::span<const NeighbourPair> contact_pairs() const override { return slots_; }

  // The tangential spring forces and torques of the frictional slots.
  void add_forces(std::span<const Vec3> r, double strain, std::span<const double> springs,
                  Contributions& out) override;
  const Mat3& virial() const override { return virial_; }
  // d xi / dt of every slot (zero while frictionless).
  void write_rates(std::span<const double> springs, const Eigen::VectorXd& velocity,
                   double shear_rate, std::span<double> rates) const override;
  // The springs of the last on_roots' friction-on and stick-to-slide switches. A new spring's
  // rate is its mean over a step of the given length (backward Euler).
  void switched_rates(std::span<const Vec3> r, double strain, std::span<const double> springs,
                      double step, const Eigen::VectorXd& velocity, double shear_rate,
                      std::span<const double> translational_drag,
                      std::vector<std::pair<std::size_t, double>>& rates) const override;

  // Per slot: the critical-load switch, then the Coulomb switch.
  void roots(std::span<const Vec3> r, double strain, std::span<const double> springs,
             std::span<double> g) const override;
  void root_directions(std::span<int> direction) const override;
  void root_jumps(std::span<EventJump> jump) const override;
  EventJump on_roots(std::span<const double> springs, std::span<const int> which) override;
  void component_scales(std::span<double> scale) const override;
  // IntegratorSettings::position_scale overlaps F*/k_n.
  double position_scale_bound() const override;

  // The frictional and the sliding contacts by type, their tangential stress by type, and the
  // frictional contacts' share of the normal contact stress (M9).
  void observe(std::span<const Vec3> r, double strain, std::span<const double> springs,
               Observation& o) const override;
  // The friction state and tangential force.
  void describe(const NeighbourPair& p, const Vec3& n, std::span<const double> springs,
                ContactRecord& c) const override;

  // The frictional contacts and their springs, and the event counts.
  void snapshot(std::span<const double> springs, DynamicsSnapshot& out) const override;
  std::vector<double> restore(std::span<const Vec3> r, double strain,
                              const DynamicsSnapshot& snapshot) override;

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
  double spring_scale_ = IntegratorSettings::spring_scale;
};

}  // namespace thicken
