#pragma once
// A sweep on disk (io/sweep_file): which runs are complete, the flow curve of those that are,
// and the files a Slurm job array needs. Running the runs is the CLI's business (processes).
#include <filesystem>
#include <string>
#include <vector>

#include "thicken/io/flow_curve_file.hpp"
#include "thicken/io/sweep_file.hpp"

namespace thicken {

// Complete: the run's summary.json says status "complete" (a stopped or failed run writes one
// too, with its status; a run that is interrupted is resumed from its checkpoint, see
// `thicken run --resume-or-start`).
bool run_is_complete(const SweepPlan& plan, const SweepRun& run);

// Writes scenes/<name>.toml for every run (unchanged files are left alone).
void write_sweep_scenes(const SweepPlan& plan);

// The command that performs one run, as a shell line (absolute paths, quoted).
std::string run_command_line(const SweepPlan& plan, const SweepRun& run,
                             const std::filesystem::path& executable);

// flowcurve.csv from every complete run, in plan order; the names of incomplete runs in missing.
void collect_flow_curve(const SweepPlan& plan, std::vector<std::string>& missing);

// commands.txt (one run's command per line) and sweep.slurm, a job array with one task per line.
// Returns the path of the script.
std::filesystem::path write_slurm_files(const SweepPlan& plan,
                                        const std::filesystem::path& executable);

}  // namespace thicken
