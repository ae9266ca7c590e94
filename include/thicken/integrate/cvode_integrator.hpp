#pragma once
// SUNDIALS CVODE (6.4) behind RAII handles. Every SUNDIALS return code is checked and a failure
// becomes a SolverError naming the call. Statistics accumulate across restarts (CVodeReInit
// resets CVODE's own counters).
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "thicken/integrate/integrator.hpp"

namespace thicken {

class CvodeIntegrator final : public Integrator {
 public:
  // The system must outlive the integrator. y0 has system.dimension() entries.
  CvodeIntegrator(OdeSystem& system, const IntegratorSettings& settings, double t0,
                  std::span<const double> y0);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // One internal step towards t_stop (see Integrator::step). After StepResult::root the step
  // ends at a located root, or at its own end where a root not located (OdeSystem::root_jumps:
  // a switch this integrator does not restart at) is past zero.
  StepResult step(double t_stop = std::numeric_limits<double>::infinity()) override;
  void handle_roots() override;
  void output_reached() override { steps_since_stop_ = 0; }

  double time() const override { return t_; }
  std::span<const double> state() const override { return y_; }
  // Interpolated solution at t in the last step's interval [time() - last_step(), time()]
  // (CVodeGetDky).
  void interpolate(double t, std::span<double> y) const override;

  // Restarts from (t, y): history dropped, order 1; keeps the last step size as first guess.
  void restart(double t, std::span<const double> y);
  // Restarts from (t, y) where the system's dimension (or number of root functions) has
  // changed: CVODE 6.4 cannot resize, so its objects are made anew; statistics carry over.
  void resize(double t, std::span<const double> y);

  IntegratorStatistics statistics() const override;  // accumulated over restarts
  double last_step() const;

 private:
  struct Handles;
  void create(double t0, double first_step);  // makes h_ for the current y_, system_, settings_
  void update_root_directions();              // and which roots CVODE locates
  bool restarts_at(EventJump jump) const;
  // Writes the system's switched rates into CVODE's history after an unrestarted switch.
  void follow_switched_rates();
  std::vector<std::pair<std::size_t, double>> switched_rates_;
  bool mark_step_end_roots();  // sets root_info_ for the unlocated roots past zero at (t_, y_)
  std::unique_ptr<Handles> h_;
  OdeSystem& system_;
  IntegratorSettings settings_;
  std::vector<double> y_;
  std::vector<double> scale_;
  double t_ = 0.0;
  IntegratorStatistics before_restart_;
  std::vector<int> root_info_;
  std::vector<int> root_direction_;
  std::vector<EventJump> root_jump_;
  std::vector<char> located_;  // CVODE locates g_k; the others are checked at step ends
  std::size_t unlocated_ = 0;
  std::vector<double> g_;  // the roots' true values at g_time_ (see CvodeCallbacks::roots)
  double g_time_ = std::numeric_limits<double>::quiet_NaN();
  long step_end_root_evals_ = 0;  // since the last restart
  long roots_found_ = 0;
  bool root_pending_ = false;
  long steps_since_stop_ = 0;

  friend struct CvodeCallbacks;
};

}  // namespace thicken
