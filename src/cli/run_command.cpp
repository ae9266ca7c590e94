#include "run_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "thicken/core/error.hpp"
#include "thicken/core/number_text.hpp"
#include "thicken/io/checkpoint_file.hpp"
#include "thicken/io/directory_lock.hpp"
#include "thicken/io/output_directory.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/run_in_directory.hpp"
#include "thicken/simulation/simulation.hpp"

namespace thicken::cli {
namespace {

// One progress line on stderr: redrawn in place on a terminal, a new line every 10 s otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter() : tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(const Progress& p) {
    if (!tty_ && p.strain_done < p.strain_total && p.wall_seconds - last_line_ < 10.0) return;
    last_line_ = p.wall_seconds;
    const double left = p.seconds_left();
    std::fprintf(stderr, "%sstrain %.4g / %.4g  %.3g strain/s  %s", tty_ ? "\r" : "", p.strain_done,
                 p.strain_total, p.strain_per_second(),
                 std::isfinite(left) ? "" : "time left unknown");
    if (std::isfinite(left)) std::fprintf(stderr, "%.0f s left   ", left);
    if (!tty_ || p.strain_done >= p.strain_total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool tty_;
  double last_line_ = -1e300;
};

// SIGINT / SIGTERM ask the run to stop at its next output or step (no checkpoint: the resume goes
// on from the last periodic one); a second one kills at once (the handler is reset by the first).
volatile std::sig_atomic_t stop_signal = 0;

extern "C" void request_stop(int signal_number) {
  stop_signal = signal_number;
}

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The failure tests' hook, THICKEN_FAULT=nan_rhs@<strain>: only in thicken-test-hooks, a build
// of this front end for the tests; the shipping `thicken` reads no such variable.
double nan_fault_strain() {
#ifdef THICKEN_TEST_HOOKS
  const char* fault = std::getenv("THICKEN_FAULT");
  if (!fault) return std::numeric_limits<double>::infinity();
  const std::string f = fault;
  const std::string prefix = "nan_rhs@";
  if (f.rfind(prefix, 0) != 0)
    throw InputError("THICKEN_FAULT", "\"" + f + "\"", "nan_rhs@<strain> (a test hook)");
  return std::stod(f.substr(prefix.size()));
#else
  return std::numeric_limits<double>::infinity();
#endif
}

void warn_unsteady(const std::map<std::string, HalvesCheck>& checks, const std::string& window,
                   const std::string& advice) {
  for (const auto& [column, c] : checks) {
    if (c.steady) continue;
    std::cerr << "thicken: warning: " << column << " is not steady over " << window;
    if (std::isfinite(c.drift_error))
      std::cerr << " (its halves' means " << c.first_half << " and " << c.second_half
                << " differ by more than 3 errors, " << c.drift_error << ")";
    else
      std::cerr << " (too few samples in the window to tell)";
    std::cerr << "; " << advice << "\n";
  }
}

// A protocol's flow curve: one line per stage, as stages.csv has it.
void print_stages(const RunSummary& summary) {
  const bool stress = control_of(summary).mode == "stress";
  std::cout << "stage  " << (stress ? "sigma/sigma0" : "shear_rate") << "  eta_r  f"
            << "  (stages.csv)\n";
  for (std::size_t k = 0; k < summary.stages.size(); ++k) {
    const StageSummary& st = summary.stages[k];
    std::cout << k << "  " << st.control_value << "  " << st.mean("eta_r") << "  " << st.mean("f")
              << (st.complete ? "" : "  (not complete)") << (st.steady ? "" : "  (not steady)")
              << "\n";
  }
}

void print_summary(const RunSummary& summary, const std::filesystem::path& out) {
  const auto dir = std::filesystem::absolute(out).lexically_normal();
  std::cout << "results in " << dir.string() << ": timeseries.csv, "
            << (summary.stages.empty() ? "" : "stages.csv, ") << "summary.json, final.xyz\n";
  if (!summary.stages.empty()) {
    print_stages(summary);
    std::cout << summary.wall_seconds << " s\n";
    for (std::size_t k = 0; k < summary.stages.size(); ++k)
      if (summary.stages[k].complete)
        warn_unsteady(summary.stages[k].steady_checks, "stage " + std::to_string(k) + "'s window",
                      "lengthen the stage's strain or move its average_from later");
    return;
  }
  if (const double eta = summary.mean("eta_r"); std::isfinite(eta))
    std::cout << "eta_r = " << eta << " (steady-state mean), " << summary.wall_seconds << " s\n";
  warn_unsteady(summary.steady_checks, "the averaging window",
                "lengthen [run] strain or move average_from later");
}

}  // namespace

CLI::App* add_run_command(CLI::App& app, RunArguments& args) {
  CLI::App* run = app.add_subcommand("run", "Shear a scene and write its results");
  run->add_option("scene", args.scene, "Scene file (TOML); the embedded default scene if omitted");
  run->add_option("--out,-o", args.out, "Output directory (must be new or empty)")
      ->capture_default_str();
  run->add_flag("--force", args.force, "Overwrite the results in an existing output directory");
  auto* resume = run->add_option("--resume", args.resume,
                                 "Continue the run in this directory from its last checkpoint "
                                 "(its scene is in the checkpoint; give no scene file)");
  run->add_flag("--resume-or-start", args.resume_or_start,
                "Continue --out from its checkpoint if it holds one of this scene, else start "
                "afresh there (overwriting): what a sweep runs");
  resume->excludes("--force")->excludes("--resume-or-start")->excludes("scene");
  run->add_flag("--rewrite-summary", args.rewrite_summary,
                "With --resume on a complete run: recompute summary.json from its timeseries and "
                "final checkpoint (the analysis of a newer version), integrating nothing")
      ->needs(resume);
  run->add_flag("--quiet,-q", args.quiet, "No progress line");
  return run;
}

int run_command(const RunArguments& args) {
  RunOptions options;
  if (!args.quiet) options.progress = ProgressPrinter{};
  options.inject_nan_from_strain = nan_fault_strain();
  options.stop_requested = [] { return stop_signal != 0; };

  RunRequest request;
  if (!args.resume.empty()) {
    request.directory = args.resume;
    request.directory_name = "--resume";
    request.start = RunStart::resume;
  } else {
    // The output directory is checked before the scene is read (its errors come first).
    if (args.out.empty()) throw InputError("--out", "\"\"", "a directory path (not empty)");
    request.setup = args.scene.empty() ? parse_scene(default_scene_text(), "<default scene>")
                                       : read_scene_file(args.scene);
    request.directory = args.out;
    request.directory_name = "--out";
    request.start = args.resume_or_start ? RunStart::resume_or_start
                    : args.force         ? RunStart::overwrite
                                         : RunStart::fresh;
  }
  request.rewrite_summary = args.rewrite_summary;
  const std::filesystem::path& out = request.directory;

  install_stop_handlers();
  const RunResult result = run_in_directory(request, options, std::cerr);
  if (result.already_complete) {
    std::cerr << "thicken: the run in " << out.string()
              << " is complete; nothing to do (--rewrite-summary recomputes its summary)\n";
    return 0;
  }
  const RunSummary& summary = result.summary;
  if (summary.status == RunStatus::stopped) {
    // A stop writes no checkpoint (Run::loop): the resume goes on from the last periodic one.
    std::cerr << "\nthicken: stopped by signal " << stop_signal << " at strain "
              << summary.final_strain;
    if (summary.last_checkpoint_strain)
      std::cerr << "; resume with: thicken run --resume " << out.string()
                << " (it goes on from the checkpoint at strain " << *summary.last_checkpoint_strain
                << " and repeats the uninterrupted run exactly)\n";
    else
      std::cerr << ", before its first checkpoint: nothing to resume; run it again with --force\n";
    return 128 + static_cast<int>(stop_signal);
  }
  if (summary.status == RunStatus::jammed && summary.jammed) {
    const JamReport& j = *summary.jammed;
    std::cerr << "thicken: shear-jammed at strain " << j.strain
              << ": in a time t = " << j.time_since_last_output << " the strain grew by only "
              << j.strain_since_last_output << " (eta_r > " << result.setup->output.jammed_viscosity
              << ", run.jammed_viscosity). Under stress control the suspension has stopped "
                 "flowing: it is past (frictional) jamming at this volume fraction and stress. "
                 "Results so far are in "
              << out.string() << '\n';
    return 3;
  }
  print_summary(summary, out);
  return 0;
}

}  // namespace thicken::cli
