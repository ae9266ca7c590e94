#pragma once
// Scene files (TOML). Every key, its meaning, unit and default: docs/user-guide.md ("Scene files").
// Unknown keys, missing required keys, wrong types and out-of-range values are refused with an
// InputError that names the key, the value and what is allowed, before any work is done.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "thicken/dynamics/resistance_solver.hpp"
#include "thicken/integrate/integrator_settings.hpp"
#include "thicken/io/output_settings.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/rheology/strain_window.hpp"
#include "thicken/scene/control_protocol.hpp"
#include "thicken/scene/scene.hpp"

namespace thicken {

// Everything a scene file says: the physics (Scene) and how to run it.
struct RunSetup {
  Scene scene;
  ControlProtocol protocol;  // [[control.stage]]: scene.control is then the first stage's
  NeighbourSettings neighbours;
  IntegratorSettings integrator;
  ForceBalanceSettings force_balance;
  double strain = 1.0;  // strain to shear by in this run, > 0
  OutputSettings output;
  StrainWindow average;  // steady-state window, within [0, strain] of this run's strain axis
  std::filesystem::path base_directory;  // where relative paths in the file are resolved
  // The text parsed and its origin, kept so that a checkpoint can carry its own scene.
  std::string source_text;
  std::string source_origin;
};

// Parses scene text; origin names the source in error messages (a path or "<default scene>").
// known_radii, when given (a checkpoint's), stand for a radii_file's, which is then not read: a
// resume must not depend on a file that may have changed or gone since the run began.
RunSetup parse_scene(std::string_view text, std::string_view origin,
                     const std::filesystem::path& base_directory = {},
                     std::span<const double> known_radii = {});
RunSetup read_scene_file(const std::filesystem::path& path);

// The default scene compiled into the binary (examples/default/scene.toml).
std::string_view default_scene_text();

// The fully resolved setup (defaults filled in) as JSON, for summary.json's scene echo.
nlohmann::json to_json(const RunSetup& setup);

}  // namespace thicken
