#pragma once
// A snapshot of what can be measured on one state: stress by part, contacts, overlaps.
// Computed from (t, y) only; rheology turns it into viscosities and averages.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "thicken/core/vector.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/scene/particles.hpp"
#include "thicken/terms/clm_friction.hpp"

namespace thicken {

struct StressPart {
  std::string name;  // "solvent", "contact_normal", ...
  Mat3 stress;       // symmetric, in sigma0 units
};

// Per contact type (particles.hpp contact_type), the first Observation::contact_types in use.
template <class T>
using ByType = std::array<T, kMostContactTypes>;

// Zero stresses for every type (an Eigen matrix is not zeroed by {}).
inline ByType<Mat3> zero_stress_by_type() {
  ByType<Mat3> zero;
  zero.fill(Mat3::Zero());
  return zero;
}

// A pair part of the stress split by contact type (M9): by_type sums to the part's stress, and
// frictional is the share of each type's from the pairs that are frictional contacts (for the
// tangential part, all of it).
struct TypedStressPart {
  std::string name;  // as in stress_parts: "contact_normal", "lubrication", ...
  ByType<Mat3> by_type = zero_stress_by_type();     // 11, 12, ... (contact_type), sigma0 units
  ByType<Mat3> frictional = zero_stress_by_type();  // the same from frictional contacts only
  bool wholly_frictional = false;                   // frictional is by_type (the tangential part)
};

// One contact, for per-contact output (io/contact_file).
struct ContactRecord {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  int type = 0;                          // contact_type: 0 = 11, 1 = 12, 2 = 22, ...
  double gap = 0.0;                      // h < 0, in a
  double normal_force = 0.0;             // F_n = k_n overlap, in F*
  Vec3 tangential_force = Vec3::Zero();  // on i, in F*
  FrictionState state = FrictionState::frictionless;
};

struct Observation {
  double time = 0.0;                     // t*
  double strain = 0.0;                   // accumulated gamma
  double shear_rate = 0.0;               // 1/t*
  std::vector<StressPart> stress_parts;  // solvent first; they sum to total_stress
  Mat3 total_stress = Mat3::Zero();      // sigma0 units
  std::size_t particles = 0;
  std::size_t contacts = 0;                         // pairs with h < 0
  int contact_types = 3;                            // of the particles' labels (Particles::labels)
  ByType<std::size_t> contacts_by_type{};           // 11, 12, 22, ... (particles.hpp contact_type)
  bool has_friction = false;                        // the counts below are meaningful
  ByType<std::size_t> frictional_by_type{};         // frictional contacts (F_n >= F*) by type
  std::size_t sliding = 0;                          // frictional contacts on the Coulomb limit
  double largest_overlap = 0.0;                     // in a
  std::vector<TypedStressPart> typed_stress_parts;  // the pair parts of stress_parts, by type
  ByType<double> fabric_xz{};                       // <n_x n_z> over each type's contacts (0: none)
  std::vector<NeighbourPair> frictional_pairs;      // the frictional contacts, sorted
  std::vector<ContactRecord> contact_records;       // filled only on request
};

}  // namespace thicken
