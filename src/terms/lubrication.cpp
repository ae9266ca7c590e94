#include "thicken/terms/lubrication.hpp"

#include "thicken/core/error.hpp"

namespace thicken {

Lubrication::Lubrication(const LubricationParams& params, double normal_stiffness)
    : params_(params),
      contact_coefficient_(4.0 * normal_stiffness * params.contact_relaxation_time) {
  if (params.contact_relaxation_time > 0.0 && !(normal_stiffness > 0.0))
    throw Error("lubrication: a contact dashpot (contact_relaxation_time > 0) needs k_n > 0");
}

void Lubrication::pair_hydrodynamics(const PairGeometry& pair, PairHydrodynamics& out) const {
  out.i = pair.i;
  out.j = pair.j;
  out.normal = pair.normal;
  out.coefficients = lubrication_coefficients(pair.radius_i, pair.radius_j, pair.reduced_gap(),
                                              params_.delta, contact_coefficient_);
  out.unit_strain_stresslet_xz = unit_shear_stresslet_xz(out.coefficients, pair.normal);
}

Mat3 Lubrication::pair_stresslet(const PairHydrodynamics& pair, const Vec6& velocity_i,
                                 const Vec6& velocity_j, const Mat3& strain_rate) const {
  return thicken::pair_stresslet(pair.coefficients, pair.normal, velocity_i, velocity_j,
                                 strain_rate);
}

}  // namespace thicken
