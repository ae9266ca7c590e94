#pragma once
// A run in its output directory, as `thicken run` makes it (and every other front end through
// this one function): the directory's lock, a fresh start, a resume from its checkpoint or the
// choice between them, and the run itself (simulation/simulation). Nothing is written before the
// request is validated, and nothing of an earlier run is overwritten unless asked.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "thicken/io/run_summary.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/simulation.hpp"

namespace thicken {

enum class RunStart {
  fresh,            // into a new or empty directory
  overwrite,        // fresh, removing the files of an earlier run there
  resume,           // from the directory's checkpoint, with the scene stored in it
  resume_or_start,  // resume if the directory holds a checkpoint of this scene, else overwrite
};

struct RunRequest {
  std::optional<RunSetup> setup;  // the scene; not with RunStart::resume
  std::filesystem::path directory;
  RunStart start = RunStart::fresh;
  // With RunStart::resume on a complete run: its summary recomputed from its timeseries and
  // final checkpoint (a newer version's analysis), integrating nothing.
  bool rewrite_summary = false;
  // How messages name the directory (the CLI's "--out" or "--resume").
  std::string directory_name = "directory";
};

struct RunResult {
  RunSummary summary;
  std::optional<RunSetup> setup;  // the scene that ran (a resume's from its checkpoint)
  // The directory held a complete run and nothing was asked of it: summary is not set.
  bool already_complete = false;
};

// Runs the request; what it does before the run (a resume, a fresh start and why) goes to log.
// Bad requests are InputErrors naming the directory and the reason; a failed run is a
// RunFailure (simulation.hpp), with its summary and last checkpoint written.
RunResult run_in_directory(const RunRequest& request, const RunOptions& options, std::ostream& log);

}  // namespace thicken
