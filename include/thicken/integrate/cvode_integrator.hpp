#pragma once
// SUNDIALS CVODE (6.4) behind RAII handles. Every SUNDIALS return code is checked and a failure
// becomes a SolverError naming the call. Statistics accumulate across restarts (CVodeReInit
// resets CVODE's own counters).
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "thicken/integrate/integrator_settings.hpp"
#include "thicken/integrate/ode_system.hpp"

namespace thicken {

struct IntegratorStatistics {
  long steps = 0;
  long rhs_evals = 0;         // all right-hand sides: the method's plus the linear solver's
  long linear_rhs_evals = 0;  // of which spent on Jacobian-vector difference quotients
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_failures = 0;
  long linear_iterations = 0;
  long root_evals = 0;
  long restarts = 0;
};

class CvodeIntegrator {
 public:
  // The system must outlive the integrator. y0 has system.dimension() entries.
  CvodeIntegrator(OdeSystem& system, const IntegratorSettings& settings, double t0,
                  std::span<const double> y0);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  enum class StepResult { step, root, reached };

  // One internal step towards t_stop (never past it; an infinite t_stop means no stop time, the
  // caller interpolates). After StepResult::root the system's on_roots has been applied and the
  // integrator restarted if it asked for it. More than settings.max_steps steps without reaching a
  // stop time or a call of output_reached() is a SolverError (too much work).
  StepResult step(double t_stop = std::numeric_limits<double>::infinity());
  // Tells the integrator an output was reached: resets the step budget of settings.max_steps.
  void output_reached() { steps_since_stop_ = 0; }
  // Steps until t_stop is reached exactly (handling roots on the way).
  void advance_to(double t_stop);

  double time() const { return t_; }
  std::span<const double> state() const { return y_; }
  // Interpolated solution at t in the last step's interval [time() - last_step(), time()]
  // (CVodeGetDky).
  void interpolate(double t, std::span<double> y) const;

  // Restarts from (t, y): history dropped, order 1; keeps the last step size as first guess.
  void restart(double t, std::span<const double> y);

  IntegratorStatistics statistics() const;  // accumulated over restarts
  double last_step() const;

 private:
  struct Handles;
  std::unique_ptr<Handles> h_;
  OdeSystem& system_;
  IntegratorSettings settings_;
  std::vector<double> y_;
  std::vector<double> scale_;
  double t_ = 0.0;
  IntegratorStatistics before_restart_;
  std::vector<int> root_info_;
  long steps_since_stop_ = 0;

  friend struct CvodeCallbacks;
};

}  // namespace thicken
