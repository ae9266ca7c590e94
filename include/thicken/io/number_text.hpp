#pragma once
// Numbers as text for output files: the shortest form that reads back to the same double, so
// configurations and tables round-trip exactly.
#include <string>

namespace thicken {

std::string exact_text(double value);

}  // namespace thicken
