// Shears the default scene (the one `thicken run` runs with no scene) by strain 0.05 through the
// installed library, and prints its viscosity: the smallest program built on thicken.
//   consumer OUTPUT_DIRECTORY
#include <cstdio>
#include <filesystem>
#include <string>

#include "thicken/core/version.hpp"
#include "thicken/io/output_directory.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/simulation/simulation.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer OUTPUT_DIRECTORY\n");
    return 2;
  }
  thicken::RunSetup setup = thicken::parse_scene(thicken::default_scene_text(), "<default scene>");
  setup.strain = 0.05;
  setup.average.from = 0.0;
  setup.average.to = 0.05;
  thicken::RunOptions options;
  options.output_directory = argv[1];
  thicken::prepare_output_directory(options.output_directory, false);
  const thicken::RunSummary s =
      thicken::run_simulation(setup, thicken::make_initial_configuration(setup), options);
  std::printf("thicken %s: eta_r = %.2f over strain 0.05 (%s)\n",
              std::string(thicken::version()).c_str(), s.mean("eta_r"),
              std::string(thicken::run_status_name(s.status)).c_str());
  return s.status == thicken::RunStatus::complete ? 0 : 1;
}
