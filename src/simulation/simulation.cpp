#include "thicken/simulation/simulation.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "thicken/core/error.hpp"
#include "thicken/core/version.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/integrator.hpp"
#include "thicken/io/configuration_file.hpp"
#include "thicken/io/contact_file.hpp"
#include "thicken/io/csv_writer.hpp"
#include "thicken/rheology/contact_statistics.hpp"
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

// One row of timeseries.csv as (column, value); the stress parts and the friction columns depend
// on the scene's terms (docs/user-guide.md).
std::vector<std::pair<std::string, double>> timeseries_entries(const Observation& o,
                                                               const IntegratorStatistics& s,
                                                               double wall_seconds) {
  const Mat3& total = o.total_stress;
  std::vector<std::pair<std::string, double>> e = {{"strain", o.strain},
                                                   {"time", o.time},
                                                   {"shear_rate", o.shear_rate},
                                                   {"sigma_xz", total(kFlow, kGradient)}};
  for (const auto& part : o.stress_parts)
    e.emplace_back("sigma_xz_" + part.name, part.stress(kFlow, kGradient));
  e.insert(e.end(), {{"eta_r", relative_viscosity(total, o.shear_rate)},
                     {"N1", first_normal_stress_difference(total)},
                     {"N2", second_normal_stress_difference(total)},
                     {"pressure", pressure(total)},
                     {"Z", contact_number(o)},
                     {"contacts", static_cast<double>(o.contacts)}});
  for (int t = 0; t < 3; ++t)
    e.emplace_back(std::string("contacts_") + contact_type_name(t),
                   static_cast<double>(o.contacts_by_type[static_cast<std::size_t>(t)]));
  if (o.has_friction) {
    const ContactFractions f = contact_fractions(o);
    for (int t = 0; t < 3; ++t)
      e.emplace_back(std::string("frictional_") + contact_type_name(t),
                     static_cast<double>(o.frictional_by_type[static_cast<std::size_t>(t)]));
    e.emplace_back("f", f.f);
    for (int t = 0; t < 3; ++t)
      e.emplace_back(std::string("f_") + contact_type_name(t),
                     f.f_by_type[static_cast<std::size_t>(t)]);
    e.emplace_back("sliding_fraction", f.sliding_fraction);
  }
  e.insert(e.end(), {{"largest_overlap", o.largest_overlap},
                     {"steps", static_cast<double>(s.steps)},
                     {"rhs_evals", static_cast<double>(s.rhs_evals)},
                     {"wall_seconds", wall_seconds}});
  return e;
}

std::vector<std::string> timeseries_columns(const Observation& o) {
  std::vector<std::string> c;
  for (const auto& [name, value] : timeseries_entries(o, {}, 0.0)) c.push_back(name);
  return c;
}

std::vector<double> timeseries_row(const Observation& o, const IntegratorStatistics& s,
                                   double wall_seconds) {
  std::vector<double> row;
  for (const auto& [name, value] : timeseries_entries(o, s, wall_seconds)) row.push_back(value);
  return row;
}

// Columns that are counters or coordinates, not observables: not averaged.
bool is_averaged(const std::string& column) {
  return column != "strain" && column != "time" && column != "steps" && column != "rhs_evals" &&
         column != "wall_seconds";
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
          {"roots_found", s.roots_found},
          {"restarts", s.restarts}};
}

nlohmann::json force_balance_json(const ResistanceSolverStatistics& s,
                                  const ForceBalanceSettings& settings) {
  return {{"solver", linear_solver_name(settings.solver)},
          {"factorizations", s.factorizations},
          {"symbolic_analyses", s.symbolic_analyses},
          {"solves", s.solves},
          {"cg_iterations", s.cg_iterations},
          {"matrix_non_zeros", s.matrix_non_zeros},
          {"factor_non_zeros", s.factor_non_zeros},
          {"factorize_seconds", s.factorize_seconds},
          {"solve_seconds", s.solve_seconds}};
}

}  // namespace

double Progress::seconds_left() const {
  const double rate = strain_per_second();
  return rate > 0 ? (strain_total - strain_done) / rate : std::numeric_limits<double>::infinity();
}

