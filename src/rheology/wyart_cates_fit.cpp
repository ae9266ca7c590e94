#include "thicken/rheology/wyart_cates_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace thicken {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Sum of squared log errors; a prediction at or past jamming counts as a large fixed penalty so
// that the search moves away from it.
double log_misfit(double eta_measured, double eta_predicted) {
  if (!std::isfinite(eta_predicted)) return 1e6;
  const double d = std::log(eta_measured) - std::log(eta_predicted);
  return d * d;
}

double extended_misfit(std::span<const FlowCurvePoint> points, double phi_0, double phi_m,
                       const ByContactType& kappa, const ByContactType& f_infinity) {
  double sum = 0.0;
  for (const auto& p : points) {
    const double f = polydisperse_fraction(p.f_ij, kappa, f_infinity);
    sum += log_misfit(p.eta_r,
                      divergence_viscosity(p.phi, wyart_cates_jamming_fraction(f, phi_0, phi_m)));
  }
  return sum;
}

// Golden-section minimum of a function on [a, b].
template <class F>
double golden_minimum(F f, double a, double b, int iterations = 80) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < iterations; ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

// Grid then golden section: robust to a misfit with several dips.
template <class F>
double global_minimum(F f, double a, double b, int grid = 200, int iterations = 80) {
  double best = a, best_value = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= grid; ++i) {
    const double x = a + (b - a) * i / grid;
    const double v = f(x);
    if (v < best_value) best_value = v, best = x;
  }
  const double h = (b - a) / grid;
  return golden_minimum(f, std::max(a, best - h), std::min(b, best + h), iterations);
}

double rms(double sum_squares, std::size_t n) {
  return n > 0 ? std::sqrt(sum_squares / static_cast<double>(n)) : kNaN;
}

}  // namespace

StressShares shares_of(const ByContactType& parts, const ByContactType& errors) {
  StressShares s;
  double total = 0.0;
  for (double x : parts) total += x;
  if (!(total > 0.0)) {
    s.share.fill(kNaN);
    s.error.fill(kNaN);
    return s;
  }
  for (std::size_t t = 0; t < kMostContactTypes; ++t) {
    s.share[t] = parts[t] / total;
    // d share_t / d a_u = (delta_tu - share_t) / total.
    double variance = 0.0;
    for (std::size_t u = 0; u < kMostContactTypes; ++u) {
      const double d = ((t == u ? 1.0 : 0.0) - s.share[t]) / total;
      variance += d * d * errors[u] * errors[u];
    }
    s.error[t] = std::sqrt(variance);
  }
  return s;
}

