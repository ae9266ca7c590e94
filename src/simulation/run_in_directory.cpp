#include "thicken/simulation/run_in_directory.hpp"

#include <fstream>
#include <variant>

#include <nlohmann/json.hpp>

#include "thicken/core/error.hpp"
#include "thicken/core/number_text.hpp"
#include "thicken/io/checkpoint_file.hpp"
#include "thicken/io/directory_lock.hpp"
#include "thicken/io/output_directory.hpp"

namespace thicken {
namespace {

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

RunResult run_in_directory(const RunRequest& request, const RunOptions& run_options,
                           std::ostream& log) {
  const std::filesystem::path& out = request.directory;
  const std::string& name = request.directory_name;
  if (out.empty()) throw InputError(name, "\"\"", "a directory path (not empty)");
  const bool resume = request.start == RunStart::resume;
  if (resume == request.setup.has_value())
    throw InputError(name, "\"" + out.string() + "\"",
                     resume ? "a resume, which takes its scene from the checkpoint (give none)"
                            : "a run of a scene (give one)");
  // Validate everything before touching the output directory. One writer per run directory: the
  // lock is taken before its checkpoint is read or anything in it is touched, and held until the
  // run returns.
  std::optional<RunSetup> setup = request.setup;
  std::optional<Checkpoint> checkpoint;
  std::optional<DirectoryLock> lock;
  if (resume) {
    std::error_code ec;
    if (!std::filesystem::is_directory(out, ec))
      throw InputError(name, "\"" + out.string() + "\"", "a run directory (no such directory)");
    lock.emplace(out, name);
    checkpoint = read_checkpoint_file(out / "checkpoint.bin");
    setup =
        parse_scene(checkpoint->scene_text, checkpoint->scene_origin,
                    checkpoint->scene_base_directory, checkpoint->configuration.particles.radius);
  } else {
    lock.emplace(out, name);
    if (request.start == RunStart::resume_or_start) {
      std::string why;
      checkpoint = usable_checkpoint(out, why);
      if (checkpoint && checkpoint->scene_text != setup->source_text) {
        why = "its checkpoint is of another scene";
        checkpoint.reset();
      }
      // The same text can name a radii file whose radii have changed since.
      const auto* generated = std::get_if<GeneratedParticles>(&setup->scene.particles);
      if (checkpoint && generated && !generated->radii.empty() &&
          generated->radii != checkpoint->configuration.particles.radius) {
        why = "its checkpoint's radii are not the scene's (" + generated->radii_file + " changed)";
        checkpoint.reset();
      }
      if (checkpoint && checkpoint->complete && !summary_says_complete(out)) {
        why = "its summary.json is missing or damaged";
        checkpoint.reset();
      }
      if (!checkpoint && !lock->created_directory())
        log << "thicken: starting " << out.string() << " afresh: " << why << '\n';
    }
  }
  RunOptions options = run_options;
  options.output_directory = out;
  if (request.rewrite_summary && !(resume && checkpoint && checkpoint->complete))
    throw InputError("--rewrite-summary", "\"" + out.string() + "\"",
                     checkpoint ? "a complete run (this one stopped at strain " +
                                      number_text(checkpoint->configuration.strain -
                                                  checkpoint->run_start_strain) +
                                      "; continue it with --resume alone)"
                                : "a complete run, resumed (--resume)");
  RunResult result;
  result.setup = setup;
  if (checkpoint && checkpoint->complete && !request.rewrite_summary) {
    result.already_complete = true;
    return result;
  }
  if (checkpoint && checkpoint->complete) {
    // Nothing is left to integrate: the run only finishes again, with this version's analysis.
    log << "thicken: rewriting the summary of " << out.string() << '\n';
    result.summary = rewrite_summary(*setup, *checkpoint, options);
  } else if (checkpoint) {
    log << "thicken: resuming " << out.string() << " at strain "
        << checkpoint->configuration.strain - checkpoint->run_start_strain << " of "
        << setup->strain << '\n';
    result.summary = resume_simulation(*setup, *checkpoint, options);
  } else {
    nlohmann::json initial_report;
    std::optional<Configuration> made;
    try {
      // The start first: --force must not clear a directory that holds the run's own start.
      made = make_initial_configuration(*setup, &initial_report);
      prepare_output_directory(out, request.start != RunStart::fresh);
    } catch (...) {
      // Refused or failed (a relaxation that does not converge, no memory) before any output:
      // leave nothing, not a directory that holds only the lock.
      lock->release_and_remove_if_unused();
      throw;
    }
    log << "thicken: " << made->particles.size() << " particles, box edge " << made->box.edge()
        << ", shearing by " << setup->strain << '\n';
    log.flush();
    result.summary = run_simulation(*setup, *made, options, initial_report);
  }
  return result;
}

}  // namespace thicken