Configuration make_initial_configuration(const RunSetup& setup, nlohmann::json* report) {
  return std::visit(ConfigurationSource{setup, report}, setup.scene.particles);
}

namespace {

// The time in [t_lo, t_hi] (the last step) at which the interpolated strain equals target:
// false position with the Illinois modification on CVODE's interpolant (no right-hand sides).
double time_at_strain(const Integrator& integrator, std::size_t strain_index, double target,
                      double t_lo, double s_lo, double t_hi, double s_hi,
                      std::vector<double>& buffer) {
  if (s_hi == target) return t_hi;
  int side = 0;
  for (int it = 0; it < 100 && t_hi - t_lo > 1e-15 * std::max(1.0, std::abs(t_hi)); ++it) {
    const double t = (s_hi == s_lo) ? 0.5 * (t_lo + t_hi)
                                    : t_hi - (s_hi - target) * (t_hi - t_lo) / (s_hi - s_lo);
    integrator.interpolate(std::clamp(t, t_lo, t_hi), buffer);
    const double s = buffer[strain_index] - target;
    if (std::abs(s) <= 1e-14 * std::max(1.0, std::abs(target))) return t;
    if ((s > 0) == (s_hi - target > 0)) {
      t_hi = t;
      s_hi = buffer[strain_index];
      if (side == 1) s_lo = target + 0.5 * (s_lo - target);
      side = 1;
    } else {
      t_lo = t;
      s_lo = buffer[strain_index];
      if (side == -1) s_hi = target + 0.5 * (s_hi - target);
      side = -1;
    }
  }
  return 0.5 * (t_lo + t_hi);
}

}  // namespace

