// The Wyart-Cates formulas against hand-computed values, and the fits against synthetic flow
// curves made from known parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "thicken/rheology/wyart_cates.hpp"
#include "thicken/rheology/wyart_cates_fit.hpp"

namespace thicken {
namespace {

TEST(WyartCates, FormulasAgreeWithHandValues) {
  // (1 - 0.5/0.6)^-2 = 36, and back.
  EXPECT_NEAR(divergence_viscosity(0.5, 0.6), 36.0, 1e-12);
  EXPECT_NEAR(jamming_fraction_from_viscosity(0.5, 36.0), 0.6, 1e-12);
  EXPECT_TRUE(std::isinf(divergence_viscosity(0.6, 0.6)));
  EXPECT_TRUE(std::isinf(divergence_viscosity(0.61, 0.6)));
  EXPECT_TRUE(std::isnan(jamming_fraction_from_viscosity(0.5, 1.0)));
  // 0.25 * 0.56 + 0.75 * 0.64 = 0.62.
  EXPECT_NEAR(wyart_cates_jamming_fraction(0.25, 0.64, 0.56), 0.62, 1e-12);
  // 0.7/0.1 * 0.05 + 0.3/0.3 * 0.1 + 0 = 0.45; a type absent at high stress adds nothing.
  EXPECT_NEAR(polydisperse_fraction({0.05, 0.1, 0.2}, {0.7, 0.3, 0.0}, {0.1, 0.3, 0.4}), 0.45,
              1e-12);
  EXPECT_NEAR(polydisperse_fraction({0.05, 0.1, 0.2}, {0.7, 0.3, 0.0}, {0.1, 0.3, 0.0}), 0.45,
              1e-12);
}

// A flow curve whose f_ij rise as sigmoids at their onsets (by default 0.1, 1, 10: 11 first, as
// in the paper) to f_infinity, with eta_r from the extended model with the given kappa, and
// relative noise.
std::vector<FlowCurvePoint> synthetic_curve(const ByContactType& f_infinity,
                                            const ByContactType& kappa, double phi_0, double phi_m,
                                            double noise, std::uint64_t seed,
                                            const ByContactType& onset = {0.1, 1.0, 10.0},
                                            std::size_t types = 3) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double phi = 0.53;
  std::vector<FlowCurvePoint> out;
  for (double log_s = -4.0; log_s <= 4.0 + 1e-9; log_s += 0.25) {
    FlowCurvePoint p;
    p.sigma = std::pow(10.0, log_s);
    p.phi = phi;
    p.f = 0.0;
    p.contact_types = static_cast<int>(types);
    for (std::size_t t = 0; t < types; ++t) {
      const double x = p.sigma / onset[t];
      p.f_ij[t] = f_infinity[t] * x * x / (1.0 + x * x);
      p.f_ij_sem[t] = 0.01 * f_infinity[t];
      p.f += p.f_ij[t];
    }
    // The highest point is the high-stress limit by definition.
    if (log_s > 4.0 - 1e-9) {
      p.f_ij = f_infinity;
      p.f = 0.0;
      for (double x : f_infinity) p.f += x;
    }
    const double fp = polydisperse_fraction(p.f_ij, kappa, f_infinity);
    p.eta_r = divergence_viscosity(phi, wyart_cates_jamming_fraction(fp, phi_0, phi_m)) *
              std::exp(noise * normal(rng));
    p.eta_r_sem = std::max(noise, 1e-3) * p.eta_r;
    out.push_back(p);
  }
  return out;
}

TEST(WyartCatesFit, RecoversKnownKappaAndJammingFractionsFromANoisyCurve) {
  const ByContactType f_inf{0.15, 0.45, 0.40};
  const ByContactType kappa{0.6, 0.3, 0.1};
  const auto points = synthetic_curve(f_inf, kappa, 0.62, 0.56, 0.02, 3);
  WyartCatesFitSettings s;
  s.bootstrap_samples = 40;
  const WyartCatesFit fit = fit_wyart_cates(points, s);
  EXPECT_NEAR(fit.phi_0, 0.62, 0.004);
  EXPECT_NEAR(fit.phi_m, 0.56, 0.004);
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_NEAR(fit.kappa[t], kappa[t], 0.05) << "type " << t;
    EXPECT_NEAR(fit.delta[t], kappa[t] / f_inf[t], 0.05 / f_inf[t]) << "type " << t;
    EXPECT_GT(fit.kappa_error[t], 0.0);
    EXPECT_LT(fit.kappa_error[t], 0.1);
  }
  EXPECT_NEAR(fit.kappa[0] + fit.kappa[1] + fit.kappa[2], 1.0, 1e-9);
  EXPECT_TRUE(fit.low_plateau_reached);
  EXPECT_TRUE(fit.high_plateau_reached);
  // The extended model fits to the noise; plain WC (kappa = f_inf) does not.
  EXPECT_LT(fit.rms_log_error_extended, 0.03);
  EXPECT_GT(fit.rms_log_error_wc, 3.0 * fit.rms_log_error_extended);
}

