#pragma once
// Wall-time accounting of where a run's time goes (the time split in summary.json): a scope adds
// its duration to a counter in seconds. Two clock reads per scope, negligible beside the work.
#include <chrono>

namespace thicken {

class ScopedTimer {
 public:
  explicit ScopedTimer(double& seconds)
      : seconds_(seconds), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& seconds_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace thicken
