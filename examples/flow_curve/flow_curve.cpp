// A frictional flow curve of four stresses, printed as a table: a small lubricated bidisperse
// suspension (N = 200, phi = 0.55) with critical-load friction thickens as f rises, each stress run
// from a generated start through the same library calls as `thicken run` (parse_scene,
// make_initial_configuration, run_simulation).
//   flow_curve [OUTPUT_DIRECTORY]      (default: ./flow_curve_runs; it must not hold results)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "thicken/io/output_directory.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/simulation.hpp"

using namespace thicken;

const char* kScene = R"(
[particles]
count = 200
volume_fraction = 0.55
size_ratio = 0.5
small_fraction = 0.5
seed = 3
[control]
mode = "stress"
shear_stress = 1.0
[terms.stokes_drag]
[terms.contact_spring]
normal_stiffness = 1e4
[terms.lubrication]
[terms.friction]
[run]
strain = 0.5
average_from = 0.25
)";

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "flow_curve_runs";
  std::printf("%14s %10s %8s %8s\n", "sigma/sigma0", "eta_r", "f", "Z");
  for (const double stress : {0.3, 1.0, 3.0, 30.0}) {
    RunSetup setup = parse_scene(kScene, "flow_curve.cpp");
    std::get<StressControl>(setup.scene.control).shear_stress = stress;
    RunOptions options;
    char name[32];
    std::snprintf(name, sizeof name, "stress%g", stress);
    options.output_directory = out / name;
    prepare_output_directory(options.output_directory, false);
    const RunSummary s = run_simulation(setup, make_initial_configuration(setup), options);
    if (s.status != RunStatus::complete) return 1;
    std::printf("%14g %10.2f %8.3f %8.2f\n", stress, s.mean("eta_r"), s.mean("f"), s.mean("Z"));
  }
  return 0;
}
