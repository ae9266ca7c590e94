// parse_configuration on arbitrary text: a Configuration or an InputError naming the file. What
// is accepted must round-trip: written back and read again, it is the same configuration.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "fuzz_support.hpp"
#include "thicken/io/configuration_file.hpp"

namespace {

bool same(const thicken::Configuration& a, const thicken::Configuration& b) {
  if (a.box.edge() != b.box.edge() || a.strain != b.strain || a.time != b.time ||
      a.particles.size() != b.particles.size())
    return false;
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    if (a.particles.position[i] != b.particles.position[i] ||
        a.particles.radius[i] != b.particles.radius[i] ||
        a.particles.species[i] != b.particles.species[i])
      return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::string_view origin = "fuzz_configuration.xyz";
  thicken::Configuration c;
  try {
    c = thicken::parse_configuration(thicken::fuzz::as_text(data, size), origin);
  } catch (const thicken::InputError& e) {
    thicken::fuzz::expect_names(e, origin);
    return 0;
  }
  std::ostringstream written;
  thicken::write_xyz_frame(written, c);
  if (!same(thicken::parse_configuration(written.str(), origin), c)) {
    std::fprintf(stderr, "configuration does not round-trip:\n%s", written.str().c_str());
    std::abort();
  }
  return 0;
}