TEST(WyartCatesFit, RecoversSixWeightsOfThreeSizeClasses) {
  // Three size classes: types 11, 12, 22, 13, 23, 33 with onsets spread over three decades.
  const ByContactType f_inf{0.05, 0.15, 0.2, 0.1, 0.25, 0.25};
  const ByContactType kappa{0.35, 0.25, 0.1, 0.2, 0.1, 0.0};
  const ByContactType onset{0.01, 0.05, 0.3, 0.1, 2.0, 20.0};
  const auto points = synthetic_curve(f_inf, kappa, 0.64, 0.56, 0.0, 1, onset, 6);
  WyartCatesFitSettings s;
  s.bootstrap_samples = 0;
  const WyartCatesFit fit = fit_wyart_cates(points, s);
  double sum = 0.0;
  for (std::size_t t = 0; t < 6; ++t) {
    EXPECT_NEAR(fit.kappa[t], kappa[t], 0.02) << "type " << t;
    EXPECT_GE(fit.kappa[t], 0.0);
    sum += fit.kappa[t];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  for (std::size_t t = 6; t < fit.kappa.size(); ++t) EXPECT_EQ(fit.kappa[t], 0.0);
  EXPECT_LT(fit.rms_log_error_extended, 1e-3);
  EXPECT_GT(fit.rms_log_error_wc, 0.05);
  // With noise the bootstrap gives each weight an error; the weights stay near the truth.
  s.bootstrap_samples = 10;
  const WyartCatesFit noisy =
      fit_wyart_cates(synthetic_curve(f_inf, kappa, 0.64, 0.56, 0.01, 2, onset, 6), s);
  for (std::size_t t = 0; t < 6; ++t) {
    EXPECT_NEAR(noisy.kappa[t], kappa[t], 0.1) << "type " << t;
    EXPECT_TRUE(std::isfinite(noisy.kappa_error[t])) << "type " << t;
  }
  EXPECT_TRUE(std::isnan(noisy.kappa_error[6]));  // no fourth class
}

TEST(WyartCatesFit, DataMadeByPlainWyartCatesGiveDeltaOne) {
  const ByContactType f_inf{0.2, 0.5, 0.3};
  const auto points = synthetic_curve(f_inf, f_inf, 0.63, 0.57, 0.0, 1);
  WyartCatesFitSettings s;
  s.bootstrap_samples = 0;
  const WyartCatesFit fit = fit_wyart_cates(points, s);
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_NEAR(fit.kappa[t], f_inf[t], 2e-3) << "type " << t;
    EXPECT_NEAR(fit.delta[t], 1.0, 0.02) << "type " << t;
    EXPECT_TRUE(std::isnan(fit.kappa_error[t]));  // no bootstrap, no error
  }
  EXPECT_LT(fit.rms_log_error_wc, 1e-3);
}

TEST(WyartCatesFit, StressSharesAreTheFrictionalStressOfEachTypeOverTheirSum) {
  const ByContactType parts{1.0, 2.0, 1.0}, errors{0.1, 0.2, 0.0};
  const StressShares s = shares_of(parts, errors);
  EXPECT_NEAR(s.share[0], 0.25, 1e-15);
  EXPECT_NEAR(s.share[1], 0.5, 1e-15);
  EXPECT_NEAR(s.share[2], 0.25, 1e-15);
  // The propagated error against central differences of the share in each part.
  for (std::size_t t = 0; t < 3; ++t) {
    double variance = 0.0;
    for (std::size_t u = 0; u < 3; ++u) {
      ByContactType up = parts, down = parts;
      const double h = 1e-6;
      up[u] += h;
      down[u] -= h;
      const double d =
          (shares_of(up, errors).share[t] - shares_of(down, errors).share[t]) / (2 * h);
      variance += d * d * errors[u] * errors[u];
    }
    EXPECT_NEAR(s.error[t], std::sqrt(variance), 1e-8) << "type " << t;
  }
  // No frictional stress (a table without the columns): no shares.
  EXPECT_TRUE(std::isnan(shares_of({}, {}).share[0]));
}

