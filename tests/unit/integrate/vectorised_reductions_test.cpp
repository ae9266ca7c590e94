// The vectorised reductions give SUNDIALS's own values to round-off, on lengths that are not a
// multiple of any SIMD width, and every clone (as CVODE and SPGMR make them) uses them.
#include "thicken/integrate/vectorised_reductions.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <random>

namespace thicken {
namespace {

struct Vectors {
  SUNContext ctx = nullptr;
  N_Vector x = nullptr, w = nullptr;
  explicit Vectors(sunindextype n) {
    SUNContext_Create(nullptr, &ctx);
    x = N_VNew_Serial(n, ctx);
    w = N_VNew_Serial(n, ctx);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (sunindextype k = 0; k < n; ++k) {
      NV_Ith_S(x, k) = u(rng);
      NV_Ith_S(w, k) = 1.0 + u(rng);  // weights are positive
    }
  }
  ~Vectors() {
    N_VDestroy(w);
    N_VDestroy(x);
    SUNContext_Free(&ctx);
  }
};

TEST(VectorisedReductions, GiveSundialsValuesToRoundOff) {
  for (sunindextype n : {1, 2, 7, 1001, 27003}) {
    Vectors v(n);
    const double dot = N_VDotProd_Serial(v.x, v.w);
    const double wrms = N_VWrmsNorm_Serial(v.x, v.w);
    const double squares = N_VWSqrSumLocal_Serial(v.x, v.w);
    use_vectorised_reductions(v.x);
    const double scale = std::sqrt(static_cast<double>(n));  // round-off grows with the length
    EXPECT_NEAR(N_VDotProd(v.x, v.w), dot, 1e-15 * scale * static_cast<double>(n)) << n;
    EXPECT_NEAR(N_VDotProdLocal(v.x, v.w), dot, 1e-15 * scale * static_cast<double>(n)) << n;
    EXPECT_NEAR(N_VWrmsNorm(v.x, v.w), wrms, 1e-14 * wrms) << n;
    EXPECT_NEAR(N_VWSqrSumLocal(v.x, v.w), squares, 1e-14 * squares) << n;
  }
}

TEST(VectorisedReductions, ClonesInheritThem) {
  Vectors v(100);
  ASSERT_EQ(v.x->ops->nvdotprod, &N_VDotProd_Serial);
  use_vectorised_reductions(v.x);
  EXPECT_NE(v.x->ops->nvdotprod, &N_VDotProd_Serial);
  N_Vector clone = N_VClone(v.x);
  EXPECT_EQ(clone->ops->nvdotprod, v.x->ops->nvdotprod);
  EXPECT_EQ(clone->ops->nvwrmsnorm, v.x->ops->nvwrmsnorm);
  EXPECT_EQ(clone->ops->nvwsqrsumlocal, v.x->ops->nvwsqrsumlocal);
  N_VDestroy(clone);
}

}  // namespace
}  // namespace thicken
