#pragma once
// One run of a scene: integrate, write timeseries.csv, trajectory.xyz (on request), final.xyz and
// summary.json into an output directory. The layer that ties dynamics, integrator, rheology and
// io together; the CLI and the example drivers call it.
#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "thicken/io/scene_file.hpp"
#include "thicken/scene/configuration.hpp"

namespace thicken {

struct Progress {
  double strain_done = 0.0;   // strain sheared so far in this run
  double strain_total = 0.0;  // strain this run will shear
  double wall_seconds = 0.0;
  double strain_per_second() const { return wall_seconds > 0 ? strain_done / wall_seconds : 0.0; }
  double seconds_left() const;
};
using ProgressCallback = std::function<void(const Progress&)>;

// The scene's starting configuration, generated or read from file. Details (generation time,
// largest overlap left) go into *report when given.
Configuration make_initial_configuration(const RunSetup& setup, nlohmann::json* report = nullptr);

struct RunOptions {
  std::filesystem::path output_directory;
  ProgressCallback progress;       // called after steps, at most a few times per second
  double progress_interval = 0.5;  // wall seconds between progress calls
};

// Runs the setup from `initial` and returns the summary (also written to summary.json).
// The output directory must exist (io/output_directory prepares it).
nlohmann::json run_simulation(const RunSetup& setup, const Configuration& initial,
                              const RunOptions& options, const nlohmann::json& initial_report = {});

}  // namespace thicken
