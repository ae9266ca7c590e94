// An accuracy driver: two integrators from one start, each against a tight reference. Adaptive
// BDF at rtol 1e-3 (the default) and the fixed-step Euler baseline at disp_max 1e-3 (LF-DEM's
// setting) shear the same frictional, lubricated start by strain 0.05; the table gives each one's
// position error at the end (RMS over particles, in radii), its right-hand sides and wall time.
// examples/accuracy_study/accuracy_study.py does the same over whole ranges of settings.
//   compare_integrators [OUTPUT_DIRECTORY]      (default: ./compare_integrators_runs)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "thicken/io/configuration_file.hpp"
#include "thicken/io/output_directory.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/simulation.hpp"

using namespace thicken;

const char* kScene = R"(
[particles]
count = 150
volume_fraction = 0.5
size_ratio = 0.5
small_fraction = 0.5
seed = 3
[control]
mode = "stress"
shear_stress = 5.0
[terms.stokes_drag]
[terms.contact_spring]
normal_stiffness = 1000
[terms.lubrication]
[terms.friction]
[run]
strain = 0.05
output_interval = 0.01
)";

struct Outcome {
  Configuration final;
  RunSummary summary;
};

Outcome run(const std::filesystem::path& dir, const Configuration& start,
            const IntegratorSettings& integrator, double cg_tolerance) {
  RunSetup setup = parse_scene(kScene, "compare_integrators.cpp");
  setup.integrator = integrator;
  setup.force_balance.cg_tolerance = cg_tolerance;
  setup.force_balance.cg_probe_tolerance = cg_tolerance;
  RunOptions options;
  options.output_directory = dir;
  prepare_output_directory(dir, false);
  RunSummary summary = run_simulation(setup, start, options);
  return {read_configuration_file(dir / "final.xyz"), summary};
}

double rms_distance_in_radii(const Configuration& a, const Configuration& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    const Vec3 d = a.box.separation(a.particles.position[i], b.particles.position[i], a.strain);
    sum += d.squaredNorm() / (a.particles.radius[i] * a.particles.radius[i]);
  }
  return std::sqrt(sum / static_cast<double>(a.particles.size()));
}

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "compare_integrators_runs";
  const Configuration start = make_initial_configuration(parse_scene(kScene, "start"));

  IntegratorSettings reference, bdf, euler;
  reference.rtol = 1e-7;
  euler.method = IntegrationMethod::euler;
  euler.disp_max = 1e-3;
  const Outcome exact = run(out / "reference", start, reference, 1e-10);
  std::printf("%-22s %16s %10s %8s\n", "integrator", "position error", "rhs", "wall s");
  bool ok = true;
  for (const auto& [label, settings] :
       {std::pair{"bdf, rtol 1e-3", bdf}, {"euler, disp_max 1e-3", euler}}) {
    const Outcome o = run(out / (settings.method == IntegrationMethod::bdf ? "bdf" : "euler"),
                          start, settings, 0.01 * 1e-3);
    const double error = rms_distance_in_radii(o.final, exact.final);
    std::printf("%-22s %16.2e %10ld %8.2f\n", label, error, o.summary.solver.rhs_evals,
                o.summary.wall_seconds);
    ok = ok && o.summary.status == RunStatus::complete && error < 1e-2;
  }
  return ok ? 0 : 1;
}
