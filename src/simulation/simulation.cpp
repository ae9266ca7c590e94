#include "thicken/simulation/simulation.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>

#include "thicken/core/error.hpp"
#include "thicken/core/number_text.hpp"
#include "thicken/core/version.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/integrator.hpp"
#include "thicken/io/configuration_file.hpp"
#include "thicken/io/contact_file.hpp"
#include "thicken/io/csv_writer.hpp"
#include "thicken/io/file_sync.hpp"
#include "thicken/io/flow_curve_file.hpp"
#include "thicken/io/statistics_json.hpp"
#include "thicken/rheology/contact_statistics.hpp"
#include "thicken/rheology/stress.hpp"
#include "thicken/scene/initial_configuration.hpp"
#include "thicken/simulation/stage_summaries.hpp"
#include "thicken/simulation/timeseries_row.hpp"
#include "thicken/simulation/window_statistics.hpp"

namespace thicken {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The composition a configuration holds, which the flow curve reports as a run's xi and phi when
// the scene has no small_fraction. "small" is the smallest size class (label 2 of two).
nlohmann::json composition_json(const Configuration& c) {
  double small_volume = 0.0, volume = 0.0;
  int small = 0;
  const auto smallest = static_cast<Species>(c.particles.labels());
  for (std::size_t k = 0; k < c.particles.size(); ++k) {
    const double a = c.particles.radius[k];
    const double v = 4.0 / 3.0 * std::numbers::pi * a * a * a;
    volume += v;
    if (c.particles.species[k] == smallest) {
      small_volume += v;
      ++small;
    }
  }
  return {{"large_count", static_cast<int>(c.particles.size()) - small},
          {"small_count", small},
          {"small_fraction", small_volume / volume},
          {"volume_fraction", volume / c.box.volume()},
          {"polydispersity", c.particles.polydispersity()}};
}

struct ConfigurationSource {
  const RunSetup& setup;
  nlohmann::json* report;
  Configuration operator()(const GeneratedParticles& g) const {
    GenerationReport r;
    Configuration c = generate_configuration(g, &r);
    label_size_classes(c.particles, setup.scene.size_class_edges);
    if (report) {
      *report = {{"source", "generated"},
                 {"wall_seconds", r.wall_seconds},
                 {"largest_overlap", r.largest_overlap},
                 {"relaxation_sweeps", r.relaxation_sweeps},
                 {"box_edge", c.box.edge()}};
      report->update(composition_json(c));
    }
    return c;
  }
  Configuration operator()(const ParticlesFromFile& f) const {
    Configuration c = read_configuration_file(f.path);
    label_size_classes(c.particles, setup.scene.size_class_edges);
    // A start the run would stop on at once (run.max_overlap) is refused before any work.
    const double overlap = largest_overlap(c);
    if (overlap > setup.output.max_overlap)
      throw InputError("particles.file", "\"" + f.path + "\"",
                       "a configuration whose largest overlap is at most run.max_overlap = " +
                           number_text(setup.output.max_overlap) + " a (this one's is " +
                           number_text(overlap) + " a)");
    if (report) {
      *report = {{"source", "file"},
                 {"path", f.path},
                 {"strain", c.strain},
                 {"box_edge", c.box.edge()},
                 {"largest_overlap", overlap}};
      report->update(composition_json(c));
    }
    return c;
  }
};

}  // namespace

namespace {

// A checkpoint copied from another run must not cut back or append to this directory's table:
// its header must be the checkpoint's, and the table at least as long as the checkpoint says.
void check_outputs_are_the_checkpoints(const std::filesystem::path& dir, const Checkpoint& c) {
  const auto path = dir / "timeseries.csv";
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::string header;
  std::getline(std::ifstream(path), header);
  // A resume cuts trajectory.xyz back to its recorded length: a shorter file would be padded.
  std::error_code trajectory_ec;
  const auto trajectory = std::filesystem::file_size(dir / "trajectory.xyz", trajectory_ec);
  std::string why;
  if (ec)
    why = "it has no timeseries.csv";
  else if (size < c.timeseries_bytes)
    why = "its timeseries.csv is shorter than the checkpoint's";
  else if (!c.timeseries_header.empty() && header != c.timeseries_header)
    why = "its timeseries.csv has other columns than the checkpoint's run";
  else if (c.trajectory_bytes > 0 && (trajectory_ec || trajectory < c.trajectory_bytes))
    why = "its trajectory.xyz is shorter than the checkpoint's";
  if (!why.empty())
    throw InputError(
        "--resume", "\"" + dir.string() + "\"",
        "a run directory whose outputs are its checkpoint's (" + why + "; nothing was changed)");
}

}  // namespace

