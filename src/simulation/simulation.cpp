#include "thicken/simulation/simulation.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "thicken/core/error.hpp"
#include "thicken/core/version.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/cvode_integrator.hpp"
#include "thicken/io/configuration_file.hpp"
#include "thicken/io/csv_writer.hpp"
#include "thicken/rheology/steady_state.hpp"
#include "thicken/rheology/stress.hpp"
#include "thicken/scene/initial_configuration.hpp"

namespace thicken {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct ConfigurationSource {
  const RunSetup& setup;
  nlohmann::json* report;
  Configuration operator()(const GeneratedParticles& g) const {
    GenerationReport r;
    Configuration c = generate_configuration(g, &r);
    if (report)
      *report = {{"source", "generated"},
                 {"wall_seconds", r.wall_seconds},
                 {"largest_overlap", r.largest_overlap},
                 {"relaxation_sweeps", r.relaxation_sweeps},
                 {"large_count", r.large_count},
                 {"small_count", r.small_count},
                 {"box_edge", c.box.edge()}};
    return c;
  }
  Configuration operator()(const ParticlesFromFile& f) const {
    Configuration c = read_configuration_file(f.path);
    if (report)
      *report = {
          {"source", "file"}, {"path", f.path}, {"strain", c.strain}, {"box_edge", c.box.edge()}};
    return c;
  }
};

// The columns of timeseries.csv; the stress parts depend on the scene's terms (docs/user-guide.md).
std::vector<std::string> timeseries_columns(const Observation& o) {
  std::vector<std::string> c = {"strain", "time", "shear_rate", "sigma_xz"};
  for (const auto& part : o.stress_parts) c.push_back("sigma_xz_" + part.name);
  for (const char* name :
       {"eta_r", "N1", "N2", "pressure", "Z", "contacts", "largest_overlap", "steps", "rhs_evals"})
    c.push_back(name);
  return c;
}

std::vector<double> timeseries_row(const Observation& o, const IntegratorStatistics& s) {
  const Mat3& total = o.total_stress;
  std::vector<double> row = {o.strain, o.time, o.shear_rate, total(kFlow, kGradient)};
  for (const auto& part : o.stress_parts) row.push_back(part.stress(kFlow, kGradient));
  const double z =
      o.particles ? 2.0 * static_cast<double>(o.contacts) / static_cast<double>(o.particles) : 0.0;
  row.insert(
      row.end(),
      {relative_viscosity(total, o.shear_rate), first_normal_stress_difference(total),
       second_normal_stress_difference(total), pressure(total), z, static_cast<double>(o.contacts),
       o.largest_overlap, static_cast<double>(s.steps), static_cast<double>(s.rhs_evals)});
  return row;
}

// Columns that are counters or coordinates, not observables: not averaged.
bool is_averaged(const std::string& column) {
  return column != "strain" && column != "time" && column != "steps" && column != "rhs_evals";
}

nlohmann::json solver_json(const IntegratorStatistics& s) {
  return {{"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"linear_rhs_evals", s.linear_rhs_evals},
          {"error_test_failures", s.error_test_failures},
          {"nonlinear_iterations", s.nonlinear_iterations},
          {"nonlinear_failures", s.nonlinear_failures},
          {"linear_iterations", s.linear_iterations},
          {"root_evals", s.root_evals},
          {"restarts", s.restarts}};
}

}  // namespace

double Progress::seconds_left() const {
  const double rate = strain_per_second();
  return rate > 0 ? (strain_total - strain_done) / rate : std::numeric_limits<double>::infinity();
}

Configuration make_initial_configuration(const RunSetup& setup, nlohmann::json* report) {
  return std::visit(ConfigurationSource{setup, report}, setup.scene.particles);
}

nlohmann::json run_simulation(const RunSetup& setup, const Configuration& initial,
                              const RunOptions& options, const nlohmann::json& initial_report) {
  const auto wall0 = Clock::now();
  const auto& dir = options.output_directory;
  SuspensionDynamics system(initial, setup.scene, setup.neighbours);
  std::vector<double> y = system.initial_state();
  CvodeIntegrator integrator(system, setup.integrator, initial.time, y);

  const double strain0 = initial.strain;
  const double interval = setup.output.interval;
  const auto outputs = static_cast<long>(std::llround(std::floor(setup.strain / interval + 1e-9)));

  Observation first = system.observe(initial.time, y);
  CsvWriter timeseries(dir / "timeseries.csv", timeseries_columns(first));
  std::map<std::string, std::vector<double>> window_samples;
  auto record = [&](const Observation& o) {
    const auto row = timeseries_row(o, integrator.statistics());
    timeseries.write_row(row);
    const double done = o.strain - strain0;
    if (!setup.average.contains(done + 1e-12) && !setup.average.contains(done - 1e-12)) return;
    for (std::size_t k = 0; k < row.size(); ++k)
      if (is_averaged(timeseries.columns()[k]))
        window_samples[timeseries.columns()[k]].push_back(row[k]);
  };
  record(first);

  std::ofstream trajectory;
  const double traj_interval = setup.output.trajectory_interval;
  double next_frame = strain0;
  auto maybe_frame = [&](double t, std::span<const double> state) {
    if (traj_interval <= 0.0) return;
    const double strain = system.strain_at(t);
    if (strain + 1e-9 < next_frame) return;
    if (!trajectory.is_open()) trajectory.open(dir / "trajectory.xyz");
    write_xyz_frame(trajectory, system.configuration(t, state));
    trajectory.flush();
    if (!trajectory) throw Error("writing " + (dir / "trajectory.xyz").string() + " failed");
    next_frame += traj_interval;
  };
  maybe_frame(initial.time, y);

  Progress progress{0.0, setup.strain, 0.0};
  auto last_progress = Clock::now();
  for (long k = 1; k <= outputs; ++k) {
    const double strain_k =
        k == outputs && std::abs(static_cast<double>(outputs) * interval - setup.strain) < 1e-9
            ? strain0 + setup.strain
            : strain0 + static_cast<double>(k) * interval;
    const double t_k = system.time_for_strain(strain_k);
    while (integrator.step(t_k) != CvodeIntegrator::StepResult::reached) {
      if (options.progress && seconds_since(last_progress) >= options.progress_interval) {
        progress.strain_done = system.strain_at(integrator.time()) - strain0;
        progress.wall_seconds = seconds_since(wall0);
        options.progress(progress);
        last_progress = Clock::now();
      }
    }
    record(system.observe(integrator.time(), integrator.state()));
    maybe_frame(integrator.time(), integrator.state());
  }
  const double t_end = integrator.time();
  write_configuration_file(dir / "final.xyz", system.configuration(t_end, integrator.state()));

  nlohmann::json summary;
  summary["version"] = std::string(version());
  summary["scene"] = to_json(setup);
  summary["initial_configuration"] = initial_report;
  summary["averaging_window"] = {
      {"from", setup.average.from},
      {"to", setup.average.to},
      {"measured_from", "start of this run"},
      {"samples", window_samples.empty() ? 0 : window_samples.begin()->second.size()}};
  for (const auto& [column, values] : window_samples) {
    const MeanWithError m = block_average(values);
    summary[column] = {{"mean", m.mean},
                       {"sem", std::isnan(m.sem) ? nlohmann::json() : nlohmann::json(m.sem)}};
  }
  const auto stats = integrator.statistics();
  summary["solver"] = solver_json(stats);
  summary["solver"]["method"] = setup.integrator.method == IntegrationMethod::bdf ? "bdf" : "adams";
  summary["neighbour_builds"] = system.neighbour_builds();
  summary["final_strain"] = system.strain_at(t_end);
  summary["wall_seconds"] = seconds_since(wall0);
  progress.strain_done = setup.strain;
  progress.wall_seconds = summary["wall_seconds"];
  if (options.progress) options.progress(progress);

  std::ofstream out(dir / "summary.json");
  out << summary.dump(2) << '\n';
  if (!out) throw Error("writing " + (dir / "summary.json").string() + " failed");
  return summary;
}

}  // namespace thicken
