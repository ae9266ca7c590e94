#pragma once
// `thicken run [SCENE.toml] [--out DIR] [--force]`, `thicken run --resume DIR`,
// `thicken run SCENE.toml --out DIR --resume-or-start` (what a sweep runs),
// `thicken run --resume DIR --rewrite-summary` (a complete run's summary recomputed).
#include <CLI/CLI.hpp>

#include <string>

namespace thicken::cli {

struct RunArguments {
  std::string scene;  // empty: the embedded default scene
  std::string out = "thicken-run";
  std::string resume;  // a run directory to continue from its checkpoint
  bool resume_or_start = false;
  bool rewrite_summary = false;  // with resume: recompute a complete run's summary.json
  bool force = false;
  bool quiet = false;
};

CLI::App* add_run_command(CLI::App& app, RunArguments& args);
int run_command(const RunArguments& args);  // exit code

}  // namespace thicken::cli
