#pragma once
// Verlet neighbour list over the periodic Lees-Edwards images (nanoflann k-d tree over the
// particles plus ghost images near the faces; nanoflann knows nothing of periodicity).
//
// A pair (i, j), i < j, is listed when the centre distance of the nearest images is below
// a_i + a_j + range(a_i, a_j) + skin, where range is the largest surface gap at which any term
// acts. The list stays valid (a superset of the interacting pairs) while
//   |gamma - gamma_build| * (largest cutoff a_i + a_j + range + skin)
//       + 2 max_i |nonaffine displacement_i|
// stays below the skin; needs_rebuild() checks exactly that.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "thicken/core/lees_edwards_box.hpp"
#include "thicken/core/vector.hpp"

namespace thicken {

struct NeighbourPair {
  std::uint32_t i;
  std::uint32_t j;  // i < j
  friend bool operator==(const NeighbourPair&, const NeighbourPair&) = default;
  friend auto operator<=>(const NeighbourPair&, const NeighbourPair&) = default;
};

struct NeighbourSettings {
  double skin = 1.0;  // extra centre distance listed beyond the interaction range, in a, > 0
  // The same for the tangential-spring slots (pairs in contact, plus this): every slot carries
  // three state components, so a small skin keeps CVODE's vectors short, at the price of more
  // relayouts (each a restart). 0.2 a measured 5-12 % faster than 1 a (docs/performance.md).
  double slot_skin = 0.2;
};

// Largest surface gap h at which a pair of radii (a_i, a_j) interacts; 0 for contact only.
using PairRange = std::function<double(double, double)>;

// Pair cutoffs a_i + a_j + range(a_i, a_j) + skin evaluated once per pair of distinct radii, so
// that each particle searches only as far as its own radius needs.
struct NeighbourCutoffs {
  std::vector<double> radii;   // distinct radii, sorted
  std::vector<double> search;  // per distinct radius a: max over b of cutoff(a, b)
  double largest = 0.0;
  double search_radius(double a) const;
};

class NeighbourList {
 public:
  NeighbourList(NeighbourSettings settings, PairRange range);

  // The largest pair cutoff a_i + a_j + range + skin over the given radii: build needs a box edge
  // of at least twice it. A scene can be checked against it before any particle exists.
  static double largest_cutoff(std::span<const double> radius, const PairRange& range, double skin);

  // Rebuilds from scratch. positions may be unwrapped (they are wrapped internally at strain);
  // needs_rebuild must then be given positions in the same (unwrapped) form.
  // Throws InputError if the box is too small for the cutoff (minimum image not unique).
  void build(std::span<const Vec3> positions, std::span<const double> radius,
             const LeesEdwardsBox& box, double strain);

  // True when the list may have missed a pair since the last build (see the header comment), or,
  // with skin_fraction < 1, when more than that fraction of the skin is used up.
  bool needs_rebuild(std::span<const Vec3> positions, double strain,
                     double skin_fraction = 1.0) const;

  // A bound on how far the centre distance of any listed pair has moved since the build:
  // 2 max |nonaffine displacement| + |dgamma| (largest cutoff), the affine part of a pair's
  // separation being dgamma dz e_x with |dz| below the cutoff.
  double largest_pair_drift(std::span<const Vec3> positions, double strain) const;

  // Sorted by (i, j).
  const std::vector<NeighbourPair>& pairs() const { return pairs_; }
  // For each pair, (a_i + a_j + range(a_i, a_j))^2: beyond this squared centre distance no term
  // acts on it, which a force loop can tell without a square root or a call of range.
  const std::vector<double>& reach_squared() const { return reach_squared_; }
  std::size_t build_count() const { return builds_; }
  const NeighbourSettings& settings() const { return settings_; }

 private:
  // max_i |nonaffine displacement of i since the build|^2, or a value >= stop_at once one is.
  double largest_nonaffine_squared(std::span<const Vec3> positions, double dstrain,
                                   double stop_at) const;

  NeighbourSettings settings_;
  PairRange range_;
  std::vector<NeighbourPair> pairs_;
  std::vector<double> reach_squared_;  // parallel to pairs_
  std::vector<Vec3> built_positions_;  // as given to build (unwrapped)
  double built_strain_ = 0.0;
  double largest_cutoff_ = 0.0;  // largest a_i + a_j + range + skin over radius pairs
  double box_edge_ = 0.0;
  std::size_t builds_ = 0;
  NeighbourCutoffs cutoffs_;          // for cutoff_radii_ and cutoff_skin_
  std::vector<double> cutoff_radii_;  // the radii cutoffs_ were made for, per particle
  double cutoff_skin_ = -1.0;
};

// O(N^2) reference: every pair whose nearest-image centre distance is below
// a_i + a_j + range(a_i, a_j) + skin, sorted. The test oracle for NeighbourList.
std::vector<NeighbourPair> brute_force_pairs(std::span<const Vec3> positions,
                                             std::span<const double> radius,
                                             const LeesEdwardsBox& box, double strain,
                                             const PairRange& range, double skin);

}  // namespace thicken
