// The vectorised operations give SUNDIALS's own values to round-off, on lengths that are not a
// multiple of any SIMD width, in place as well, and every clone (as CVODE and SPGMR make them)
// uses them.
#include "thicken/integrate/vectorised_operations.hpp"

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

TEST(VectorisedOperations, ReductionsGiveSundialsValuesToRoundOff) {
  for (sunindextype n : {1, 2, 7, 1001, 27003}) {
    Vectors v(n);
    const double dot = N_VDotProd_Serial(v.x, v.w);
    const double wrms = N_VWrmsNorm_Serial(v.x, v.w);
    const double squares = N_VWSqrSumLocal_Serial(v.x, v.w);
    use_vectorised_operations(v.x);
    const double scale = std::sqrt(static_cast<double>(n));  // round-off grows with the length
    EXPECT_NEAR(N_VDotProd(v.x, v.w), dot, 1e-15 * scale * static_cast<double>(n)) << n;
    EXPECT_NEAR(N_VDotProdLocal(v.x, v.w), dot, 1e-15 * scale * static_cast<double>(n)) << n;
    EXPECT_NEAR(N_VWrmsNorm(v.x, v.w), wrms, 1e-14 * wrms) << n;
    EXPECT_NEAR(N_VWSqrSumLocal(v.x, v.w), squares, 1e-14 * squares) << n;
  }
}

// Each element-wise operation against SUNDIALS's own, into a third vector and in place.
TEST(VectorisedOperations, ElementWiseOperationsGiveSundialsValuesToRoundOff) {
  for (sunindextype n : {1, 7, 1001, 27003}) {
    Vectors v(n);
    use_vectorised_operations(v.x);  // N_VLinearSum(a, x, ...) dispatches through x's operations
    N_Vector z = N_VClone(v.x), expected = N_VClone(v.x), y = N_VClone(v.x);
    auto close = [&](N_Vector got, const char* what) {
      for (sunindextype k = 0; k < n; ++k)
        ASSERT_NEAR(NV_Ith_S(got, k), NV_Ith_S(expected, k),
                    1e-15 * (1.0 + std::abs(NV_Ith_S(expected, k))))
            << what << ", n = " << n << ", k = " << k;
    };
    const auto copy = [n](N_Vector from, N_Vector to) {
      for (sunindextype k = 0; k < n; ++k) NV_Ith_S(to, k) = NV_Ith_S(from, k);
    };
    N_VLinearSum_Serial(0.3, v.x, -1.7, v.w, expected);
    N_VLinearSum(0.3, v.x, -1.7, v.w, z);
    close(z, "linear sum");
    copy(v.x, z);
    N_VLinearSum_Serial(1.0, v.x, 2.5, v.w, expected);
    N_VLinearSum(1.0, z, 2.5, v.w, z);  // in place, z as x
    close(z, "linear sum into x");
    copy(v.x, z);
    copy(v.w, y);
    N_VLinearSum_Serial(-1.0, v.x, 1.0, v.w, expected);
    N_VLinearSum(-1.0, z, 1.0, y, y);  // in place, y as y
    close(y, "linear sum into y");
    N_VScale_Serial(-4.0, v.x, expected);
    N_VScale(-4.0, v.x, z);
    close(z, "scale");
    N_VConst_Serial(3.25, expected);
    N_VConst(3.25, z);
    close(z, "constant");
    N_VProd_Serial(v.x, v.w, expected);
    N_VProd(v.x, v.w, z);
    close(z, "product");
    N_VDiv_Serial(v.x, v.w, expected);
    N_VDiv(v.x, v.w, z);
    close(z, "quotient");
    N_VDestroy(y);
    N_VDestroy(expected);
    N_VDestroy(z);
  }
}

TEST(VectorisedOperations, ClonesInheritThem) {
  Vectors v(100);
  ASSERT_EQ(v.x->ops->nvdotprod, &N_VDotProd_Serial);
  use_vectorised_operations(v.x);
  EXPECT_NE(v.x->ops->nvdotprod, &N_VDotProd_Serial);
  N_Vector clone = N_VClone(v.x);
  EXPECT_EQ(clone->ops->nvdotprod, v.x->ops->nvdotprod);
  EXPECT_EQ(clone->ops->nvwrmsnorm, v.x->ops->nvwrmsnorm);
  EXPECT_EQ(clone->ops->nvwsqrsumlocal, v.x->ops->nvwsqrsumlocal);
  EXPECT_NE(clone->ops->nvlinearsum, &N_VLinearSum_Serial);
  EXPECT_EQ(clone->ops->nvlinearsum, v.x->ops->nvlinearsum);
  EXPECT_EQ(clone->ops->nvscale, v.x->ops->nvscale);
  N_VDestroy(clone);
}

}  // namespace
}  // namespace thicken
