#pragma once
// Sweep files (TOML): one base scene and lists of values to vary; every combination is one run.
//
//   base = "scene.toml"            # relative to the sweep file
//   directory = "my_sweep"         # optional; default: the sweep file's name without .toml,
//                                  # next to it. Holds scenes/, runs/, logs/, flowcurve.csv
//   jobs = 2                       # optional; runs at a time (the CLI's --jobs wins)
//   [vary]                         # each key a dotted scene key or an alias, each value a list
//   shear_stress = [0.1, 1, 10]    # alias of control.shear_stress (sets control.mode = "stress")
//   xi = [0, 0.2, 1]               # alias of particles.small_fraction
//   "run.strain" = [1, 2]          # any scene key by its dotted name
// Aliases: shear_stress, shear_rate (with the control mode), xi, phi (particles.volume_fraction),
// seed (particles.seed). Several [[vary]] tables instead of one [vary] give the union of their
// products (e.g. other stresses for another composition). A [[vary]] table may name its own base
// scene (base = "scene_xi1.toml", e.g. a composition's pre-sheared start; the sweep's base is then
// optional) and a label its runs' names start with (name = "xi1"). Keys are taken in alphabetical
// order (TOML tables are unordered), the last fastest; a run's name joins label and value of
// each, e.g. "stress10_xi0.2" or "xi1_stress10". Every run's scene is validated before any run
// starts; at most 10000 runs.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace thicken {

struct SweepRun {
  std::string name;        // its directory name, e.g. "xi0.2_stress10"
  std::string scene_text;  // the base scene with this run's values (TOML)
};

struct SweepPlan {
  std::filesystem::path sweep_file;
  std::filesystem::path directory;
  int jobs = 2;
  std::vector<SweepRun> runs;

  std::filesystem::path scene_path(const SweepRun& r) const {
    return directory / "scenes" / (r.name + ".toml");
  }
  std::filesystem::path run_directory(const SweepRun& r) const {
    return directory / "runs" / r.name;
  }
  std::filesystem::path log_path(const SweepRun& r) const {
    return directory / "logs" / (r.name + ".log");
  }
};

SweepPlan read_sweep_file(const std::filesystem::path& path);
// The same from the sweep file's text: path names it in error messages, and base and directory
// are relative to its directory (the base scene is still read from disk).
SweepPlan parse_sweep(std::string_view text, const std::filesystem::path& path);

}  // namespace thicken