namespace {

// The extended model's viscosities under the weights kappa (NaN throughout without them), and
// their rms log error.
double predicted_curve(std::span<const FlowCurvePoint> points, const WyartCatesFit& r,
                       const ByContactType& kappa, std::vector<double>* eta) {
  double sum = 0.0;
  std::size_t n = 0;
  const bool given = std::isfinite(kappa[0]);
  for (const auto& p : points) {
    const double value =
        given ? divergence_viscosity(p.phi, wyart_cates_jamming_fraction(
                                                polydisperse_fraction(p.f_ij, kappa, r.f_infinity),
                                                r.phi_0, r.phi_m))
              : kNaN;
    if (eta) eta->push_back(value);
    if (std::isfinite(value)) sum += log_misfit(p.eta_r, value), ++n;
  }
  return rms(sum, n);
}

// Everything but the uncertainties, on points sorted by stress.
WyartCatesFit fit_once(std::span<const FlowCurvePoint> points, double plateau_tolerance) {
  WyartCatesFit r;
  r.points.assign(points.begin(), points.end());
  const FlowCurvePoint& low = points.front();
  const FlowCurvePoint& high = points.back();
  r.phi = low.phi;
  r.xi = low.xi;
  r.eta_0 = low.eta_r;
  r.eta_m = high.eta_r;
  auto flat = [plateau_tolerance](const FlowCurvePoint& end, const FlowCurvePoint& next) {
    const double d = std::abs(end.eta_r - next.eta_r);
    return d <= plateau_tolerance * end.eta_r ||
           d <= 2.0 * std::hypot(end.eta_r_sem, next.eta_r_sem);
  };
  r.low_plateau_reached = flat(low, points[1]);
  r.high_plateau_reached = flat(high, points[points.size() - 2]);
  r.phi_0 = jamming_fraction_from_viscosity(r.phi, r.eta_0);
  r.phi_m = jamming_fraction_from_viscosity(r.phi, r.eta_m);
  r.f_infinity = high.f_ij;
  r.kappa = fit_kappa(points, r.phi_0, r.phi_m, r.f_infinity);
  for (std::size_t t = 0; t < kMostContactTypes; ++t)
    r.delta[t] = r.f_infinity[t] > 0.0 ? r.kappa[t] / r.f_infinity[t] : kNaN;
  const StressShares stress = shares_of(high.frictional_stress, high.frictional_stress_sem);
  r.kappa_predicted = stress.share;
  r.kappa_predicted_error = stress.error;
  const StressShares pressure = shares_of(high.frictional_pressure, high.frictional_pressure_sem);
  r.kappa_predicted_pressure = pressure.share;
  r.kappa_predicted_pressure_error = pressure.error;
  r.rms_log_error_predicted =
      predicted_curve(points, r, r.kappa_predicted, &r.eta_extended_predicted);
  r.rms_log_error_predicted_pressure =
      predicted_curve(points, r, r.kappa_predicted_pressure, nullptr);
  double wc_sum = 0.0, ext_sum = 0.0;
  std::size_t wc_n = 0, ext_n = 0;
  for (const auto& p : points) {
    const double phi_j = wyart_cates_jamming_fraction(p.f, r.phi_0, r.phi_m);
    r.phi_jamming_wc.push_back(phi_j);
    r.eta_wc.push_back(divergence_viscosity(p.phi, phi_j));
    const double fp = polydisperse_fraction(p.f_ij, r.kappa, r.f_infinity);
    r.f_poly.push_back(fp);
    r.eta_extended.push_back(
        divergence_viscosity(p.phi, wyart_cates_jamming_fraction(fp, r.phi_0, r.phi_m)));
    if (std::isfinite(r.eta_wc.back())) wc_sum += log_misfit(p.eta_r, r.eta_wc.back()), ++wc_n;
    if (std::isfinite(r.eta_extended.back()))
      ext_sum += log_misfit(p.eta_r, r.eta_extended.back()), ++ext_n;
  }
  r.rms_log_error_wc = rms(wc_sum, wc_n);
  r.rms_log_error_extended = rms(ext_sum, ext_n);

  return r;
}

// kappa on the simplex over more than three active types, where a grid is too large: from the
// centre and from plain WC's weights, weight moves between two types at a time along the best
// of a line search over their pair's sum (a coordinate descent that stays on the simplex), each
// sweep over the pairs followed by a step along its whole move, until a sweep gains nothing.
ByContactType fit_kappa_by_transfers(std::span<const FlowCurvePoint> points, double phi_0,
                                     double phi_m, const ByContactType& f_infinity,
                                     const std::vector<std::size_t>& active) {
  const auto misfit = [&](const ByContactType& kappa) {
    return extended_misfit(points, phi_0, phi_m, kappa, f_infinity);
  };
  std::vector<ByContactType> starts;
  ByContactType centre{};
  for (std::size_t t : active) centre[t] = 1.0 / static_cast<double>(active.size());
  starts.push_back(centre);
  // and plain WC's weights (kappa = f_infinity, Delta = 1).
  ByContactType plain{};
  double f_sum = 0.0;
  for (std::size_t t : active) f_sum += f_infinity[t];
  for (std::size_t t : active) plain[t] = f_infinity[t] / f_sum;
  starts.push_back(plain);
  ByContactType best{};
  double best_misfit = std::numeric_limits<double>::infinity();
  for (ByContactType kappa : starts) {
    double current = misfit(kappa);
    for (int sweep = 0; sweep < 200; ++sweep) {
      const double before = current;
      const ByContactType previous = kappa;
      for (std::size_t a = 0; a < active.size(); ++a)
        for (std::size_t b = a + 1; b < active.size(); ++b) {
          const std::size_t ta = active[a], tb = active[b];
          const double sum = kappa[ta] + kappa[tb];
          if (!(sum > 0.0)) continue;
          const auto along = [&](double x) {
            ByContactType k = kappa;
            k[ta] = x;
            k[tb] = sum - x;
            return misfit(k);
          };
          const double x = global_minimum(along, 0.0, sum, 6, 50);
          if (along(x) < current) {
            kappa[ta] = x;
            kappa[tb] = sum - x;
            current = along(x);
          }
        }
      // Coordinate steps zigzag along a valley of correlated weights: extrapolate along the
      // sweep's whole step, as far as the simplex allows (its sum is unchanged).
      ByContactType step{};
      double reach = 8.0;
      for (std::size_t t : active) {
        step[t] = kappa[t] - previous[t];
        if (step[t] < 0.0) reach = std::min(reach, kappa[t] / -step[t]);
      }
      const auto beyond = [&](double s) {
        ByContactType k = kappa;
        for (std::size_t t : active) k[t] = std::max(0.0, kappa[t] + s * step[t]);
        return misfit(k);
      };
      if (reach > 0.0) {
        const double s = golden_minimum(beyond, 0.0, reach, 50);
        if (beyond(s) < current) {
          for (std::size_t t : active) kappa[t] = std::max(0.0, kappa[t] + s * step[t]);
          current = beyond(s);
        }
      }
      if (!(current < before - 1e-15 * std::max(1.0, before))) break;
    }
    if (current < best_misfit) best_misfit = current, best = kappa;
  }
  // Weights the descent left at round-off (1e-15) are none: zero them and renormalise.
  double sum = 0.0;
  for (std::size_t t : active) {
    if (best[t] < 1e-12) best[t] = 0.0;
    sum += best[t];
  }
  for (std::size_t t : active) best[t] /= sum;
  return best;
}

}  // namespace

