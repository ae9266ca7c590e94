#include "thicken/terms/contact_spring.hpp"

namespace thicken {

void ContactSpring::add_pair_force(const PairGeometry& pair, PairForce& out) const {
  if (pair.gap >= 0.0) return;
  out.force_on_i -= normal_force(pair.gap) * pair.normal;  // M5: pushes i away from j
}

}  // namespace thicken
