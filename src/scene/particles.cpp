#include "thicken/scene/particles.hpp"

#include <algorithm>
#include <numbers>

namespace thicken {

double Particles::largest_radius() const {
  return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

double Particles::total_volume() const {
  double v = 0.0;
  for (double a : radius) v += 4.0 / 3.0 * std::numbers::pi * a * a * a;
  return v;
}

}  // namespace thicken
