#include "thicken/core/error.hpp"

namespace thicken {

InputError::InputError(std::string key, std::string value, std::string allowed)
    : Error(key + " = " + value + " is not allowed: " + allowed), key_(std::move(key)) {}

InputError::InputError(std::string message) : Error(std::move(message)) {}

SolverError::SolverError(std::string call, int code, std::string detail)
    : Error(call + " failed with code " + std::to_string(code) +
            (detail.empty() ? std::string() : ": " + detail)),
      call_(std::move(call)),
      code_(code) {}

}  // namespace thicken
