// The compiled core of the Python package (python/thicken/): scene validation and a
// run in its directory, through the library functions the command line calls
// (io/scene_file, simulation/run_in_directory). Errors keep the CLI's messages.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <sstream>
#include <string>

#include "thicken/core/error.hpp"
#include "thicken/core/version.hpp"
#include "thicken/io/run_summary.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/run_in_directory.hpp"

namespace py = pybind11;

namespace {

thicken::RunSetup parse(const std::string& text, const std::string& origin,
                        const std::string& base_directory) {
  return thicken::parse_scene(text, origin, std::filesystem::path(base_directory));
}

thicken::RunStart start_of(const std::string& start) {
  if (start == "fresh") return thicken::RunStart::fresh;
  if (start == "overwrite") return thicken::RunStart::overwrite;
  if (start == "resume") return thicken::RunStart::resume;
  if (start == "resume_or_start") return thicken::RunStart::resume_or_start;
  throw thicken::InputError("start", "\"" + start + "\"",
                            "one of \"fresh\", \"overwrite\", \"resume\", \"resume_or_start\"");
}

// A run in `directory`; returns (summary as JSON text, log lines). Python's signal handlers run
// at every stop check: Ctrl-C (KeyboardInterrupt) stops the run as SIGINT stops the CLI's, and
// is raised again once the run has written its checkpoint and summary.
py::tuple run(std::optional<std::string> text, const std::string& origin,
              const std::string& base_directory, const std::string& directory,
              const std::string& start, const std::optional<py::function>& progress) {
  thicken::RunRequest request;
  request.directory = directory;
  request.directory_name = "directory";
  request.start = start_of(start);
  if (text) request.setup = parse(*text, origin, base_directory);
  std::optional<py::error_already_set> interrupt;
  thicken::RunOptions options;
  if (progress) {
    const py::function callback = *progress;
    options.progress = [callback, &interrupt](const thicken::Progress& p) {
      py::gil_scoped_acquire gil;
      if (interrupt) return;
      try {
        callback(p.strain_done, p.strain_total, p.wall_seconds);
      } catch (py::error_already_set& e) {
        interrupt.emplace(std::move(e));  // the callback raised: stop, raise it afterwards
      }
    };
  }
  options.stop_requested = [&interrupt] {
    py::gil_scoped_acquire gil;
    if (!interrupt && PyErr_CheckSignals() != 0) interrupt.emplace();
    return interrupt.has_value();
  };
  std::ostringstream log;
  thicken::RunResult result;
  {
    py::gil_scoped_release release;
    result = thicken::run_in_directory(request, options, log);
  }
  if (interrupt) throw std::move(*interrupt);
  const std::string summary =
      result.already_complete ? std::string() : thicken::to_json(result.summary).dump();
  return py::make_tuple(summary, log.str());
}

}  // namespace

PYBIND11_MODULE(_thicken, m) {
  m.doc() = "thicken's compiled core; use the package `thicken`";
  // The exceptions are the package's (thicken/errors.py), so that the readers raise the same
  // classes without this module; what() keeps the CLI's message.
  py::register_exception_translator([](std::exception_ptr p) {
    const auto raise = [](const char* name, const std::exception& e) {
      const py::object type = py::module_::import("thicken.errors").attr(name);
      PyErr_SetString(type.ptr(), e.what());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const thicken::InputError& e) {
      raise("InputError", e);
    } catch (const thicken::RunFailure& e) {
      raise("RunFailure", e);
    } catch (const thicken::Error& e) {
      raise("Error", e);
    }
  });
  m.def(
      "validate_scene",
      [](const std::string& text, const std::string& origin, const std::string& base_directory) {
        return thicken::to_json(parse(text, origin, base_directory)).dump();
      },
      "The scene's fully resolved settings as JSON text, or InputError", py::arg("text"),
      py::arg("origin"), py::arg("base_directory"));
  m.def("default_scene_text", [] { return std::string(thicken::default_scene_text()); });
  m.def("run", &run, py::arg("text"), py::arg("origin"), py::arg("base_directory"),
        py::arg("directory"), py::arg("start"), py::arg("progress"));
  m.attr("__version__") = std::string(thicken::version());
}