double Progress::seconds_left() const {
  const double rate = strain_per_second();
  return rate > 0 ? (strain_total - strain_done) / rate : std::numeric_limits<double>::infinity();
}

void check_box_holds_neighbours(const RunSetup& setup) {
  const auto* g = std::get_if<GeneratedParticles>(&setup.scene.particles);
  if (!g) return;  // a file's box is checked when its neighbour list is first built
  const std::vector<double> radii = generated_radii(*g);
  const double edge = generated_box_edge(*g);
  const double cutoff = largest_neighbour_cutoff(setup.scene, setup.neighbours, radii);
  if (0.5 * edge < cutoff)
    throw InputError(
        "particles.count", std::to_string(g->count),
        "enough particles for a box edge of at least twice the largest neighbour cutoff, 2 x " +
            number_text(cutoff) +
            " (a_i + a_j + the terms' range + skin; here L = " + number_text(edge) +
            "): the box grows with particles.count and shrinks with particles.volume_fraction; "
            "the cutoff grows with the largest radius (1 / particles.size_ratio, or the largest "
            "drawn or given radius), "
            "terms.lubrication.max_gap, neighbours.skin and neighbours.slot_skin");
}

Configuration make_initial_configuration(const RunSetup& setup, nlohmann::json* report) {
  check_box_holds_neighbours(setup);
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

// What to try after a failure, by its kind.
std::string advice_for(const std::exception& e) {
  if (dynamic_cast<const NumericalError*>(&e))
    return "a NaN or Inf usually means overlapping particles under soft springs or a force "
           "balance that broke down: look at largest_overlap in timeseries.csv, and try a stiffer "
           "terms.contact_spring.normal_stiffness or a tighter integrator.rtol";
  if (const auto* s = dynamic_cast<const SolverError*>(&e)) {
    if (s->code() == -1)  // CV_TOO_MUCH_WORK
      return "raise integrator.max_steps, or loosen integrator.rtol";
    return "try a tighter integrator.rtol, a smaller integrator.max_step, or method = \"bdf\" if "
           "another method is used; a stiff scene (large k_n, small delta) needs bdf";
  }
  const std::string what = e.what();
  if (what.find("cg:") != std::string::npos || what.find("ldlt") != std::string::npos)
    return "raise force_balance.cg_max_iterations, or use force_balance.solver = \"ldlt\"";
  if (what.find("overlap") != std::string::npos)
    return "raise terms.contact_spring.normal_stiffness so that contacts stay shallow at this "
           "stress, or raise run.max_overlap if such overlaps are acceptable";
  if (what.find("writ") != std::string::npos)
    return "free disk space or choose a writable --out, then resume";
  return "see the message; resume with `thicken run --resume DIR` once the cause is fixed";
}

// Writes text to path through a temporary file and a rename: readers (a sweep collecting
// results) never see a half-written file.
void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = std::filesystem::path(path.string() + ".partial");
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      const int err = errno;
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);  // no half-written file left behind
      throw Error("writing " + path.string() + " failed: " + std::strerror(err) +
                  (err == ENOSPC ? " (the disk is full)" : ""));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("writing " + path.string() + " failed: " + ec.message());
}

// One run, fresh or resumed from a checkpoint. The loop steps freely and interpolates the
// outputs: the strain is a state variable (the time integral of a rate stress control decides),
// so output times are found on the interpolant, at no cost in right-hand sides.
class Run {
 public:
  Run(const RunSetup& setup, const Configuration& initial, const RunOptions& options,
      const nlohmann::json& initial_report)
      : setup_(setup),
        options_(options),
        dir_(options.output_directory),
        initial_report_(initial_report),
        system_(initial, setup.scene, setup.neighbours, setup.force_balance),
        strain0_(initial.strain),
        t_last_output_(initial.time) {
    start_system();
    y_ = system_.initial_state();
    integrator_ = make_integrator(system_, setup_.integrator, initial.time, y_);
    next_frame_ = strain0_;
    next_checkpoint_ = setup_.output.checkpoint_interval;
    fresh_ = true;
  }

