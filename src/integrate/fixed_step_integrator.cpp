#include "thicken/integrate/fixed_step_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "thicken/core/error.hpp"

namespace thicken {

FixedStepIntegrator::FixedStepIntegrator(OdeSystem& system, const IntegratorSettings& settings,
                                         double t0, std::span<const double> y0)
    : system_(system), settings_(settings), y_(y0.begin(), y0.end()), t_(t0), t_previous_(t0) {
  if (y_.size() != system_.dimension())
    throw Error("FixedStepIntegrator: the state has " + std::to_string(y_.size()) +
                " entries, the system " + std::to_string(system_.dimension()));
  y_previous_ = y_;
  refresh_roots();
}

void FixedStepIntegrator::evaluate_roots(std::vector<double>& g) {
  g.resize(system_.root_count());
  if (g.empty()) return;
  system_.roots(t_, y_, g);
  ++stats_.root_evals;
}

void FixedStepIntegrator::refresh_roots() {
  direction_.assign(system_.root_count(), 0);
  system_.root_directions(direction_);
  evaluate_roots(g_);
}

Integrator::StepResult FixedStepIntegrator::step(double t_stop) {
  handle_roots();
  if (system_.needs_new_layout(y_)) {
    y_ = system_.new_layout(y_);
    refresh_roots();
  }
  if (++steps_since_stop_ > settings_.max_steps)
    throw SolverError("fixed step", 0,
                      "more than integrator.max_steps = " + std::to_string(settings_.max_steps) +
                          " steps between outputs (reached t = " + std::to_string(t_) +
                          "); raise disp_max or max_steps");
  const std::size_t n = y_.size();
  f_.resize(n);
  system_.rhs(t_, y_, f_);
  ++stats_.rhs_evals;
  double dt = system_.largest_step(y_, f_, settings_.disp_max);
  if (settings_.max_step > 0.0) dt = std::min(dt, settings_.max_step);
  const bool bounded = std::isfinite(t_stop);
  if (bounded) dt = std::min(dt, t_stop - t_);
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw SolverError("fixed step", 0, "no usable time step at t = " + std::to_string(t_));
  y_previous_ = y_;
  t_previous_ = t_;
  if (settings_.method == IntegrationMethod::midpoint) {
    y_star_.resize(n);
    f_star_.resize(n);
    for (std::size_t i = 0; i < n; ++i) y_star_[i] = y_[i] + dt * f_[i];
    system_.rhs(t_ + dt, y_star_, f_star_);
    ++stats_.rhs_evals;
    for (std::size_t i = 0; i < n; ++i) y_[i] += 0.5 * dt * (f_[i] + f_star_[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i) y_[i] += dt * f_[i];
  }
  for (double v : y_)
    if (!std::isfinite(v))
      throw SolverError(
          "fixed step", 0,
          "the state is not finite at t = " + std::to_string(t_ + dt) + "; lower disp_max");
  t_ = bounded && t_stop - t_ <= dt ? t_stop : t_ + dt;
  ++stats_.steps;
  // Events at the step's end: a watched sign change over the step, or a function watched one way
  // that is past zero (a switch leaves its new functions on their unwatched sides, so only a
  // switch missed at a restart, e.g. from a checkpoint inside the crossing step, is found so).
  if (!g_.empty()) {
    evaluate_roots(g_new_);
    which_.assign(g_.size(), 0);
    bool any = false;
    for (std::size_t k = 0; k < g_.size(); ++k) {
      const bool up = g_[k] < 0.0 && g_new_[k] >= 0.0;
      const bool down = g_[k] > 0.0 && g_new_[k] <= 0.0;
      const bool past = past_watched_zero(direction_[k], g_new_[k]);
      if ((up && direction_[k] >= 0) || (down && direction_[k] <= 0) || past) {
        which_[k] = up || (past && direction_[k] > 0) ? 1 : -1;
        any = true;
      }
    }
    g_.swap(g_new_);
    if (any) {
      ++stats_.roots_found;
      root_pending_ = true;
      return StepResult::root;
    }
  }
  if (bounded && t_ >= t_stop) {
    steps_since_stop_ = 0;
    return StepResult::reached;
  }
  return StepResult::step;
}

void FixedStepIntegrator::handle_roots() {
  if (!root_pending_) return;
  root_pending_ = false;
  system_.on_roots(t_, y_, which_);  // a fixed-step method has no history to restart
  refresh_roots();
}

void FixedStepIntegrator::interpolate(double t, std::span<double> y) const {
  const double h = t_ - t_previous_;
  const double w = h > 0.0 ? std::clamp((t - t_previous_) / h, 0.0, 1.0) : 1.0;
  for (std::size_t i = 0; i < y.size() && i < y_.size(); ++i)
    y[i] = (1.0 - w) * y_previous_[i] + w * y_[i];
}

}  // namespace thicken
