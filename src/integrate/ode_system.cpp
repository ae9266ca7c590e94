#include "thicken/integrate/ode_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace thicken {

void OdeSystem::component_scales(std::span<double> scale) const {
  std::fill(scale.begin(), scale.end(), 0.0);
}

double OdeSystem::largest_step(std::span<const double> y, std::span<const double> ydot,
                               double displacement) const {
  std::vector<double> scale(y.size(), 0.0);
  component_scales(scale);
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double size = scale[i] > 0.0 ? scale[i] : std::abs(y[i]);
    if (ydot[i] != 0.0 && size > 0.0) dt = std::min(dt, displacement * size / std::abs(ydot[i]));
  }
  return dt;
}

}  // namespace thicken
