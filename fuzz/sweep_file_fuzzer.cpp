// parse_sweep on arbitrary text: a SweepPlan (every run's scene validated) or an InputError
// naming the sweep file. The base scenes it may name are written once into a scratch directory:
// scene.toml (the default scene) and from_file.toml (particles from start.xyz).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.hpp"
#include "thicken/io/scene_file.hpp"
#include "thicken/io/sweep_file.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch;

void remove_scratch() {
  std::error_code ec;
  fs::remove_all(scratch, ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  scratch = fs::temp_directory_path() / ("thicken_sweep_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  std::atexit(remove_scratch);
  std::ofstream(scratch / "scene.toml") << thicken::default_scene_text();
  std::ofstream(scratch / "from_file.toml") << R"([particles]
file = "start.xyz"

[control]
mode = "stress"
shear_stress = 1.0

[terms.stokes_drag]
[terms.contact_spring]
[terms.lubrication]

[run]
strain = 1.0
)";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path path = scratch / "fuzz_sweep.toml";
  try {
    (void)thicken::parse_sweep(thicken::fuzz::as_text(data, size), path);
  } catch (const thicken::InputError& e) {
    // Errors in the base scene it names give that file's path instead.
    thicken::fuzz::expect_names(e, path.string(), "/");
  }
  return 0;
}
