#include "thicken/integrate/vectorised_reductions.hpp"

#include <nvector/nvector_serial.h>

#include <Eigen/Core>
#include <cmath>

namespace thicken {
namespace {

Eigen::Map<const Eigen::VectorXd> values(N_Vector v) {
  return {NV_DATA_S(v), static_cast<Eigen::Index>(NV_LENGTH_S(v))};
}

sunrealtype dot(N_Vector x, N_Vector y) {
  return values(x).dot(values(y));
}

sunrealtype weighted_square_sum(N_Vector x, N_Vector w) {
  return values(x).cwiseProduct(values(w)).squaredNorm();
}

sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(NV_LENGTH_S(x)));
}

}  // namespace

void use_vectorised_reductions(N_Vector v) {
  v->ops->nvdotprod = dot;
  v->ops->nvdotprodlocal = dot;
  v->ops->nvwsqrsumlocal = weighted_square_sum;
  v->ops->nvwrmsnorm = weighted_rms_norm;
}

}  // namespace thicken
