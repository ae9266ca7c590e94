#include "thicken/io/number_text.hpp"

#include <charconv>

namespace thicken {

std::string exact_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace thicken
