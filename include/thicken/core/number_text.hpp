#pragma once
// Numbers in messages: six significant digits, the way a user would type them back.
#include <cstdio>
#include <string>

namespace thicken {

inline std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace thicken