ByContactType fit_kappa(std::span<const FlowCurvePoint> points, double phi_0, double phi_m,
                        const ByContactType& f_infinity) {
  std::vector<std::size_t> active;
  for (std::size_t t = 0; t < kMostContactTypes; ++t)
    if (f_infinity[t] > 0.0) active.push_back(t);
  ByContactType best{};
  if (active.empty()) return best;
  if (active.size() == 1) {
    best[active[0]] = 1.0;
    return best;
  }
  if (active.size() > 3) return fit_kappa_by_transfers(points, phi_0, phi_m, f_infinity, active);
  // kappa on the simplex through its first (active.size() - 1) free coordinates; the search
  // box around the current best shrinks tenfold twice.
  double best_misfit = std::numeric_limits<double>::infinity();
  ByContactType centre{};
  double half_width = 0.5, step = 0.01;
  centre[active[0]] = 0.5;
  if (active.size() == 3) centre[active[1]] = 0.5;
  for (int level = 0; level < 3; ++level) {
    const double a0 = centre[active[0]];
    const double a1 = active.size() == 3 ? centre[active[1]] : 0.0;
    const int n = static_cast<int>(std::lround(2.0 * half_width / step));
    for (int i = 0; i <= n; ++i) {
      const double k0 = a0 - half_width + step * i;
      if (k0 < -1e-12 || k0 > 1.0 + 1e-12) continue;
      const int m = active.size() == 3 ? n : 0;
      for (int j = 0; j <= m; ++j) {
        const double k1 = active.size() == 3 ? a1 - half_width + step * j : 0.0;
        if (k1 < -1e-12 || k0 + k1 > 1.0 + 1e-12) continue;
        ByContactType kappa{};
        kappa[active[0]] = std::clamp(k0, 0.0, 1.0);
        if (active.size() == 3) {
          kappa[active[1]] = std::clamp(k1, 0.0, 1.0);
          kappa[active[2]] = std::max(0.0, 1.0 - kappa[active[0]] - kappa[active[1]]);
        } else {
          kappa[active[1]] = std::max(0.0, 1.0 - kappa[active[0]]);
        }
        const double misfit = extended_misfit(points, phi_0, phi_m, kappa, f_infinity);
        if (misfit < best_misfit) best_misfit = misfit, best = kappa;
      }
    }
    centre = best;
    half_width = 2.0 * step;
    step /= 10.0;
  }
  return best;
}

