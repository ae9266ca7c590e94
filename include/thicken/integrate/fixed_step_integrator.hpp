#pragma once
// The fixed-step baseline the adaptive integrator is measured against (as LF-DEM integrates):
// explicit Euler, or the midpoint predictor-corrector (Heun: y* = y + dt f(y), then
// y + dt/2 (f(y) + f(y*))), with dt from the largest-displacement rule of the system
// (OdeSystem::largest_step: for a suspension, dt = disp_max / largest non-affine speed and
// dt <= disp_max / gamma_dot). Events are found at step ends: a root function that changed sign
// (in its watched direction) over the step switches there, without locating the root.
#include <vector>

#include "thicken/integrate/integrator.hpp"

namespace thicken {

class FixedStepIntegrator final : public Integrator {
 public:
  FixedStepIntegrator(OdeSystem& system, const IntegratorSettings& settings, double t0,
                      std::span<const double> y0);

  StepResult step(double t_stop = std::numeric_limits<double>::infinity()) override;
  void handle_roots() override;
  void output_reached() override { steps_since_stop_ = 0; }
  double time() const override { return t_; }
  std::span<const double> state() const override { return y_; }
  // Linear between the two ends of the last step (the accuracy of either method's step).
  void interpolate(double t, std::span<double> y) const override;
  IntegratorStatistics statistics() const override { return stats_; }

 private:
  void evaluate_roots(std::vector<double>& g);
  void refresh_roots();  // after a switch or a new layout: g and directions at the current y

  OdeSystem& system_;
  IntegratorSettings settings_;
  std::vector<double> y_, y_previous_, f_, f_star_, y_star_;
  double t_ = 0.0, t_previous_ = 0.0;
  std::vector<double> g_, g_new_;
  std::vector<int> direction_, which_;
  bool root_pending_ = false;
  long steps_since_stop_ = 0;
  IntegratorStatistics stats_;
};

}  // namespace thicken
