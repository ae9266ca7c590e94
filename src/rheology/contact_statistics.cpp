#include "thicken/rheology/contact_statistics.hpp"

namespace thicken {

ContactFractions contact_fractions(const Observation& o) {
  ContactFractions c;
  std::size_t frictional = 0;
  const auto types = static_cast<std::size_t>(o.contact_types);
  for (std::size_t t = 0; t < types; ++t) frictional += o.frictional_by_type[t];
  if (o.contacts == 0) return c;
  const double n = static_cast<double>(o.contacts);
  for (std::size_t t = 0; t < types; ++t)
    c.f_by_type[t] = static_cast<double>(o.frictional_by_type[t]) / n;
  c.f = static_cast<double>(frictional) / n;
  if (frictional > 0)
    c.sliding_fraction = static_cast<double>(o.sliding) / static_cast<double>(frictional);
  return c;
}

}  // namespace thicken
