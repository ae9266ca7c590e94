#pragma once
// Contact statistics of one observation (M9): the fraction of frictional contacts f and its split
// by contact type with the paper's normalisation, f_ij = N_frictional,ij / N_contacts, so that
// f = f_11 + f_12 + f_22; the contact number Z = 2 N_contacts / N.
#include <array>

#include "thicken/dynamics/observation.hpp"

namespace thicken {

struct ContactFractions {
  double f = 0.0;
  ByType<double> f_by_type{};     // f_11, f_12, f_22, ... (Observation::contact_types of them)
  double sliding_fraction = 0.0;  // sliding / frictional contacts
};

// Zero fractions when there are no contacts (or no frictional ones, for the sliding fraction).
ContactFractions contact_fractions(const Observation& o);

inline double contact_number(const Observation& o) {
  return o.particles ? 2.0 * static_cast<double>(o.contacts) / static_cast<double>(o.particles)
                     : 0.0;
}

}  // namespace thicken
