#pragma once
// The viscosity of a run over its averaging window, from the samples at fixed strain intervals.
//
// Each output interval k (between samples k and k + 1) has an exact mean shear rate,
// d gamma_k / dt_k, whatever the rate did inside it. Its viscosity is the interval's mean stress
// times dt_k / d gamma_k. The intervals span equal strains, so the plain mean of these interval
// viscosities is <sigma>_t / <gamma_dot>_t: time-averaged stress over time-averaged rate, what a
// rheometer reports. The mean of the instantaneous samples sigma / gamma_dot is not: under stress
// control at low stress the rate fluctuates through zero, and the few smallest rates (or
// negative ones) dominate it.
#include <span>
#include <vector>

namespace thicken {

// sigma_k dt_k / d gamma_k per interval, sigma_k the mean of the interval's two end samples
// (exact under stress control). Intervals with no strain are skipped. Needs equal-length inputs.
std::vector<double> interval_viscosities(std::span<const double> strain,
                                         std::span<const double> time,
                                         std::span<const double> sigma_xz);

// d gamma_k / dt_k per interval (intervals of zero duration skipped).
std::vector<double> interval_shear_rates(std::span<const double> strain,
                                         std::span<const double> time);

}  // namespace thicken
