#pragma once
// What every fuzz target demands of a refusal: an InputError (any other exception escapes the
// target and libFuzzer reports it) whose message names the input, so a user can find it.
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "thicken/core/error.hpp"

namespace thicken::fuzz {

// The message must name origin (or, where the error is about another file the input names,
// that file: also).
inline void expect_names(const InputError& e, std::string_view origin, std::string_view also = {}) {
  const std::string_view message = e.what();
  if (message.find(origin) != std::string_view::npos) return;
  if (!also.empty() && message.find(also) != std::string_view::npos) return;
  std::fprintf(stderr, "InputError does not name \"%.*s\": %s\n", static_cast<int>(origin.size()),
               origin.data(), e.what());
  std::abort();
}

inline std::string_view as_text(const unsigned char* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace thicken::fuzz