nlohmann::json run_simulation(const RunSetup& setup, const Configuration& initial,
                              const RunOptions& options, const nlohmann::json& initial_report) {
  const auto wall0 = Clock::now();
  const auto& dir = options.output_directory;
  SuspensionDynamics system(initial, setup.scene, setup.neighbours, setup.force_balance);
  const std::size_t strain_index = system.strain_index();
  std::vector<double> y = system.initial_state();
  const auto integrator_owner = make_integrator(system, setup.integrator, initial.time, y);
  Integrator& integrator = *integrator_owner;

  const double strain0 = initial.strain;
  const double interval = setup.output.interval;
  const auto outputs = static_cast<long>(std::llround(std::floor(setup.strain / interval + 1e-9)));
  // Output k is at strain0 + k * interval; the last one exactly at strain0 + strain.
  auto output_strain = [&](long k) {
    return k == outputs && std::abs(static_cast<double>(outputs) * interval - setup.strain) < 1e-9
               ? strain0 + setup.strain
               : strain0 + static_cast<double>(k) * interval;
  };

  Observation first = system.observe(initial.time, y);
  CsvWriter timeseries(dir / "timeseries.csv", timeseries_columns(first));
  std::map<std::string, std::vector<double>> window_samples;
  auto record = [&](const Observation& o) {
    const auto row = timeseries_row(o, integrator.statistics(), seconds_since(wall0));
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
    if (system.strain(state) + 1e-9 < next_frame) return;
    if (!trajectory.is_open()) trajectory.open(dir / "trajectory.xyz");
    write_xyz_frame(trajectory, system.configuration(t, state));
    trajectory.flush();
    if (!trajectory) throw Error("writing " + (dir / "trajectory.xyz").string() + " failed");
    next_frame += traj_interval;
  };
  maybe_frame(initial.time, y);

  // Step freely and interpolate the outputs: the strain is a state variable (it is the time
  // integral of a rate that stress control decides), so output times are found on the
  // interpolant, at no cost in right-hand sides.
  Progress progress{0.0, setup.strain, 0.0};
  auto last_progress = Clock::now();
  std::size_t next_snapshot = 0;  // index into setup.output.contact_strains
  if (!setup.output.contact_strains.empty() && setup.output.contact_strains[0] <= 1e-9) {
    write_contact_file(dir / "contacts_0.csv", strain0, system.contact_records(y));
    while (next_snapshot < setup.output.contact_strains.size() &&
           setup.output.contact_strains[next_snapshot] <= 1e-9)
      ++next_snapshot;
  }
  double t_prev = integrator.time(), s_prev = system.strain(integrator.state());
  double t_last_output = t_prev;
  for (long k = 1; k <= outputs;) {
    const auto result = integrator.step();
    y.resize(system.dimension());
    const double t_now = integrator.time(), s_now = integrator.state()[strain_index];
    while (k <= outputs && s_now >= output_strain(k)) {
      const double t_k = time_at_strain(integrator, strain_index, output_strain(k), t_prev, s_prev,
                                        t_now, s_now, y);
      integrator.interpolate(t_k, y);
      y[strain_index] = output_strain(k);  // exact, not within the root tolerance
      const bool snapshot =
          next_snapshot < setup.output.contact_strains.size() &&
          output_strain(k) - strain0 >= setup.output.contact_strains[next_snapshot] - 1e-9;
      const Observation o = system.observe(t_k, y, snapshot);
      record(o);
      if (snapshot) {
        write_contact_file(dir / ("contacts_" + std::to_string(next_snapshot) + ".csv"), o.strain,
                           o.contact_records);
        // Requested strains that fall on the same output share its file.
        while (next_snapshot < setup.output.contact_strains.size() &&
               output_strain(k) - strain0 >= setup.output.contact_strains[next_snapshot] - 1e-9)
          ++next_snapshot;
      }
      maybe_frame(t_k, y);
      integrator.output_reached();
      t_last_output = t_k;
      ++k;
    }
    // Events (and, in the next step, a new spring-slot layout) come after the outputs, which
    // interpolate on the last step.
    if (result == Integrator::StepResult::root) integrator.handle_roots();
    t_prev = t_now;
    s_prev = s_now;
    if (options.progress && seconds_since(last_progress) >= options.progress_interval) {
      progress.strain_done = s_now - strain0;
      progress.wall_seconds = seconds_since(wall0);
      options.progress(progress);
      last_progress = Clock::now();
    }
  }
  // y holds the state at the last output (strain0 + strain).
  write_configuration_file(dir / "final.xyz", system.configuration(t_last_output, y));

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
  // Steady state (M9): the halves of the window must agree for the viscosity and f.
  nlohmann::json steady = {{"tolerance_errors", 3.0}, {"steady", true}};
  for (const char* column : {"eta_r", "f"}) {
    const auto it = window_samples.find(column);
    if (it == window_samples.end()) continue;
    const SteadyStateCheck c = check_steady_state(it->second);
    auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    steady[column] = {{"first_half", number(c.first_half.mean)},
                      {"second_half", number(c.second_half.mean)},
                      {"drift", number(c.drift)},
                      {"drift_error", number(c.drift_error)},
                      {"steady", c.steady}};
    steady["steady"] = steady["steady"].get<bool>() && c.steady;
  }
  summary["steady_state"] = steady;
  const auto stats = integrator.statistics();
  summary["solver"] = solver_json(stats);
  summary["solver"]["method"] = integration_method_name(setup.integrator.method);
  if (const auto* ls = system.solver_statistics())
    summary["force_balance"] = force_balance_json(*ls, setup.force_balance);
  summary["neighbour_builds"] = system.neighbour_builds();
  {
    const auto& t = system.time_split();
    const double wall = seconds_since(wall0);
    summary["time_split"] = {{"neighbours", t.neighbours},
                             {"pair_terms", t.pair_terms},
                             {"friction", t.friction},
                             {"assembly", t.assembly},
                             {"factorize", t.factorize},
                             {"solve", t.solve},
                             {"events", t.events},
                             {"relayout", t.relayout},
                             {"integrator_and_outputs", wall - t.total()}};
  }
  if (system.has_friction()) {
    const auto& ev = system.events();
    summary["events"] = {{"friction_on", ev.friction_on},
                         {"friction_off", ev.friction_off},
                         {"stick_to_slide", ev.stick_to_slide},
                         {"slide_to_stick", ev.slide_to_stick},
                         {"relayouts", ev.relayouts},
                         {"restarts", stats.restarts},
                         {"root_function_evals", stats.root_evals},
                         // Root functions depend on positions and springs only (no velocities):
                         // locating an event costs no right-hand side.
                         {"rhs_evals_locating_roots", 0}};
  }
  summary["final_strain"] = system.strain(y);
  summary["final_time"] = t_last_output;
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
