#include "thicken/rheology/window_viscosity.hpp"

#include <stdexcept>

namespace thicken {

std::vector<double> interval_viscosities(std::span<const double> strain,
                                         std::span<const double> time,
                                         std::span<const double> sigma_xz) {
  if (strain.size() != time.size() || strain.size() != sigma_xz.size())
    throw std::invalid_argument("interval_viscosities: strain, time and sigma_xz differ in length");
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < strain.size(); ++k) {
    const double d_strain = strain[k + 1] - strain[k];
    if (d_strain == 0.0) continue;
    out.push_back(0.5 * (sigma_xz[k] + sigma_xz[k + 1]) * (time[k + 1] - time[k]) / d_strain);
  }
  return out;
}

std::vector<double> interval_shear_rates(std::span<const double> strain,
                                         std::span<const double> time) {
  if (strain.size() != time.size())
    throw std::invalid_argument("interval_shear_rates: strain and time differ in length");
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < strain.size(); ++k) {
    const double dt = time[k + 1] - time[k];
    if (dt == 0.0) continue;
    out.push_back((strain[k + 1] - strain[k]) / dt);
  }
  return out;
}

}  // namespace thicken
