#pragma once
// One run of a scene: integrate, write timeseries.csv, trajectory.xyz (on request), final.xyz and
// summary.json into an output directory. The layer that ties dynamics, integrator, rheology and
// io together; the CLI and the example drivers call it.
#include <filesystem>
#include <functional>
#include <limits>
#include <string_view>

#include <nlohmann/json.hpp>

#include "thicken/core/error.hpp"
#include "thicken/io/checkpoint_file.hpp"
#include "thicken/io/run_summary.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/scene/configuration.hpp"

namespace thicken {

struct Progress {
  double strain_done = 0.0;      // strain sheared so far in this run
  double strain_total = 0.0;     // strain this run will shear
  double wall_seconds = 0.0;     // since this process started the run (or resumed it)
  double strain_at_start = 0.0;  // strain_done when this process started (0, or a checkpoint's)
  double strain_per_second() const {
    return wall_seconds > 0 ? (strain_done - strain_at_start) / wall_seconds : 0.0;
  }
  double seconds_left() const;
};
using ProgressCallback = std::function<void(const Progress&)>;

// The scene's starting configuration, generated or read from file. Details (generation time,
// largest overlap left) go into *report when given.
Configuration make_initial_configuration(const RunSetup& setup, nlohmann::json* report = nullptr);

// For generated particles: refuses (InputError naming particles.count) a box too small for the
// scene's neighbour cutoff, before any particle is placed. make_initial_configuration calls it;
// a sweep calls it for every run before any runs.
void check_box_holds_neighbours(const RunSetup& setup);

struct RunOptions {
  std::filesystem::path output_directory;
  ProgressCallback progress;       // called after steps, at most a few times per second
  double progress_interval = 0.5;  // wall seconds between progress calls
  // Polled after every step and at every output: when it returns true the run writes a
  // checkpoint and its summary so far, and returns with status "stopped" (the CLI's SIGINT and
  // SIGTERM handler sets it).
  std::function<bool()> stop_requested;
  // A fault for tests of the failure handling: NaN right-hand sides from this strain on.
  double inject_nan_from_strain = std::numeric_limits<double>::infinity();
};

// A run that could not go on: its summary (status "failed", with the reason) and a checkpoint
// of its last good state are written before this is thrown. what() says what failed, where, and
// what to try.
class RunFailure : public Error {
 public:
  using Error::Error;
};

// Runs the setup from `initial` and returns the summary (also written to summary.json).
// The output directory must exist (io/output_directory prepares it). Checkpoints go to
// checkpoint.bin in it: every setup.output.checkpoint_interval of strain, at the end, on a stop
// request and on a failure. At each periodic checkpoint the integrator, neighbour list, spring
// layout and solver warm starts start afresh, exactly as a resumed run does, so that a run
// resumed from any checkpoint repeats the uninterrupted one to round-off.
RunSummary run_simulation(const RunSetup& setup, const Configuration& initial,
                          const RunOptions& options, const nlohmann::json& initial_report = {});

// Continues a run from a checkpoint of it (setup parsed from checkpoint.scene_text), appending to
// the outputs in options.output_directory after cutting them back to the checkpoint.
RunSummary resume_simulation(const RunSetup& setup, const Checkpoint& checkpoint,
                             const RunOptions& options);

// The summary of a complete run recomputed, integrating nothing: the window's samples read back
// from its timeseries.csv, the state and counters from its final checkpoint, and this version's
// analysis applied. Counters are the run's own (the restore adds no restart or neighbour build).
RunSummary rewrite_summary(const RunSetup& setup, const Checkpoint& checkpoint,
                           const RunOptions& options);

}  // namespace thicken