WyartCatesFit fit_wyart_cates(std::span<const FlowCurvePoint> input,
                              const WyartCatesFitSettings& settings) {
  if (input.size() < 2) throw std::invalid_argument("fit_wyart_cates: needs at least 2 stresses");
  std::vector<FlowCurvePoint> points(input.begin(), input.end());
  std::sort(points.begin(), points.end(),
            [](const FlowCurvePoint& a, const FlowCurvePoint& b) { return a.sigma < b.sigma; });
  WyartCatesFit r = fit_once(points, settings.plateau_tolerance);
  r.phi_0_error = r.phi_m_error = kNaN;
  for (std::size_t t = 0; t < kMostContactTypes; ++t) r.kappa_error[t] = r.delta_error[t] = kNaN;
  if (settings.bootstrap_samples < 2) return r;

  std::mt19937_64 rng(settings.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> phi_0s, phi_ms;
  std::array<std::vector<double>, kMostContactTypes> kappas, deltas;
  std::vector<FlowCurvePoint> drawn = points;
  for (int b = 0; b < settings.bootstrap_samples; ++b) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto& p = points[k];
      auto& q = drawn[k];
      q.eta_r = p.eta_r * std::exp(normal(rng) * p.eta_r_sem / p.eta_r);
      double f = 0.0;
      for (std::size_t t = 0; t < kMostContactTypes; ++t) {
        q.f_ij[t] = p.f_ij[t] > 0.0 ? std::max(0.0, p.f_ij[t] + normal(rng) * p.f_ij_sem[t]) : 0.0;
        f += q.f_ij[t];
      }
      q.f = f;
    }
    const WyartCatesFit s = fit_once(drawn, settings.plateau_tolerance);
    phi_0s.push_back(s.phi_0);
    phi_ms.push_back(s.phi_m);
    for (std::size_t t = 0; t < kMostContactTypes; ++t) {
      kappas[t].push_back(s.kappa[t]);
      deltas[t].push_back(s.delta[t]);
    }
  }
  auto spread = [](const std::vector<double>& v) {
    double sum = 0.0, sq = 0.0;
    std::size_t n = 0;
    for (double x : v)
      if (std::isfinite(x)) sum += x, sq += x * x, ++n;
    if (n < 2) return kNaN;
    const double mean = sum / static_cast<double>(n);
    return std::sqrt(
        std::max(0.0, (sq - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1)));
  };
  r.phi_0_error = spread(phi_0s);
  r.phi_m_error = spread(phi_ms);
  for (std::size_t t = 0; t < kMostContactTypes; ++t) {
    r.kappa_error[t] = r.f_infinity[t] > 0.0 ? spread(kappas[t]) : kNaN;
    r.delta_error[t] = r.f_infinity[t] > 0.0 ? spread(deltas[t]) : kNaN;
  }
  return r;
}

