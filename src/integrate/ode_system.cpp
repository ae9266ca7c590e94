#include "thicken/integrate/ode_system.hpp"

#include <algorithm>

namespace thicken {

void OdeSystem::component_scales(std::span<double> scale) const {
  std::fill(scale.begin(), scale.end(), 0.0);
}

}  // namespace thicken
