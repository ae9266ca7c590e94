#include "thicken/simulation/window_statistics.hpp"

#include <cmath>
#include <limits>

#include "thicken/rheology/steady_state.hpp"
#include "thicken/rheology/window_viscosity.hpp"

namespace thicken {
namespace {

// Whether the window has the strain, time and stress of at least two samples, one each (a
// checkpoint of an older version has no strain and time samples, or fewer).
bool has_times(const WindowSamples& samples) {
  const auto strain = samples.find("strain"), time = samples.find("time"),
             sigma = samples.find("sigma_xz");
  return strain != samples.end() && time != samples.end() && sigma != samples.end() &&
         strain->second.size() >= 2 && strain->second.size() == sigma->second.size() &&
         time->second.size() == sigma->second.size();
}

}  // namespace

bool is_sampled(const std::string& column) {
  return column != "steps" && column != "rhs_evals" && column != "wall_seconds";
}

bool is_averaged(const std::string& column) {
  return is_sampled(column) && column != "strain" && column != "time" && column != "stage";
}

WindowStatistics window_statistics(const WindowSamples& samples) {
  WindowStatistics w;
  w.samples = samples.count("sigma_xz") ? samples.at("sigma_xz").size() : 0;
  // eta_r and shear_rate per output interval from time and strain: their means are time
  // averages.
  WindowSamples series = samples;
  const bool timed = has_times(samples);
  if (timed) {
    const auto& strain = series.at("strain");
    const auto& time = series.at("time");
    series["eta_r"] = interval_viscosities(strain, time, series.at("sigma_xz"));
    series["shear_rate"] = interval_shear_rates(strain, time);
  }
  for (const auto& [column, values] : series) {
    if (!is_averaged(column)) continue;
    const MeanWithError m = block_average(values);
    w.means[column] = {m.mean, m.sem};
  }
  // Strain over time across the window: the time-averaged rate.
  if (timed) {
    const auto& strain = samples.at("strain");
    const auto& time = samples.at("time");
    const double dt = time.back() - time.front();
    if (dt > 0.0) w.means["shear_rate"].mean = (strain.back() - strain.front()) / dt;
  }
  // Steady state: the halves of the window must agree for the viscosity and f.
  for (const char* column : {"eta_r", "f"}) {
    const auto it = series.find(column);
    if (it == series.end()) continue;
    const SteadyStateCheck c = check_steady_state(it->second);
    w.steady_checks[column] = {c.first_half.mean, c.second_half.mean, c.drift, c.drift_error,
                               c.steady};
    w.steady = w.steady && c.steady;
  }
  return w;
}

}  // namespace thicken