  // rewrite: only to finish again (rewrite_summary); the restore is then no restart of the run.
  Run(const RunSetup& setup, const Checkpoint& c, const RunOptions& options, bool rewrite = false)
      : setup_(setup),
        options_(options),
        dir_(options.output_directory),
        initial_report_(c.initial_report),
        system_(c.configuration, setup.scene, setup.neighbours, setup.force_balance),
        strain0_(c.run_start_strain),
        t_last_output_(c.last_output_time) {
    start_system();
    // A protocol goes on in the stage the checkpoint is in (at a stage's end: the next one).
    if (!setup_.protocol.empty()) {
      stage_ = setup_.protocol.stage_at(c.configuration.strain - strain0_);
      system_.set_control(setup_.protocol.stages[stage_].control);
    }
    y_ = system_.restore(c.dynamics);
    integrator_before_ = c.integrator;
    if (rewrite) {
      rewrite_ = true;
      neighbour_builds_offset_ = -1;
    } else {
      ++integrator_before_.restarts;
    }
    solver_before_ = c.force_balance;
    wall_before_ = c.wall_seconds;
    k_ = c.next_output;
    next_frame_ = c.next_frame;
    next_snapshot_ = c.next_contact_snapshot;
    window_samples_ = c.window_samples;
    checkpoint_strain_ = c.configuration.strain;
    integrator_ = make_integrator(system_, setup_.integrator, c.configuration.time, y_);
    // The columns come from the table itself: an observation here would be work (and a warm
    // start for the solver) that the uninterrupted run did not do.
    timeseries_.emplace(CsvWriter::resume(dir_ / "timeseries.csv", c.timeseries_bytes));
    if (c.trajectory_bytes > 0) {
      std::error_code ec;
      std::filesystem::resize_file(dir_ / "trajectory.xyz", c.trajectory_bytes, ec);
      if (ec) throw Error("cannot cut trajectory.xyz back to the checkpoint: " + ec.message());
      trajectory_.open(dir_ / "trajectory.xyz", std::ios::app);
    }
    const double done = c.configuration.strain - strain0_;
    next_checkpoint_ = (std::floor(done / setup_.output.checkpoint_interval + 1e-9) + 1.0) *
                       setup_.output.checkpoint_interval;
    progress_.strain_at_start = done;
  }

  RunSummary execute() {
    if (rewrite_) {  // nothing to integrate, no checkpoint
      samples_from_timeseries();
      return finish(RunStatus::complete);
    }
    try {
      if (fresh_) first_output();
      loop();
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      return fail(e);
    }
    if (stopped_) return finish(RunStatus::stopped);
    if (jammed_) return finish(RunStatus::jammed);
    return finish(RunStatus::complete);
  }

 private:
  void start_system() {
    system_.inject_nan_from_strain(options_.inject_nan_from_strain);
    outputs_ =
        static_cast<long>(std::llround(std::floor(setup_.strain / setup_.output.interval + 1e-9)));
    progress_ = Progress{0.0, setup_.strain, 0.0, 0.0};
  }

  // Output k is at strain0 + k * interval; the last one exactly at strain0 + strain.
  double output_strain(long k) const {
    const double interval = setup_.output.interval;
    return k == outputs_ &&
                   std::abs(static_cast<double>(outputs_) * interval - setup_.strain) < 1e-9
               ? strain0_ + setup_.strain
               : strain0_ + static_cast<double>(k) * interval;
  }

  IntegratorStatistics statistics() const { return integrator_before_ + integrator_->statistics(); }
  double wall_seconds() const { return wall_before_ + seconds_since(wall0_); }

  // The stage column's value for the next row: the stage shearing now (none without stages).
  std::optional<std::size_t> row_stage() const {
    if (setup_.protocol.empty()) return std::nullopt;
    return stage_;
  }

  const Control& control() const {
    return setup_.protocol.empty() ? setup_.scene.control : setup_.protocol.stages[stage_].control;
  }

  void record(const Observation& o) {
    const auto row =
        timeseries_row_for(timeseries_->columns(), o, statistics(), wall_seconds(), row_stage());
    timeseries_->write_row(row);
    if (!in_window(o.strain, row_stage())) return;
    for (std::size_t k = 0; k < row.size(); ++k)
      if (is_sampled(timeseries_->columns()[k]))
        window_samples_[timeseries_->columns()[k]].push_back(row[k]);
  }

