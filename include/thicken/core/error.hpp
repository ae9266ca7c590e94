#pragma once
// Exceptions of the project. Each says what went wrong in words a user can act on.
#include <stdexcept>
#include <string>

namespace thicken {

// Base of every exception thrown by thicken.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input: names the key, the value found and what is allowed.
class InputError : public Error {
 public:
  InputError(std::string key, std::string value, std::string allowed);
  InputError(std::string message);  // for errors not tied to one key (e.g. a syntax error)
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// A right-hand side that cannot be evaluated at a trial state the integrator may avoid by a
// smaller step (e.g. particles moved past the neighbour skin): CVODE retries with a smaller step.
class RecoverableError : public Error {
 public:
  using Error::Error;
};

// A NaN or Inf in the state or the right-hand side: the run cannot continue from there.
class NumericalError : public Error {
 public:
  using Error::Error;
};

// A SUNDIALS call returned a failure code.
class SolverError : public Error {
 public:
  SolverError(std::string call, int code, std::string detail = {});
  const std::string& call() const { return call_; }
  int code() const { return code_; }

 private:
  std::string call_;
  int code_;
};

}  // namespace thicken
