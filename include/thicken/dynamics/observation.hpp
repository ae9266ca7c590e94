#pragma once
// A snapshot of what can be measured on one state: stress by part, contacts, overlaps.
// Computed from (t, y) only; rheology turns it into viscosities and averages.
#include <cstddef>
#include <string>
#include <vector>

#include "thicken/core/vector.hpp"

namespace thicken {

struct StressPart {
  std::string name;  // "solvent", "contact_normal", ...
  Mat3 stress;       // symmetric, in sigma0 units
};

struct Observation {
  double time = 0.0;                     // t*
  double strain = 0.0;                   // accumulated gamma
  double shear_rate = 0.0;               // 1/t*
  std::vector<StressPart> stress_parts;  // solvent first; they sum to total_stress
  Mat3 total_stress = Mat3::Zero();      // sigma0 units
  std::size_t particles = 0;
  std::size_t contacts = 0;      // pairs with h < 0
  double largest_overlap = 0.0;  // in a
};

}  // namespace thicken
