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
#include <optional>

#include "thicken/core/error.hpp"
#include "thicken/core/number_text.hpp"
#include "thicken/io/checkpoint_file.hpp"
#include "thicken/io/directory_lock.hpp"
#include "thicken/io/output_directory.hpp"
#include "thicken/io/scene_file.hpp"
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

void print_summary(const RunSummary& summary, const std::filesystem::path& out) {
  const auto dir = std::filesystem::absolute(out).lexically_normal();
  std::cout << "results in " << dir.string() << ": timeseries.csv, summary.json, final.xyz\n";
  if (const double eta = summary.mean("eta_r"); std::isfinite(eta))
    std::cout << "eta_r = " << eta << " (steady-state mean), " << summary.wall_seconds << " s\n";
  for (const auto& [column, c] : summary.steady_checks) {
    if (c.steady) continue;
    std::cerr << "thicken: warning: " << column << " is not steady over the averaging window";
    if (std::isfinite(c.drift_error))
      std::cerr << " (its halves' means " << c.first_half << " and " << c.second_half
                << " differ by more than 3 errors, " << c.drift_error << ")";
    else
      std::cerr << " (too few samples in the window to tell)";
    std::cerr << "; lengthen [run] strain or move average_from later\n";
  }
}

bool summary_says_complete(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in, nullptr, false);
  return !j.is_discarded() && j.is_object() && j.value("status", "") == "complete";
}

// The checkpoint of a run directory, or nothing (with the reason) when it has none usable.
std::optional<Checkpoint> usable_checkpoint(const std::filesystem::path& dir, std::string& why) {
  const auto path = dir / "checkpoint.bin";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    why = "it has no checkpoint.bin";
    return std::nullopt;
  }
  try {
    return read_checkpoint_file(path);
  } catch (const InputError& e) {
    why = e.what();
    return std::nullopt;
  }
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

  // Validate everything before touching the output directory.
  std::optional<RunSetup> setup;
  std::optional<Checkpoint> checkpoint;
  std::filesystem::path out = args.out;
  if (args.resume.empty() && out.empty())
    throw InputError("--out", "\"\"", "a directory path (not empty)");
  // One writer per run directory: the lock is taken before its checkpoint is read or anything
  // in it is touched, and held until this process ends.
  std::optional<DirectoryLock> lock;
  if (!args.resume.empty()) {
    out = args.resume;
    std::error_code ec;
    if (!std::filesystem::is_directory(out, ec))
      throw InputError("--resume", "\"" + out.string() + "\"",
                       "a run directory (no such directory)");
    lock.emplace(out, "--resume");
    checkpoint = read_checkpoint_file(out / "checkpoint.bin");
    setup = parse_scene(checkpoint->scene_text, checkpoint->scene_origin,
                        checkpoint->scene_base_directory);
  } else {
    setup = args.scene.empty() ? parse_scene(default_scene_text(), "<default scene>")
                               : read_scene_file(args.scene);
    lock.emplace(out, "--out");
    if (args.resume_or_start) {
      std::string why;
      checkpoint = usable_checkpoint(out, why);
      if (checkpoint && checkpoint->scene_text != setup->source_text) {
        why = "its checkpoint is of another scene";
        checkpoint.reset();
      }
      if (checkpoint && checkpoint->complete && !summary_says_complete(out)) {
        why = "its summary.json is missing or damaged";
        checkpoint.reset();
      }
      if (!checkpoint && !lock->created_directory())
        std::cerr << "thicken: starting " << out.string() << " afresh: " << why << '\n';
    }
  }
  options.output_directory = out;
  if (args.rewrite_summary && checkpoint && !checkpoint->complete)
    throw InputError(
        "--rewrite-summary", "\"" + out.string() + "\"",
        "a complete run (this one stopped at strain " +
            number_text(checkpoint->configuration.strain - checkpoint->run_start_strain) +
            "; continue it with --resume alone)");
  if (checkpoint && checkpoint->complete && !args.rewrite_summary) {
    std::cerr << "thicken: the run in " << out.string()
              << " is complete; nothing to do (--rewrite-summary recomputes its summary)\n";
    return 0;
  }

  install_stop_handlers();
  RunSummary summary;
  if (checkpoint && checkpoint->complete) {
    // Nothing is left to integrate: the run only finishes again, with this version's analysis.
    std::cerr << "thicken: rewriting the summary of " << out.string() << '\n';
    summary = rewrite_summary(*setup, *checkpoint, options);
  } else if (checkpoint) {
    std::cerr << "thicken: resuming " << out.string() << " at strain "
              << checkpoint->configuration.strain - checkpoint->run_start_strain << " of "
              << setup->strain << '\n';
    summary = resume_simulation(*setup, *checkpoint, options);
  } else {
    nlohmann::json initial_report;
    std::optional<Configuration> made;
    try {
      prepare_output_directory(out, args.force || args.resume_or_start);
      made = make_initial_configuration(*setup, &initial_report);
    } catch (const InputError&) {
      lock->release_and_remove_if_unused();  // refused before any output: leave nothing
      throw;
    }
    const Configuration& initial = *made;
    std::cerr << "thicken: " << initial.particles.size() << " particles, box edge "
              << initial.box.edge() << ", shearing by " << setup->strain << '\n';
    summary = run_simulation(*setup, initial, options, initial_report);
  }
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
              << j.strain_since_last_output << " (eta_r > " << setup->output.jammed_viscosity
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
