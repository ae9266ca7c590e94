#include "thicken/terms/stokes_drag.hpp"

#include "thicken/core/units.hpp"

namespace thicken {

void StokesDrag::add_diagonal_resistance(std::span<const double> radius,
                                         std::span<double> translational,
                                         std::span<double> rotational) const {
  for (std::size_t i = 0; i < radius.size(); ++i) {
    translational[i] += units::translational_drag(radius[i]);  // M3
    rotational[i] += units::rotational_drag(radius[i]);
  }
}

}  // namespace thicken
