#pragma once
// What a run reports of an averaging window (model M9): each observable's block-averaged mean and
// error over the window's samples, eta_r and the shear rate as time averages (per output interval,
// rheology/window_viscosity), and the steady-state check of eta_r and f. The run's own window and
// each stage of a protocol are summarised alike.
#include <map>
#include <string>
#include <vector>

#include "thicken/io/run_summary.hpp"

namespace thicken {

// Samples by timeseries column: strain and time, and the observables.
using WindowSamples = std::map<std::string, std::vector<double>>;

struct WindowStatistics {
  std::size_t samples = 0;
  std::map<std::string, WindowMean> means;  // every averaged column, eta_r and shear_rate
  bool steady = true;
  std::map<std::string, HalvesCheck> steady_checks;  // eta_r and f
};

// Columns kept for a window: every observable, and strain and time for the time averages.
bool is_sampled(const std::string& column);
// Columns summarised as a mean and error.
bool is_averaged(const std::string& column);

WindowStatistics window_statistics(const WindowSamples& samples);

}  // namespace thicken
