#pragma once
// Configurations as extended XYZ (OVITO reads it): one frame is
//   N
//   Lattice="L 0 0 0 L 0 0 0 L" Properties=species:I:1:pos:R:3:radius:R:1 strain=G time=T
//   species x y z radius      (N lines; species 1 = large, 2 = small; positions in [0, L))
// The Lees-Edwards state is the strain key. Numbers round-trip exactly, so a run started from
// a written configuration continues from the same state.
#include <filesystem>
#include <iosfwd>
#include <string_view>

#include "thicken/scene/configuration.hpp"

namespace thicken {

void write_xyz_frame(std::ostream& out, const Configuration& c);
void write_configuration_file(const std::filesystem::path& path, const Configuration& c);

// Reads the last frame of an extended XYZ file written by write_xyz_frame. Malformed input is an
// InputError naming the file, the line and what was expected.
Configuration read_configuration_file(const std::filesystem::path& path);
// The same from the file's text; origin names the source in error messages (e.g. its path).
Configuration parse_configuration(std::string_view text, std::string_view origin);

}  // namespace thicken
