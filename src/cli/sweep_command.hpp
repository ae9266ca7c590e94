#pragma once
// `thicken sweep SWEEP.toml [--jobs K] [--emit slurm] [--collect]`: runs every combination of a
// sweep file as its own `thicken run` process, at most K at a time; skips runs already complete
// (so an interrupted sweep resumes); writes flowcurve.csv. --emit slurm writes a job array
// instead of running; --collect only assembles flowcurve.csv.
#include <CLI/CLI.hpp>

#include <string>

namespace thicken::cli {

struct SweepArguments {
  std::string sweep;
  int jobs = 0;  // 0: the sweep file's (default 2)
  std::string emit;
  bool collect = false;
};

CLI::App* add_sweep_command(CLI::App& app, SweepArguments& args);
int sweep_command(const SweepArguments& args);

}  // namespace thicken::cli
