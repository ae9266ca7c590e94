#pragma once
// The paper's analysis of one flow curve (one xi at one phi), model M9:
//   plateaus   eta_0 = eta_r at the lowest stress, eta_m = eta_r at the highest stress (the
//              paper reads them by eye from the same end points); each is checked against its
//              neighbour point and flagged when the curve has not flattened there;
//   WC         phi_0, phi_m from the plateaus (Eq. 1 inverted), phi_J(f) (Eq. 2), eta_WC (Eq. 1);
//   extended   f_ij^inf = f_ij at the highest stress; kappa_ij >= 0 with sum 1 fitted by least
//              squares on log eta_r (up to three types a grid on the simplex, refined twice; more
//              types, of more size classes, by transfers between pairs of types; the paper fits
//              by eye);
//              Delta_ij = kappa_ij / f_ij^inf.
//   predicted  kappa_ij as each type's share of the frictional contacts' contact stress
//              (sigma_xz, normal and tangential) at the highest stress, and as its share of
//              their contact pressure, each with the extended model's error under those
//              weights: weights from the forces, not fitted.
// Uncertainties: a parametric bootstrap that redraws every eta_r (log-normal) and f_ij (normal)
// from its mean and standard error and refits everything.
#include <cstdint>
#include <span>
#include <vector>

#include "thicken/rheology/flow_curve.hpp"
#include "thicken/rheology/wyart_cates.hpp"

namespace thicken {

struct WyartCatesFitSettings {
  int bootstrap_samples = 200;  // 0: no uncertainties (NaN)
  std::uint64_t seed = 1;
  // A plateau end point is accepted when its neighbour's eta_r is within this fraction of it,
  // or within two combined standard errors.
  double plateau_tolerance = 0.1;
};

struct WyartCatesFit {
  double phi = 0.0, xi = 0.0;
  double eta_0 = 0.0, eta_m = 0.0;
  double phi_0 = 0.0, phi_0_error = 0.0, phi_m = 0.0, phi_m_error = 0.0;
  bool low_plateau_reached = false, high_plateau_reached = false;
  ByContactType f_infinity{};
  ByContactType kappa{}, kappa_error{};  // 0 for types absent at high stress
  ByContactType delta{}, delta_error{};  // NaN for types absent at high stress
  // NaN without the flow curve's contact-stress columns (or no frictional stress at all).
  ByContactType kappa_predicted{}, kappa_predicted_error{};                    // sigma_xz shares
  ByContactType kappa_predicted_pressure{}, kappa_predicted_pressure_error{};  // pressure shares
  // Per point, in increasing stress order.
  std::vector<FlowCurvePoint> points;
  std::vector<double> phi_jamming_wc, eta_wc;                   // from f (Eq. 2, Eq. 1)
  std::vector<double> f_poly, eta_extended;                     // from f_poly (Eq. 5, 4, 1)
  std::vector<double> eta_extended_predicted;                   // the same with kappa_predicted
  double rms_log_error_wc = 0.0, rms_log_error_extended = 0.0;  // over finite predictions
  double rms_log_error_predicted = 0.0, rms_log_error_predicted_pressure = 0.0;
};

// points: one composition and volume fraction, at least 2 stresses (any order).
WyartCatesFit fit_wyart_cates(std::span<const FlowCurvePoint> points,
                              const WyartCatesFitSettings& settings = {});

// The best kappa on the simplex (sum 1, >= 0) for given data; types with f_infinity = 0 get 0.
ByContactType fit_kappa(std::span<const FlowCurvePoint> points, double phi_0, double phi_m,
                        const ByContactType& f_infinity);

// Each type's share of parts summed over the types, with its error propagated from the parts'
// (independent) errors; NaN where the sum is not positive.
struct StressShares {
  ByContactType share{}, error{};
};
StressShares shares_of(const ByContactType& parts, const ByContactType& errors);

// The paper's experimental mode: measured flow curves (sigma in Pa, eta_r) at known phi, each
// with a simulated f(sigma / sigma0) of the same composition. sigma0 is fitted globally, phi_0
// per curve with phi_m = lambda phi_0, by least squares on log eta_r; f is interpolated in
// log sigma and held at its end values outside the simulated range.
struct ExperimentalCurve {
  double phi = 0.0;
  std::vector<double> sigma_pa, eta_r;
  std::vector<FlowCurvePoint> simulated;  // f against sigma / sigma0
};
struct ExperimentalFit {
  double sigma0_pa = 0.0;
  std::vector<double> phi_0, phi_m;
  std::vector<std::vector<double>> eta_wc;  // per curve, per measured point
  double rms_log_error = 0.0;
};
ExperimentalFit fit_experiment(std::span<const ExperimentalCurve> curves, double lambda);

// f at sigma / sigma0 = s from a simulated curve sorted by sigma (log-linear interpolation).
double interpolate_f(std::span<const FlowCurvePoint> sorted, double s);

}  // namespace thicken
