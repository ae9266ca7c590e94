#pragma once
// What a driver needs from an integrator of an OdeSystem: one step at a time, events at the end
// of a step, dense output inside the last step, statistics. CvodeIntegrator (adaptive, CVODE)
// and FixedStepIntegrator (the explicit baseline) implement it; make_integrator picks one.
#include <limits>
#include <memory>
#include <span>

#include "thicken/core/fields.hpp"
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
  long roots_found = 0;  // steps that ended at a located root or past a step-end one
  long restarts = 0;     // CVodeReInit calls and re-creations
};

constexpr auto fields(std::type_identity<IntegratorStatistics>) {
  using S = IntegratorStatistics;
  return std::tuple{Field{"steps", &S::steps},
                    Field{"rhs_evals", &S::rhs_evals},
                    Field{"linear_rhs_evals", &S::linear_rhs_evals},
                    Field{"error_test_failures", &S::error_test_failures},
                    Field{"nonlinear_iterations", &S::nonlinear_iterations},
                    Field{"nonlinear_failures", &S::nonlinear_failures},
                    Field{"linear_iterations", &S::linear_iterations},
                    Field{"root_evals", &S::root_evals},
                    Field{"roots_found", &S::roots_found},
                    Field{"restarts", &S::restarts}};
}

inline IntegratorStatistics operator+(const IntegratorStatistics& a,
                                      const IntegratorStatistics& b) {
  return sum_of_fields(a, b);
}

class Integrator {
 public:
  enum class StepResult { step, root, reached };
  virtual ~Integrator() = default;

  // One step towards t_stop (never past it; infinite: no stop time, the caller interpolates).
  // After StepResult::root the last step's interpolant is still valid; handle_roots() (or the
  // next step) then applies the system's on_roots. More than settings.max_steps steps without
  // reaching a stop time or a call of output_reached() is a SolverError (too much work).
  virtual StepResult step(double t_stop = std::numeric_limits<double>::infinity()) = 0;
  virtual void handle_roots() = 0;
  // Tells the integrator an output was reached: resets the step budget of settings.max_steps.
  virtual void output_reached() = 0;
  // Steps until t_stop is reached exactly (handling roots on the way).
  void advance_to(double t_stop);

  virtual double time() const = 0;
  virtual std::span<const double> state() const = 0;
  // The solution at t inside the last step.
  virtual void interpolate(double t, std::span<double> y) const = 0;
  virtual IntegratorStatistics statistics() const = 0;
};

// CVODE for bdf and adams, the fixed-step baseline for euler and midpoint.
std::unique_ptr<Integrator> make_integrator(OdeSystem& system, const IntegratorSettings& settings,
                                            double t0, std::span<const double> y0);

}  // namespace thicken