TEST(WyartCatesFit, PredictedKappaIsTheHighStressShareAndScoresTheExtendedModel) {
  const ByContactType f_inf{0.15, 0.45, 0.40};
  const ByContactType kappa{0.6, 0.3, 0.1};
  auto points = synthetic_curve(f_inf, kappa, 0.62, 0.56, 0.0, 1);
  WyartCatesFitSettings s;
  s.bootstrap_samples = 0;
  // Stress shares that are the model's own weights: the prediction is the fit, and scores as
  // well; other shares (plain WC's, kappa = f_inf) score worse.
  points.back().frictional_stress = {0.6 * 50, 0.3 * 50, 0.1 * 50};
  points.back().frictional_pressure = {0.15, 0.45, 0.40};  // pressure shares that are WC's
  WyartCatesFit fit = fit_wyart_cates(points, s);
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_NEAR(fit.kappa_predicted[t], kappa[t], 1e-12);
    EXPECT_NEAR(fit.kappa_predicted_pressure[t], f_inf[t], 1e-12);
  }
  EXPECT_NEAR(fit.rms_log_error_predicted_pressure, fit.rms_log_error_wc, 1e-9);
  EXPECT_LT(fit.rms_log_error_predicted, 1e-3);
  EXPECT_NEAR(fit.rms_log_error_predicted, fit.rms_log_error_extended, 1e-3);
  ASSERT_EQ(fit.eta_extended_predicted.size(), points.size());
  points.back().frictional_stress = {0.15, 0.45, 0.40};
  fit = fit_wyart_cates(points, s);
  EXPECT_NEAR(fit.rms_log_error_predicted, fit.rms_log_error_wc, 1e-9);
  EXPECT_GT(fit.rms_log_error_predicted, 10 * fit.rms_log_error_extended);
  // Without the columns: no prediction.
  points.back().frictional_stress = {};
  points.back().frictional_pressure = {};
  fit = fit_wyart_cates(points, s);
  EXPECT_TRUE(std::isnan(fit.kappa_predicted[1]));
  EXPECT_TRUE(std::isnan(fit.kappa_predicted_pressure[1]));
  EXPECT_TRUE(std::isnan(fit.rms_log_error_predicted));
}

TEST(WyartCatesFit, OneSpeciesHasOnlyItsOwnContactType) {
  const ByContactType f_inf{0.0, 0.0, 1.0};
  const auto points = synthetic_curve(f_inf, f_inf, 0.64, 0.58, 0.0, 1);
  const WyartCatesFit fit = fit_wyart_cates(points, {0});
  EXPECT_EQ(fit.kappa[0], 0.0);
  EXPECT_EQ(fit.kappa[1], 0.0);
  EXPECT_EQ(fit.kappa[2], 1.0);
  EXPECT_TRUE(std::isnan(fit.delta[0]));
  EXPECT_NEAR(fit.delta[2], 1.0, 1e-12);
  // With one species the extended model is WC.
  for (std::size_t k = 0; k < fit.points.size(); ++k)
    EXPECT_NEAR(fit.eta_extended[k], fit.eta_wc[k], 1e-9 * fit.eta_wc[k]);
}

TEST(WyartCatesFit, FlagsACurveThatHasNotReachedItsHighStressPlateau) {
  const ByContactType f_inf{0.2, 0.5, 0.3};
  auto points = synthetic_curve(f_inf, f_inf, 0.63, 0.57, 0.0, 1);
  points.resize(points.size() - 12);  // stop while still thickening
  points.back().f_ij = f_inf;
  const WyartCatesFit fit = fit_wyart_cates(points, {0});
  EXPECT_TRUE(fit.low_plateau_reached);
  EXPECT_FALSE(fit.high_plateau_reached);
}

TEST(WyartCatesExperiment, RecoversAKnownStressScale) {
  // Simulated f(sigma / sigma0): a sigmoid from 0 to 0.9 around 3.
  std::vector<FlowCurvePoint> simulated;
  for (double log_s = -2.0; log_s <= 3.0 + 1e-9; log_s += 0.25) {
    FlowCurvePoint p;
    p.sigma = std::pow(10.0, log_s);
    const double x = p.sigma / 3.0;
    p.f = 0.9 * x * x / (1.0 + x * x);
    simulated.push_back(p);
  }
  const double sigma0 = 250.0, lambda = 0.89;
  std::vector<ExperimentalCurve> curves;
  for (auto [phi, phi_0] : {std::pair{0.55, 0.64}, std::pair{0.54, 0.625}}) {
    ExperimentalCurve c;
    c.phi = phi;
    c.simulated = simulated;
    for (double log_s = 1.0; log_s <= 4.5 + 1e-9; log_s += 0.25) {
      const double s = std::pow(10.0, log_s);
      c.sigma_pa.push_back(s);
      const double f = interpolate_f(simulated, s / sigma0);
      c.eta_r.push_back(
          divergence_viscosity(phi, wyart_cates_jamming_fraction(f, phi_0, lambda * phi_0)));
    }
    curves.push_back(c);
  }
  const ExperimentalFit fit = fit_experiment(curves, lambda);
  EXPECT_NEAR(fit.sigma0_pa, sigma0, 0.01 * sigma0);
  EXPECT_NEAR(fit.phi_0[0], 0.64, 1e-3);
  EXPECT_NEAR(fit.phi_0[1], 0.625, 1e-3);
  EXPECT_NEAR(fit.phi_m[0], lambda * fit.phi_0[0], 1e-12);
  EXPECT_LT(fit.rms_log_error, 1e-3);
}

TEST(WyartCatesExperiment, InterpolatesFInLogStressAndHoldsTheEnds) {
  std::vector<FlowCurvePoint> s(2);
  s[0].sigma = 1.0, s[0].f = 0.2;
  s[1].sigma = 100.0, s[1].f = 0.6;
  EXPECT_NEAR(interpolate_f(s, 10.0), 0.4, 1e-12);
  EXPECT_EQ(interpolate_f(s, 0.01), 0.2);
  EXPECT_EQ(interpolate_f(s, 1e4), 0.6);
}

}  // namespace
}  // namespace thicken