  // With stages, the run's window is its last stage's, and holds that stage's rows only.
  bool in_window(double strain, std::optional<std::size_t> stage) const {
    const double done = strain - strain0_;
    if (stage && *stage + 1 != setup_.protocol.stages.size()) return false;
    return setup_.average.contains(done + 1e-12) || setup_.average.contains(done - 1e-12);
  }

  // The window's samples read back from timeseries.csv, the run's full record (a rewrite does
  // not depend on what an older version kept in its checkpoint).
  void samples_from_timeseries() {
    const auto path = dir_ / "timeseries.csv";
    const CsvTable table = read_csv(path);
    const int strain_column = table.column("strain");
    if (strain_column < 0) throw InputError(path.string(), "(no strain column)", "a timeseries");
    const int stage_column = table.column("stage");
    window_samples_.clear();
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      std::vector<double> row(table.header.size());
      for (std::size_t k = 0; k < row.size(); ++k)
        row[k] = csv_number(table, path, r, static_cast<int>(k), CsvCell::any_number);
      std::optional<std::size_t> stage;
      if (stage_column >= 0)
        stage = static_cast<std::size_t>(row[static_cast<std::size_t>(stage_column)]);
      if (!in_window(row[static_cast<std::size_t>(strain_column)], stage)) continue;
      for (std::size_t k = 0; k < row.size(); ++k)
        if (is_sampled(table.header[k])) window_samples_[table.header[k]].push_back(row[k]);
    }
  }

  void maybe_frame(double t, std::span<const double> state) {
    const double interval = setup_.output.trajectory_interval;
    if (interval <= 0.0) return;
    if (system_.strain(state) + 1e-9 < next_frame_) return;
    if (!trajectory_.is_open()) trajectory_.open(dir_ / "trajectory.xyz");
    write_xyz_frame(trajectory_, system_.configuration(t, state));
    trajectory_.flush();
    if (!trajectory_)
      throw Error("writing " + (dir_ / "trajectory.xyz").string() +
                  " failed: " + std::strerror(errno));
    next_frame_ += interval;
  }

  // The row at strain 0 of a fresh run (a resumed run has it already).
  void first_output() {
    const double t = integrator_->time();
    const Observation first = system_.observe(t, y_);
    timeseries_.emplace(dir_ / "timeseries.csv", timeseries_columns(first, row_stage()));
    record(first);
    maybe_frame(t, y_);
    if (!setup_.output.contact_strains.empty() && setup_.output.contact_strains[0] <= 1e-9) {
      write_contact_file(dir_ / "contacts_0.csv", strain0_, system_.contact_records(y_));
      while (next_snapshot_ < setup_.output.contact_strains.size() &&
             setup_.output.contact_strains[next_snapshot_] <= 1e-9)
        ++next_snapshot_;
    }
    good_t_ = t;
    good_y_ = y_;
  }

  void loop() {
    double t_prev = integrator_->time(), s_prev = system_.strain(integrator_->state());
    auto last_progress = Clock::now();
    const std::size_t strain_index = system_.strain_index();
    while (k_ <= outputs_) {
      const auto result = integrator_->step();
      y_.resize(system_.dimension());
      const double t_now = integrator_->time(), s_now = integrator_->state()[strain_index];
      bool restarted = false;
      while (k_ <= outputs_ && s_now >= output_strain(k_)) {
        const double t_k = time_at_strain(*integrator_, strain_index, output_strain(k_), t_prev,
                                          s_prev, t_now, s_now, y_);
        integrator_->interpolate(t_k, y_);
        y_[strain_index] = output_strain(k_);  // exact, not within the root tolerance
        output(t_k);
        // A stop is seen at every output, not only between steps: one step may span many.
        // It writes no checkpoint: a resume goes on from the last periodic one, where the
        // uninterrupted run restarted too, so the resumed run repeats it exactly.
        if (k_ <= outputs_ && options_.stop_requested && options_.stop_requested()) {
          stopped_ = true;
          return;
        }
        const double done = output_strain(k_ - 1) - strain0_;
        const bool checkpoint_due = k_ <= outputs_ && done >= next_checkpoint_ - 1e-9;
        const bool stage_ends = stage_ + 1 < setup_.protocol.stages.size() &&
                                done >= setup_.protocol.stages[stage_].to - 1e-9;
        if (checkpoint_due || stage_ends) {
          // A periodic checkpoint, or a protocol's next stage: everything restarts from the
          // output's state, as a resumed run will; the rest of this step (later outputs, a
          // pending root) is redone.
          if (checkpoint_due) write_checkpoint(t_k, y_, false);
          if (stage_ends) system_.set_control(setup_.protocol.stages[++stage_].control);
          y_ = system_.restart_at(y_);
          integrator_before_ = statistics();
          ++integrator_before_.restarts;
          integrator_ = make_integrator(system_, setup_.integrator, t_k, y_);
          while (next_checkpoint_ <= done + 1e-9)
            next_checkpoint_ += setup_.output.checkpoint_interval;
          restarted = true;
          break;
        }
      }
      // Events (and, in the next step, a new spring-slot layout) come after the outputs, which
      // interpolate on the last step.
      if (!restarted && result == Integrator::StepResult::root) integrator_->handle_roots();
      t_prev = integrator_->time();
      s_prev = system_.strain(integrator_->state());
      good_t_ = t_prev;
      good_y_.assign(integrator_->state().begin(), integrator_->state().end());
      good_relayouts_ = system_.events().relayouts;
      if (options_.progress && seconds_since(last_progress) >= options_.progress_interval) {
        progress_.strain_done = s_prev - strain0_;
        progress_.wall_seconds = seconds_since(wall0_);
        options_.progress(progress_);
        last_progress = Clock::now();
      }
      if (k_ <= outputs_ && options_.stop_requested && options_.stop_requested()) {
        stopped_ = true;  // no checkpoint, as above
        return;
      }
      if (k_ <= outputs_ && is_jammed(s_prev, t_prev)) {
        write_checkpoint(good_t_, good_y_, false);
        jammed_ = true;
        return;
      }
    }
    write_checkpoint(t_last_output_, y_, true);
  }

  // Stress control only: sigma* dt / (eta0 d strain) since the last output beyond the bound,
  // before the next output is reached (sigma0 / eta0 = 1 in code units).
  bool is_jammed(double strain, double t) {
    const auto* stress = std::get_if<StressControl>(&control());
    if (!stress) return false;
    const double elapsed = t - t_last_output_;
    const double sheared = strain - output_strain(k_ - 1);
    if (stress->shear_stress * elapsed < setup_.output.jammed_viscosity * setup_.output.interval)
      return false;
    jam_ = JamReport{strain, t, sheared, elapsed,
                     sheared > 0.0 ? stress->shear_stress * elapsed / sheared
                                   : std::numeric_limits<double>::infinity()};
    return true;
  }

  void output(double t_k) {
    const bool snapshot =
        next_snapshot_ < setup_.output.contact_strains.size() &&
        output_strain(k_) - strain0_ >= setup_.output.contact_strains[next_snapshot_] - 1e-9;
    const Observation o = system_.observe(t_k, y_, snapshot);
    record(o);
    if (snapshot) {
      write_contact_file(dir_ / ("contacts_" + std::to_string(next_snapshot_) + ".csv"), o.strain,
                         o.contact_records);
      // Requested strains that fall on the same output share its file.
      while (next_snapshot_ < setup_.output.contact_strains.size() &&
             output_strain(k_) - strain0_ >= setup_.output.contact_strains[next_snapshot_] - 1e-9)
        ++next_snapshot_;
    }
    maybe_frame(t_k, y_);
    integrator_->output_reached();
    t_last_output_ = t_k;
    ++k_;
    if (o.largest_overlap > setup_.output.max_overlap)
      throw Error("the largest overlap, " + number_text(o.largest_overlap) +
                  " a, exceeds run.max_overlap = " + number_text(setup_.output.max_overlap) +
                  " a: the contact springs are too soft for this load");
  }

  void write_checkpoint(double t, std::span<const double> y, bool complete) {
    Checkpoint c;
    c.scene_text = setup_.source_text;
    c.scene_origin = setup_.source_origin;
    c.scene_base_directory = setup_.base_directory;
    c.initial_report = initial_report_;
    c.configuration = system_.configuration(t, y);
    const auto head = y.subspan(0, system_.strain_index());
    for (std::size_t i = 0; i < c.configuration.particles.size(); ++i)
      c.configuration.particles.position[i] = Vec3(head[3 * i], head[3 * i + 1], head[3 * i + 2]);
    c.dynamics = system_.snapshot(y);
    c.run_start_strain = strain0_;
    c.next_output = k_;
    c.next_frame = next_frame_;
    c.next_contact_snapshot = next_snapshot_;
    c.last_output_time = t_last_output_;
    c.window_samples = window_samples_;
    c.integrator = statistics();
    if (const auto* ls = system_.solver_statistics()) c.force_balance = solver_before_ + *ls;
    c.wall_seconds = wall_seconds();
    // The outputs the checkpoint counts go to disk before it does, so that after a power cut a
    // resume finds them at least as long as recorded (and cuts them back to it).
    if (timeseries_) timeseries_->sync();
    c.timeseries_bytes = timeseries_ ? timeseries_->size() : 0;
    if (timeseries_) {
      for (const auto& column : timeseries_->columns())
        c.timeseries_header += (c.timeseries_header.empty() ? "" : ",") + column;
    }
    if (trajectory_.is_open()) {
      trajectory_.flush();
      c.trajectory_bytes = static_cast<std::uintmax_t>(trajectory_.tellp());
      sync_file(dir_ / "trajectory.xyz");
    }
    c.complete = complete;
    const auto t0 = Clock::now();
    write_checkpoint_file(dir_ / "checkpoint.bin", c);
    checkpoint_seconds_ += seconds_since(t0);
    ++checkpoints_;
    checkpoint_strain_ = system_.strain(y);
  }

  RunSummary fail(const std::exception& e) {
    const double strain = good_y_.empty() ? strain0_ : system_.strain(good_y_);
    std::string message = "run failed after strain " + number_text(strain) +
                          " (t = " + number_text(good_y_.empty() ? 0.0 : good_t_) +
                          "): " + e.what();
    std::string checkpoint_note;
    if (!good_y_.empty()) {
      try {
        // A relayout at the start of the failed step laid the last good state out in the
        // layout now in use (good_y_ is in the one before): take that state, after checking
        // that it is the same positions and strain.
        std::vector<double> y = good_y_;
        if (system_.events().relayouts != good_relayouts_ || y.size() != system_.dimension()) {
          const std::vector<double>& relaid = system_.last_relayout_state();
          const auto positions = static_cast<std::ptrdiff_t>(system_.strain_index() + 1);
          if (relaid.size() != system_.dimension() ||
              y.size() < static_cast<std::size_t>(positions) ||
              !std::equal(y.begin(), y.begin() + positions, relaid.begin()))
            throw Error("the last good state cannot be matched to the spring layout in use");
          y = relaid;
        }
        write_checkpoint(good_t_, y, false);
        checkpoint_note = "A checkpoint of the last good state (strain " + number_text(strain) +
                          ") is in " + (dir_ / "checkpoint.bin").string() +
                          "; `thicken run --resume " + dir_.string() + "` continues from it";
      } catch (const std::exception& f) {
        checkpoint_note = std::string("No checkpoint could be written: ") + f.what();
      }
    }
    std::string advice = advice_for(e);
    // "then resume" needs a checkpoint; a run that failed before its first has none.
    std::error_code ec;
    const auto resume = advice.find("then resume");
    if (resume != std::string::npos && !std::filesystem::exists(dir_ / "checkpoint.bin", ec))
      advice.replace(resume, std::string::npos,
                     "then start the run again with --force (there is no checkpoint to resume "
                     "from)");
    failure_ = RunFailureReport{e.what(), strain, advice, checkpoint_note};
    try {
      finish(RunStatus::failed);
    } catch (const std::exception& f) {
      message += "; the summary could not be written either: " + std::string(f.what());
    }
    throw RunFailure(message + ".\n  What to try: " + advice + ".\n  " + checkpoint_note +
                     (checkpoint_note.empty() ? "" : "."));
  }

  RunSummary finish(RunStatus status) {
    const double final_strain = status == RunStatus::complete ? system_.strain(y_)
                                : good_y_.empty()             ? strain0_
                                                              : system_.strain(good_y_);
    if (status == RunStatus::complete)
      write_configuration_file(dir_ / "final.xyz", system_.configuration(t_last_output_, y_));
    RunSummary s;
    s.status = status;
    if (status == RunStatus::failed) s.failure = failure_;
    if (status == RunStatus::jammed) s.jammed = jam_;
    s.version = std::string(version());
    s.scene = to_json(setup_);
    s.initial_configuration = initial_report_;
    s.window_from = setup_.average.from;
    s.window_to = setup_.average.to;
    WindowStatistics window = window_statistics(window_samples_);
    s.window_samples = window.samples;
    s.means = std::move(window.means);
    s.steady = window.steady;
    s.steady_checks = std::move(window.steady_checks);
    if (!setup_.protocol.empty() && timeseries_) {
      s.stages = stage_summaries(setup_.protocol, dir_ / "timeseries.csv", strain0_,
                                 final_strain - strain0_);
      write_stage_table(dir_ / "stages.csv", timeseries_->columns(), s.stages);
    }
    s.solver = statistics();
    s.method = std::string(integration_method_name(setup_.integrator.method));
    if (const auto* ls = system_.solver_statistics()) {
      s.force_balance = solver_before_ + *ls;
      s.linear_solver = std::string(linear_solver_name(setup_.force_balance.solver));
    }
    s.neighbour_builds = system_.neighbour_builds() + neighbour_builds_offset_;
    s.wall_seconds = wall_seconds();
    s.time_split = system_.time_split();
    s.checkpoint_seconds = checkpoint_seconds_;
    s.integrator_and_outputs_seconds = s.wall_seconds - s.time_split.total() - checkpoint_seconds_;
    if (system_.has_friction()) s.events = system_.events();
    s.checkpoints_written = checkpoints_;
    if (std::isfinite(checkpoint_strain_)) s.last_checkpoint_strain = checkpoint_strain_;
    s.checkpoint_interval = setup_.output.checkpoint_interval;
    s.final_strain = final_strain;
    s.final_time = status == RunStatus::complete ? t_last_output_ : good_t_;
    if (status == RunStatus::complete) {
      progress_.strain_done = setup_.strain;
      progress_.wall_seconds = seconds_since(wall0_);
      if (options_.progress) options_.progress(progress_);
    }
    write_atomically(dir_ / "summary.json", to_json(s).dump(2) + '\n');
    return s;
  }

  const RunSetup& setup_;
  const RunOptions& options_;
  std::filesystem::path dir_;
  nlohmann::json initial_report_;
  Clock::time_point wall0_ = Clock::now();
  SuspensionDynamics system_;
  std::unique_ptr<Integrator> integrator_;
  std::vector<double> y_;
  double strain0_ = 0.0;
  long outputs_ = 0;
  long k_ = 1;  // the next output
  double t_last_output_ = 0.0;
  double next_frame_ = 0.0;
  std::size_t next_snapshot_ = 0;
  std::size_t stage_ = 0;         // a protocol's stage shearing now
  double next_checkpoint_ = 0.0;  // strain since the start of the run
  std::optional<CsvWriter> timeseries_;
  std::ofstream trajectory_;
  std::map<std::string, std::vector<double>> window_samples_;
  bool rewrite_ = false;
  long neighbour_builds_offset_ = 0;  // -1 when rewriting: the restore's build is not the run's
  IntegratorStatistics integrator_before_;    // of integrators replaced at checkpoints
  ResistanceSolverStatistics solver_before_;  // of the processes before a resume
  double wall_before_ = 0.0;
  Progress progress_;
  // The state after the last successful step: what a failure's checkpoint holds.
  double good_t_ = 0.0;
  std::vector<double> good_y_;
  long good_relayouts_ = 0;
  bool fresh_ = false;  // a new run, not a resumed one
  bool stopped_ = false;
  bool jammed_ = false;
  JamReport jam_;
  RunFailureReport failure_;
  long checkpoints_ = 0;
  double checkpoint_seconds_ = 0.0;
  double checkpoint_strain_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace

RunSummary run_simulation(const RunSetup& setup, const Configuration& initial,
                          const RunOptions& options, const nlohmann::json& initial_report) {
  Run run(setup, initial, options, initial_report);
  return run.execute();
}

RunSummary resume_simulation(const RunSetup& setup, const Checkpoint& checkpoint,
                             const RunOptions& options) {
  check_outputs_are_the_checkpoints(options.output_directory, checkpoint);
  Run run(setup, checkpoint, options);
  return run.execute();
}

RunSummary rewrite_summary(const RunSetup& setup, const Checkpoint& checkpoint,
                           const RunOptions& options) {
  check_outputs_are_the_checkpoints(options.output_directory, checkpoint);
  if (!checkpoint.complete) throw Error("rewrite_summary: the checkpoint is not of a complete run");
  Run run(setup, checkpoint, options, true);
  return run.execute();
}

}  // namespace thicken
