#include "run_command.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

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

}  // namespace

CLI::App* add_run_command(CLI::App& app, RunArguments& args) {
  CLI::App* run = app.add_subcommand("run", "Shear a scene and write its results");
  run->add_option("scene", args.scene, "Scene file (TOML); the embedded default scene if omitted");
  run->add_option("--out,-o", args.out, "Output directory (must be new or empty)")
      ->capture_default_str();
  run->add_flag("--force", args.force, "Overwrite the results in an existing output directory");
  run->add_flag("--quiet,-q", args.quiet, "No progress line");
  return run;
}

int run_command(const RunArguments& args) {
  // Validate everything before touching the output directory.
  const RunSetup setup = args.scene.empty() ? parse_scene(default_scene_text(), "<default scene>")
                                            : read_scene_file(args.scene);
  prepare_output_directory(args.out, args.force);

  nlohmann::json initial_report;
  const Configuration initial = make_initial_configuration(setup, &initial_report);
  std::cerr << "thicken: " << initial.particles.size() << " particles, box edge "
            << initial.box.edge() << ", shearing by " << setup.strain << '\n';

  RunOptions options;
  options.output_directory = args.out;
  if (!args.quiet) options.progress = ProgressPrinter{};
  const auto summary = run_simulation(setup, initial, options, initial_report);

  const auto dir = std::filesystem::absolute(args.out).lexically_normal();
  std::cout << "results in " << dir.string() << ": timeseries.csv, summary.json, final.xyz\n";
  if (summary.contains("eta_r") && summary["eta_r"]["mean"].is_number())
    std::cout << "eta_r = " << summary["eta_r"]["mean"].get<double>() << " (steady-state mean), "
              << summary["wall_seconds"].get<double>() << " s\n";
  const auto& steady = summary["steady_state"];
  for (const char* column : {"eta_r", "f"}) {
    if (!steady.contains(column) || steady[column]["steady"].get<bool>()) continue;
    const auto& c = steady[column];
    std::cerr << "thicken: warning: " << column << " is not steady over the averaging window";
    if (c["drift_error"].is_number())
      std::cerr << " (its halves' means " << c["first_half"].get<double>() << " and "
                << c["second_half"].get<double>() << " differ by more than 3 errors, "
                << c["drift_error"].get<double>() << ")";
    else
      std::cerr << " (too few samples in the window to tell)";
    std::cerr << "; lengthen [run] strain or move average_from later\n";
  }
  return 0;
}

}  // namespace thicken::cli
