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
  long roots_found = 0;  // returns at a located root
  long restarts = 0;     // CVodeReInit calls and re-creations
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
  // caller interpolates). After StepResult::root the step ends at the root and the last step's
  // interpolant is still valid; handle_roots() (or the next step) then applies the system's
  // on_roots and restarts if needed. More than settings.max_steps steps without reaching a stop
  // time or a call of output_reached() is a SolverError (too much work).
  StepResult step(double t_stop = std::numeric_limits<double>::infinity());
  void handle_roots();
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
  // Restarts from (t, y) where the system's dimension (or number of root functions) has
  // changed: CVODE 6.4 cannot resize, so its objects are made anew; statistics carry over.
  void resize(double t, std::span<const double> y);

  IntegratorStatistics statistics() const;  // accumulated over restarts
  double last_step() const;

 private:
  struct Handles;
  void create(double t0, double first_step);  // makes h_ for the current y_, system_, settings_
  void update_root_directions();
  std::unique_ptr<Handles> h_;
  OdeSystem& system_;
  IntegratorSettings settings_;
  std::vector<double> y_;
  std::vector<double> scale_;
  double t_ = 0.0;
  IntegratorStatistics before_restart_;
  std::vector<int> root_info_;
  std::vector<int> root_direction_;
  long roots_found_ = 0;
  bool root_pending_ = false;
  long steps_since_stop_ = 0;

  friend struct CvodeCallbacks;
};

}  // namespace thicken
