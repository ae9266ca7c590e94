#include "sweep_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "thicken/core/error.hpp"
#include "thicken/io/directory_lock.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/simulation.hpp"
#include "thicken/simulation/sweep.hpp"

extern char** environ;

namespace thicken::cli {
namespace {

volatile std::sig_atomic_t sweep_stop_signal = 0;

void request_sweep_stop(int signal_number) {
  sweep_stop_signal = signal_number;
}

// SIGINT and SIGTERM stop the sweep: no new run starts, the running ones get the same signal
// (each stops at its next step, resumable from its last checkpoint) and are waited for. No
// SA_RESTART, so that waitpid returns to look at the flag.
void install_sweep_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_sweep_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::filesystem::path own_executable() {
  return std::filesystem::read_symlink("/proc/self/exe");
}

// Starts `thicken run` for one run, its output going to the run's log. Returns the pid.
pid_t start_run(const SweepPlan& plan, const SweepRun& run, const std::filesystem::path& exe) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = plan.log_path(run).string();
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> args = {exe.string(),
                                   "run",
                                   plan.scene_path(run).string(),
                                   "--out",
                                   plan.run_directory(run).string(),
                                   "--resume-or-start",
                                   "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Each run in a process group of its own: a Ctrl-C at the terminal reaches the sweep only,
  // which passes it on once (a second SIGINT would end a run before its checkpoint).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start " + exe.string() + ": " + std::strerror(rc));
  return pid;
}

std::string summary_line(const SweepPlan& plan, const SweepRun& run) {
  RunSummary s;
  try {
    s = read_run_summary(plan.run_directory(run) / "summary.json");
  } catch (const InputError&) {
    return "";
  }
  if (!s.means.count("eta_r")) return "";
  std::ostringstream o;
  if (std::isfinite(s.mean("eta_r"))) o << "eta_r = " << s.mean("eta_r");
  if (std::isfinite(s.mean("f"))) o << ", f = " << s.mean("f");
  if (std::isfinite(s.wall_seconds)) o << ", " << s.wall_seconds << " s";
  if (!s.steady) o << " (not steady)";
  return o.str();
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepArguments& args) {
  CLI::App* sweep = app.add_subcommand("sweep", "Run every combination of a sweep file");
  sweep->add_option("sweep", args.sweep, "Sweep file (TOML)")->required();
  sweep->add_option("--jobs,-j", args.jobs, "Runs at a time (default: the file's jobs, or 2)")
      ->check(CLI::Range(1, 1024));
  sweep->add_option("--emit", args.emit, "Write a batch script instead of running: slurm")
      ->check(CLI::IsMember({"slurm"}));
  sweep->add_flag("--collect", args.collect, "Only assemble flowcurve.csv from finished runs");
  return sweep;
}

int sweep_command(const SweepArguments& args) {
  const SweepPlan plan = read_sweep_file(args.sweep);  // every run's scene validated here
  // and every generated box against its neighbour cutoff, before any run starts.
  for (const auto& r : plan.runs) {
    try {
      check_box_holds_neighbours(
          parse_scene(r.scene_text, plan.scene_path(r).string(), plan.sweep_file.parent_path()));
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (run " + r.name + " of " +
                       plan.sweep_file.string() + ")");
    }
  }
  const auto exe = own_executable();
  std::cerr << "thicken sweep: " << plan.runs.size() << " runs in " << plan.directory.string()
            << '\n';
  if (!args.emit.empty()) {
    const auto script = write_slurm_files(plan, exe);
    std::cout << "wrote " << script.string() << " (" << plan.runs.size()
              << " array tasks) and commands.txt; submit with sbatch, then run `thicken sweep "
              << args.sweep << " --collect`\n";
    return 0;
  }
  std::vector<std::string> missing;
  if (args.collect) {
    collect_flow_curve(plan, missing);
    std::cout << "wrote " << (plan.directory / "flowcurve.csv").string() << " ("
              << plan.runs.size() - missing.size() << " of " << plan.runs.size() << " runs)\n";
    for (const auto& m : missing) std::cerr << "thicken sweep: not complete: " << m << '\n';
    return missing.empty() ? 0 : 1;
  }

  // One sweep per directory: a second one would start the same runs beside the first.
  const DirectoryLock lock(plan.directory, "directory");
  write_sweep_scenes(plan);
  install_sweep_stop_handlers();
  const int jobs = args.jobs > 0 ? args.jobs : plan.jobs;
  std::vector<const SweepRun*> todo;
  for (const auto& r : plan.runs) {
    if (run_is_complete(plan, r))
      std::cerr << "thicken sweep: " << r.name << ": complete, skipped\n";
    else
      todo.push_back(&r);
  }
  std::map<pid_t, const SweepRun*> running;
  std::vector<std::string> failed;
  std::size_t next = 0, done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  bool forwarded = false;
  while (next < todo.size() || !running.empty()) {
    if (sweep_stop_signal != 0 && !forwarded) {
      next = todo.size();
      for (const auto& [child, run] : running) ::kill(child, sweep_stop_signal);
      forwarded = true;
    }
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const SweepRun* r = todo[next++];
      running[start_run(plan, *r, exe)] = r;
      std::cerr << "thicken sweep: " << r->name << ": started\n";
    }
    // A stop that came before any run started leaves nothing to wait for (waitpid would fail
    // with ECHILD): the loop ends here.
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun* r = it->second;
    running.erase(it);
    ++done;
    const double minutes =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    // A run stopped by SIGINT or SIGTERM (its exit code, or the signal itself if it came before
    // the run's handler) stops the sweep: no more runs start; complete ones are kept.
    const bool stopped =
        (WIFEXITED(status) &&
         (WEXITSTATUS(status) == 128 + SIGINT || WEXITSTATUS(status) == 128 + SIGTERM)) ||
        (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM));
    std::cerr << "thicken sweep: " << r->name << ": "
              << (ok        ? "done, " + summary_line(plan, *r)
                  : stopped ? std::string("stopped (resumable from its last checkpoint)")
                            : "FAILED (see " + plan.log_path(*r).string() + ")")
              << "  [" << done << "/" << todo.size() << " in " << minutes << " min]\n";
    if (stopped)
      next = todo.size();
    else if (!ok)
      failed.push_back(r->name);
  }
  if (sweep_stop_signal != 0) {
    std::cerr << "thicken sweep: stopped by signal " << sweep_stop_signal
              << "; run the same command again to resume\n";
    collect_flow_curve(plan, missing);
    return 128 + static_cast<int>(sweep_stop_signal);
  }
  collect_flow_curve(plan, missing);
  std::cout << "wrote " << (plan.directory / "flowcurve.csv").string() << " ("
            << plan.runs.size() - missing.size() << " of " << plan.runs.size() << " runs)\n";
  for (const auto& f : failed) std::cerr << "thicken sweep: failed: " << f << '\n';
  return failed.empty() && missing.empty() ? 0 : 1;
}

}  // namespace thicken::cli
