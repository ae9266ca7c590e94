#include "thicken/integrate/vectorised_operations.hpp"

#include <nvector/nvector_serial.h>

#include <Eigen/Core>
#include <cmath>

namespace thicken {
namespace {

Eigen::Map<const Eigen::VectorXd> values(N_Vector v) {
  return {NV_DATA_S(v), static_cast<Eigen::Index>(NV_LENGTH_S(v))};
}

Eigen::Map<Eigen::VectorXd> values_out(N_Vector v) {
  return {NV_DATA_S(v), static_cast<Eigen::Index>(NV_LENGTH_S(v))};
}

// Element-wise: z may be x or y (CVODE and SPGMR update in place), which element-wise
// expressions allow.
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  values_out(z) = a * values(x) + b * values(y);
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  values_out(z) = c * values(x);
}

void constant(sunrealtype c, N_Vector z) {
  values_out(z).setConstant(c);
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  values_out(z) = values(x).cwiseProduct(values(y));
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  values_out(z) = values(x).cwiseQuotient(values(y));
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

void use_vectorised_operations(N_Vector v) {
  v->ops->nvlinearsum = linear_sum;
  v->ops->nvscale = scale;
  v->ops->nvconst = constant;
  v->ops->nvprod = product;
  v->ops->nvdiv = quotient;
  v->ops->nvdotprod = dot;
  v->ops->nvdotprodlocal = dot;
  v->ops->nvwsqrsumlocal = weighted_square_sum;
  v->ops->nvwrmsnorm = weighted_rms_norm;
}

}  // namespace thicken
