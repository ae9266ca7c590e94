#pragma once
// The shared pair driver: loops over the neighbour pairs once, builds each pair's geometry, asks
// every pair term for its force, applies Newton's third law, and accumulates the per-term virial
// sum r_ij (x) F_ij (M7) and the contact statistics. Written once, for every pair law.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "thicken/core/lees_edwards_box.hpp"
#include "thicken/core/vector.hpp"
#include "thicken/dynamics/observation.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/scene/particles.hpp"
#include "thicken/terms/interaction_term.hpp"
#include "thicken/terms/pair_hydrodynamics.hpp"

namespace thicken {

struct Contributions {
  std::vector<Vec3> force;   // non-hydrodynamic force on each particle, F*
  std::vector<Vec3> torque;  // non-hydrodynamic torque on each particle, F* a
  std::vector<Mat3>
      virial;  // per pair term: sum over pairs of r_ij (x) F_ij (not symmetrised, not / V)
  std::vector<PairHydrodynamics> hydrodynamics;   // pairs within range of a resistance term
  std::vector<std::uint32_t> hydrodynamics_term;  // index into pair_terms of each entry above
  std::size_t contacts = 0;                       // pairs with h < 0
  ByType<std::size_t> contacts_by_type{};         // by contact_type
  double largest_overlap = 0.0;                   // max over pairs of -h, 0 if none
  // Per pair term, the virial split by contact type: only when reset asked for it (an
  // observation), empty otherwise.
  std::vector<ByType<Mat3>> virial_by_type;
  // Scratch of accumulate_pair_forces: the listed pairs within reach (indices into its pairs)
  // and their separations.
  std::vector<std::uint32_t> within_reach;
  std::vector<Vec3> within_reach_separation;  // parallel to within_reach

  void reset(std::size_t particles, std::size_t pair_terms, bool split_virial_by_type = false);
};

struct PairInputs {
  std::span<const Vec3> position;  // any image (wrapped or not): separations use the box
  std::span<const double> radius;
  std::span<const Species> species;
  const LeesEdwardsBox* box = nullptr;
  double strain = 0.0;
};

// Accumulates into out (call out.reset first). When want_virial is false the virial is skipped.
// Resistance terms (lubrication) add their pair hydrodynamics instead of a force, unless
// skip_resistance (a Jacobian probe with the resistance frozen needs the forces only).
// reach_squared, if given, is NeighbourList::reach_squared(): pairs beyond it are skipped before
// any term is asked (most listed pairs, since the list has a skin).
void accumulate_pair_forces(std::span<const InteractionTerm* const> pair_terms,
                            std::span<const NeighbourPair> pairs, const PairInputs& in,
                            bool want_virial, Contributions& out, bool skip_resistance = false,
                            std::span<const double> reach_squared = {});

}  // namespace thicken
