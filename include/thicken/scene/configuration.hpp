#pragma once
// A realised configuration: particles in a Lees-Edwards box at a given accumulated strain.
// This is what a run starts from and what it writes at the end.
#include "thicken/core/lees_edwards_box.hpp"
#include "thicken/scene/particles.hpp"

namespace thicken {

struct Configuration {
  Particles particles;
  LeesEdwardsBox box;
  double strain = 0.0;  // accumulated strain gamma: sets the Lees-Edwards shift
  double time = 0.0;    // in t*
};

}  // namespace thicken
