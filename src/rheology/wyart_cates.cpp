#include "thicken/rheology/wyart_cates.hpp"

#include <cmath>
#include <limits>

namespace thicken {

double divergence_viscosity(double phi, double phi_jamming) {
  const double gap = 1.0 - phi / phi_jamming;
  if (!(gap > 0.0)) return std::numeric_limits<double>::infinity();
  return 1.0 / (gap * gap);
}

double jamming_fraction_from_viscosity(double phi, double eta_r) {
  if (!(eta_r > 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return phi / (1.0 - 1.0 / std::sqrt(eta_r));
}

double wyart_cates_jamming_fraction(double f, double phi_0, double phi_m) {
  return f * phi_m + (1.0 - f) * phi_0;
}

double polydisperse_fraction(const ByContactType& f, const ByContactType& kappa,
                             const ByContactType& f_infinity) {
  double sum = 0.0;
  for (std::size_t t = 0; t < f.size(); ++t)
    if (f_infinity[t] > 0.0) sum += kappa[t] / f_infinity[t] * f[t];
  return sum;
}

}  // namespace thicken
