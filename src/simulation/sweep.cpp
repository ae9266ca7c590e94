#include "thicken/simulation/sweep.hpp"

#include <fstream>
#include <sstream>

#include "thicken/core/error.hpp"
#include "thicken/io/run_summary.hpp"

namespace thicken {
namespace {

std::string quoted(const std::filesystem::path& p) {
  std::string s = "'";
  for (char c : std::filesystem::absolute(p).lexically_normal().string()) {
    if (c == '\'')
      s += "'\\''";
    else
      s += c;
  }
  return s + "'";
}

void write_if_changed(const std::filesystem::path& path, const std::string& text) {
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream old;
    if (in) {
      old << in.rdbuf();
      if (old.str() == text) return;
    }
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Error("cannot write " + path.string());
}

void make_directories(const SweepPlan& plan) {
  for (const char* d : {"scenes", "runs", "logs"}) {
    std::error_code ec;
    std::filesystem::create_directories(plan.directory / d, ec);
    if (ec) throw Error("cannot create " + (plan.directory / d).string() + ": " + ec.message());
  }
}

}  // namespace

bool run_is_complete(const SweepPlan& plan, const SweepRun& run) {
  const auto path = plan.run_directory(run) / "summary.json";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  try {
    return read_run_summary(path).status == RunStatus::complete;
  } catch (const InputError&) {
    return false;
  }
}

void write_sweep_scenes(const SweepPlan& plan) {
  make_directories(plan);
  for (const auto& r : plan.runs) write_if_changed(plan.scene_path(r), r.scene_text);
}

std::string run_command_line(const SweepPlan& plan, const SweepRun& run,
                             const std::filesystem::path& executable) {
  return quoted(executable) + " run " + quoted(plan.scene_path(run)) + " --out " +
         quoted(plan.run_directory(run)) + " --resume-or-start --quiet >> " +
         quoted(plan.log_path(run)) + " 2>&1";
}

void collect_flow_curve(const SweepPlan& plan, std::vector<std::string>& missing) {
  std::vector<FlowCurveRow> rows;
  for (const auto& r : plan.runs) {
    if (!run_is_complete(plan, r)) {
      missing.push_back(r.name);
      continue;
    }
    rows.push_back({r.name, read_run_summary(plan.run_directory(r) / "summary.json")});
  }
  write_flow_curve(plan.directory / "flowcurve.csv", rows);
}

std::filesystem::path write_slurm_files(const SweepPlan& plan,
                                        const std::filesystem::path& executable) {
  write_sweep_scenes(plan);
  std::ostringstream commands;
  for (const auto& r : plan.runs) commands << run_command_line(plan, r, executable) << '\n';
  const auto commands_path = plan.directory / "commands.txt";
  write_if_changed(commands_path, commands.str());
  std::ostringstream script;
  script << "#!/bin/bash\n"
         << "# A Slurm job array: task k runs line k + 1 of commands.txt (one thicken run).\n"
         << "# Submit with: sbatch " << quoted(plan.directory / "sweep.slurm") << "\n"
         << "# Then: thicken sweep " << quoted(plan.sweep_file) << " --collect\n"
         << "#SBATCH --job-name=thicken-" << plan.sweep_file.stem().string() << '\n'
         << "#SBATCH --array=0-" << plan.runs.size() - 1 << '\n'
         << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
         << "#SBATCH --output=" << std::filesystem::absolute(plan.directory / "logs").string()
         << "/slurm-%A_%a.out\n"
         << "set -euo pipefail\n"
         << ": \"${SLURM_ARRAY_TASK_ID:?set by Slurm, or by hand to run one task}\"\n"
         << "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << quoted(commands_path) << ")\n"
         << "[ -n \"$line\" ] || { echo \"no task $SLURM_ARRAY_TASK_ID\" >&2; exit 2; }\n"
         << "eval \"$line\"\n";
  const auto script_path = plan.directory / "sweep.slurm";
  write_if_changed(script_path, script.str());
  return script_path;
}

}  // namespace thicken
