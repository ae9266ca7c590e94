#pragma once
// y' = 1 until y reaches 1, then y' = 2: a switch that makes only f jump, watched upwards; after it
// the function is -1, on its unwatched side. It declares itself as `declared` to the integrator
// (OdeSystem::root_jumps), which decides whether CVODE locates it, and reports the same jump once
// made (a declared jump in y reports a jump in f: a switch that turns out milder than declared).
#include "thicken/integrate/ode_system.hpp"

namespace thicken::testing {

class RampSystem : public OdeSystem {
 public:
  explicit RampSystem(EventJump declared = EventJump::rate) : declared_(declared) {}
  std::size_t dimension() const override { return 1; }
  void rhs(double, std::span<const double>, std::span<double> ydot) override {
    ydot[0] = switched ? 2.0 : 1.0;
  }
  std::size_t root_count() const override { return 1; }
  void roots(double, std::span<const double> y, std::span<double> g) override {
    g[0] = switched ? -1.0 : y[0] - 1.0;
  }
  void root_directions(std::span<int> direction) const override { direction[0] = +1; }
  void root_jumps(std::span<EventJump> jump) const override { jump[0] = declared_; }
  EventJump on_roots(double t, std::span<double>, std::span<const int> which) override {
    if (which[0] == +1 && !switched) {
      switched = true;
      switch_time = t;
    }
    return declared_ == EventJump::state ? EventJump::rate : declared_;
  }
  // With reports_new_rate: the new rate 2, for CVODE's history (CvodeIntegrator::
  // follow_switched_rates).
  void switched_rates(std::span<const double>, double,
                      std::vector<std::pair<std::size_t, double>>& rates) override {
    rates.clear();
    if (reports_new_rate && switched) rates.emplace_back(0, 2.0);
  }
  bool reports_new_rate = false;
  bool switched = false;
  double switch_time = -1.0;

 private:
  EventJump declared_;
};

}  // namespace thicken::testing
