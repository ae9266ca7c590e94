#pragma once
// Geometry of one neighbour pair, computed once by the shared pair driver (dynamics/contributions)
// and handed to every pair term.
#include <cstdint>

#include "thicken/core/vector.hpp"
#include "thicken/scene/particles.hpp"

namespace thicken {

struct PairGeometry {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  Vec3 separation = Vec3::Zero();  // r_j - r_i, nearest Lees-Edwards image (M2)
  double distance = 0.0;           // |r_j - r_i|
  Vec3 normal = Vec3::Zero();      // unit vector from i to j
  double gap = 0.0;                // h = distance - (a_i + a_j); contact when h < 0 (M2)
  double radius_i = 0.0;
  double radius_j = 0.0;
  Species species_i = Species::small;
  Species species_j = Species::small;

  double overlap() const { return -gap; }
  // Reduced gap s = 2h / (a_i + a_j) (M2).
  double reduced_gap() const { return 2.0 * gap / (radius_i + radius_j); }
};

// What a pair term adds: the force on i (j gets the opposite, Newton's third law) and torques.
struct PairForce {
  Vec3 force_on_i = Vec3::Zero();
  Vec3 torque_on_i = Vec3::Zero();
  Vec3 torque_on_j = Vec3::Zero();
};

}  // namespace thicken
