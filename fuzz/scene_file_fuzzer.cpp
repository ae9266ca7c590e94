// parse_scene on arbitrary text: a RunSetup (whose JSON echo can be written) or an InputError
// naming the file; never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "thicken/io/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::string_view origin = "fuzz_scene.toml";
  try {
    const thicken::RunSetup setup =
        thicken::parse_scene(thicken::fuzz::as_text(data, size), origin);
    (void)thicken::to_json(setup).dump();
  } catch (const thicken::InputError& e) {
    thicken::fuzz::expect_names(e, origin);
  }
  return 0;
}