double interpolate_f(std::span<const FlowCurvePoint> sorted, double s) {
  if (sorted.empty()) return kNaN;
  if (s <= sorted.front().sigma) return sorted.front().f;
  if (s >= sorted.back().sigma) return sorted.back().f;
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    if (s > sorted[k].sigma) continue;
    const double x0 = std::log(sorted[k - 1].sigma), x1 = std::log(sorted[k].sigma);
    const double w = (std::log(s) - x0) / (x1 - x0);
    return (1.0 - w) * sorted[k - 1].f + w * sorted[k].f;
  }
  return sorted.back().f;
}

namespace {

double curve_misfit(const ExperimentalCurve& c, const std::vector<FlowCurvePoint>& sorted,
                    double sigma0, double phi_0, double lambda) {
  double sum = 0.0;
  for (std::size_t k = 0; k < c.sigma_pa.size(); ++k) {
    const double f = interpolate_f(sorted, c.sigma_pa[k] / sigma0);
    sum += log_misfit(c.eta_r[k], divergence_viscosity(c.phi, wyart_cates_jamming_fraction(
                                                                  f, phi_0, lambda * phi_0)));
  }
  return sum;
}

}  // namespace

ExperimentalFit fit_experiment(std::span<const ExperimentalCurve> curves, double lambda) {
  if (curves.empty()) throw std::invalid_argument("fit_experiment: no curves");
  if (!(lambda > 0.0 && lambda <= 1.0))
    throw std::invalid_argument("fit_experiment: lambda must be in (0, 1]");
  std::vector<std::vector<FlowCurvePoint>> sorted;
  double s_min = std::numeric_limits<double>::infinity(), s_max = 0.0;
  for (const auto& c : curves) {
    auto s = c.simulated;
    std::sort(s.begin(), s.end(),
              [](const FlowCurvePoint& a, const FlowCurvePoint& b) { return a.sigma < b.sigma; });
    sorted.push_back(std::move(s));
    for (double x : c.sigma_pa) s_min = std::min(s_min, x), s_max = std::max(s_max, x);
  }
  // phi_0 per curve for a given sigma0: phi_m = lambda phi_0 must exceed phi.
  auto best_phi_0 = [&](std::size_t k, double sigma0) {
    const double lo = curves[k].phi / lambda * (1.0 + 1e-9);
    const double hi = std::max(lo * 1.5, 1.0);
    return global_minimum(
        [&](double p0) { return curve_misfit(curves[k], sorted[k], sigma0, p0, lambda); }, lo, hi);
  };
  auto total = [&](double log_sigma0) {
    const double sigma0 = std::exp(log_sigma0);
    double sum = 0.0;
    for (std::size_t k = 0; k < curves.size(); ++k)
      sum += curve_misfit(curves[k], sorted[k], sigma0, best_phi_0(k, sigma0), lambda);
    return sum;
  };
  // sigma0 between a thousandth of the smallest and a thousand times the largest measured stress.
  const double log_sigma0 =
      global_minimum(total, std::log(s_min) - std::log(1e3), std::log(s_max) + std::log(1e3), 120);
  ExperimentalFit r;
  r.sigma0_pa = std::exp(log_sigma0);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const double p0 = best_phi_0(k, r.sigma0_pa);
    r.phi_0.push_back(p0);
    r.phi_m.push_back(lambda * p0);
    std::vector<double> eta;
    for (std::size_t i = 0; i < curves[k].sigma_pa.size(); ++i) {
      const double f = interpolate_f(sorted[k], curves[k].sigma_pa[i] / r.sigma0_pa);
      eta.push_back(
          divergence_viscosity(curves[k].phi, wyart_cates_jamming_fraction(f, p0, lambda * p0)));
      if (std::isfinite(eta.back())) sum += log_misfit(curves[k].eta_r[i], eta.back()), ++n;
    }
    r.eta_wc.push_back(std::move(eta));
  }
  r.rms_log_error = rms(sum, n);
  return r;
}

}  // namespace thicken
