#include "thicken/integrate/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

#include "thicken/core/error.hpp"
#include "thicken/integrate/vectorised_operations.hpp"

namespace thicken {

namespace {
constexpr int kMaxErrorTestFailures = 20;
}
namespace {

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by CVODE
  std::string s = name ? name : "";
  std::free(name);
  return s;
}

void check(int flag, const char* call) {
  if (flag < 0) throw SolverError(call, flag, flag_name(flag));
}

template <class T>
T* check_ptr(T* p, const char* call) {
  if (!p) throw SolverError(call, 0, "returned NULL (out of memory?)");
  return p;
}

std::span<double> view(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<std::size_t>(N_VGetLength(v))};
}

}  // namespace

// RAII owner of every SUNDIALS object, destroyed in reverse order of creation.
struct CvodeIntegrator::Handles {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNLinearSolver ls = nullptr;
  SUNNonlinearSolver nls = nullptr;
  std::exception_ptr pending;  // exception thrown inside a callback, rethrown after CVode returns
  std::string last_message;    // CVODE's own account of its last error, for SolverError

  ~Handles() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// C callbacks: never let a C++ exception cross SUNDIALS; store it and return an unrecoverable
// failure instead.
struct CvodeCallbacks {
  // CVODE's messages go into the SolverError instead of stderr.
  static void error_message(int, const char*, const char* function, char* msg, void* data) {
    auto* handles = static_cast<CvodeIntegrator::Handles*>(data);
    handles->last_message = std::string(function) + ": " + msg;
  }
  static int rhs(double t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<CvodeIntegrator*>(data);
    try {
      self->system_.rhs(t, view(y), view(ydot));
      return 0;
    } catch (const RecoverableError&) {
      return 1;  // CVODE retries with a smaller step
    } catch (...) {
      self->h_->pending = std::current_exception();
      return -1;
    }
  }
  static int jacobian_rhs(double t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<CvodeIntegrator*>(data);
    try {
      self->system_.jacobian_rhs(t, view(y), view(ydot));
      return 0;
    } catch (const RecoverableError&) {
      return 1;  // CVODE retries the difference quotient with a smaller increment
    } catch (...) {
      self->h_->pending = std::current_exception();
      return -1;
    }
  }
  static int weights(N_Vector y, N_Vector w, void* data) {
    auto* self = static_cast<CvodeIntegrator*>(data);
    const auto yv = view(y);
    auto wv = view(w);
    const double rtol = self->settings_.rtol;
    const double atol = self->settings_.atol;
    for (std::size_t i = 0; i < yv.size(); ++i) {
      const double scale = self->scale_[i] > 0.0 ? self->scale_[i] : std::abs(yv[i]);
      const double tol = rtol * scale + atol;
      if (!(tol > 0.0)) return -1;
      wv[i] = 1.0 / tol;
    }
    return 0;
  }
  static int roots(double t, N_Vector y, double* g, void* data) {
    auto* self = static_cast<CvodeIntegrator*>(data);
    try {
      self->system_.roots(t, view(y), {g, self->system_.root_count()});
      // A root left to the step's end never changes sign for CVODE, which then never locates it.
      // The true values are kept: CVODE's last call in a step is at the step's end.
      if (self->unlocated_ > 0) {
        self->g_.assign(g, g + self->located_.size());
        self->g_time_ = t;
        for (std::size_t k = 0; k < self->located_.size(); ++k)
          if (!self->located_[k]) g[k] = 1.0;
      }
      return 0;
    } catch (...) {
      self->h_->pending = std::current_exception();
      return -1;
    }
  }
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, const IntegratorSettings& settings, double t0,
                                 std::span<const double> y0)
    : system_(system), settings_(settings), y_(y0.begin(), y0.end()), t_(t0) {
  create(t0, 0.0);
}

void CvodeIntegrator::create(double t0, double first_step) {
  if (y_.size() != system_.dimension())
    throw Error("CvodeIntegrator: the state has " + std::to_string(y_.size()) +
                " entries, the system " + std::to_string(system_.dimension()));
  h_.reset();  // the old CVODE objects go before the new ones are made
  h_ = std::make_unique<Handles>();
  scale_.assign(system_.dimension(), 0.0);
  system_.component_scales(scale_);
  const auto n = static_cast<sunindextype>(system_.dimension());

  check(SUNContext_Create(nullptr, &h_->ctx), "SUNContext_Create");
  h_->y = check_ptr(N_VNew_Serial(n, h_->ctx), "N_VNew_Serial");
  use_vectorised_operations(h_->y);
  std::copy(y_.begin(), y_.end(), N_VGetArrayPointer(h_->y));

  const bool bdf = settings_.method == IntegrationMethod::bdf;
  h_->mem = check_ptr(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, h_->ctx), "CVodeCreate");
  check(CVodeInit(h_->mem, &CvodeCallbacks::rhs, t0, h_->y), "CVodeInit");
  check(CVodeSetUserData(h_->mem, this), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(h_->mem, &CvodeCallbacks::error_message, h_.get()),
        "CVodeSetErrHandlerFn");
  check(CVodeWFtolerances(h_->mem, &CvodeCallbacks::weights), "CVodeWFtolerances");
  check(CVodeSetMaxNumSteps(h_->mem, settings_.max_steps), "CVodeSetMaxNumSteps");
  // A force jump that does not restart CVODE (RestartPolicy::on_state_jumps) is absorbed by
  // cutting the step until the jump's error passes; CVODE's 7 failures cut it by about 1e-5,
  // too little at rtol 1e-10 with positions held to overlaps of F*.
  check(CVodeSetMaxErrTestFails(h_->mem, kMaxErrorTestFailures), "CVodeSetMaxErrTestFails");
  if (settings_.max_step > 0.0)
    check(CVodeSetMaxStep(h_->mem, settings_.max_step), "CVodeSetMaxStep");
  if (first_step > 0.0) check(CVodeSetInitStep(h_->mem, first_step), "CVodeSetInitStep");
  check(CVodeSetNonlinConvCoef(h_->mem, settings_.nonlinear_convergence), "CVodeSetNonlinConvCoef");

  if (bdf) {
    // Newton iteration (CVODE's default nonlinear solver) with matrix-free GMRES: J v by
    // difference quotients of f, one right-hand side per Krylov iteration.
    h_->ls = check_ptr(SUNLinSol_SPGMR(h_->y, SUN_PREC_NONE, 0, h_->ctx), "SUNLinSol_SPGMR");
    check(CVodeSetLinearSolver(h_->mem, h_->ls, nullptr), "CVodeSetLinearSolver");
    check(CVodeSetJacTimesRhsFn(h_->mem, &CvodeCallbacks::jacobian_rhs), "CVodeSetJacTimesRhsFn");
    check(CVodeSetEpsLin(h_->mem, settings_.linear_convergence), "CVodeSetEpsLin");
  } else {
    // Adams for non-stiff problems: fixed-point (functional) iteration, no linear solve.
    h_->nls = check_ptr(SUNNonlinSol_FixedPoint(h_->y, 0, h_->ctx), "SUNNonlinSol_FixedPoint");
    check(CVodeSetNonlinearSolver(h_->mem, h_->nls), "CVodeSetNonlinearSolver");
  }
  const auto roots = static_cast<int>(system_.root_count());
  root_info_.assign(static_cast<std::size_t>(roots), 0);
  root_direction_.assign(static_cast<std::size_t>(roots), 0);
  root_jump_.assign(static_cast<std::size_t>(roots), EventJump::state);
  located_.assign(static_cast<std::size_t>(roots), 1);
  unlocated_ = 0;
  if (roots > 0) {
    check(CVodeRootInit(h_->mem, roots, &CvodeCallbacks::roots), "CVodeRootInit");
    update_root_directions();
  }
}

void CvodeIntegrator::update_root_directions() {
  if (root_direction_.empty()) return;
  system_.root_directions(root_direction_);
  system_.root_jumps(root_jump_);
  unlocated_ = 0;
  for (std::size_t k = 0; k < located_.size(); ++k) {
    located_[k] = root_direction_[k] == 0 || restarts_at(root_jump_[k]);
    if (!located_[k]) ++unlocated_;
  }
  check(CVodeSetRootDirection(h_->mem, root_direction_.data()), "CVodeSetRootDirection");
}

bool CvodeIntegrator::restarts_at(EventJump jump) const {
  // Without a restart CVODE carries on from its own history, so a jump in y always restarts.
  switch (settings_.restart) {
    case RestartPolicy::every_event:
      return true;
    case RestartPolicy::on_jumps:
      return jump != EventJump::none;
    case RestartPolicy::on_force_jumps:
      return jump == EventJump::force || jump == EventJump::state;
    case RestartPolicy::on_state_jumps:
      return jump == EventJump::state;
  }
  return true;
}

bool CvodeIntegrator::mark_step_end_roots() {
  if (unlocated_ == 0) return false;
  if (!(g_time_ == t_) || g_.size() != located_.size()) {
    g_.resize(located_.size());
    system_.roots(t_, y_, g_);
    ++step_end_root_evals_;
  }
  bool any = false;
  for (std::size_t k = 0; k < located_.size(); ++k) {
    if (located_[k]) continue;
    if (past_watched_zero(root_direction_[k], g_[k])) {
      root_info_[k] = root_direction_[k];
      any = true;
    }
  }
  return any;
}

void CvodeIntegrator::resize(double t, std::span<const double> y) {
  before_restart_ = statistics();
  ++before_restart_.restarts;
  const double h_last = last_step();
  step_end_root_evals_ = 0;
  y_.assign(y.begin(), y.end());
  t_ = t;
  create(t, h_last);
}

CvodeIntegrator::~CvodeIntegrator() = default;

CvodeIntegrator::StepResult CvodeIntegrator::step(double t_stop) {
  handle_roots();  // a root the caller left pending is applied before stepping on
  if (system_.needs_new_layout(y_)) {
    const std::vector<double> y = system_.new_layout(y_);
    resize(t_, y);
  }
  if (++steps_since_stop_ > settings_.max_steps)
    throw SolverError("CVode", CV_TOO_MUCH_WORK,
                      "more than integrator.max_steps = " + std::to_string(settings_.max_steps) +
                          " steps between outputs (reached t = " + std::to_string(t_) +
                          "); loosen rtol or raise max_steps");
  const bool bounded = std::isfinite(t_stop);
  if (bounded) check(CVodeSetStopTime(h_->mem, t_stop), "CVodeSetStopTime");
  double t_reached = t_;
  // Without a stop time, tout only tells CVODE the direction of integration.
  const double tout = bounded ? t_stop : t_ + 1e10 * std::max(1.0, std::abs(t_));
  const int flag = CVode(h_->mem, tout, h_->y, &t_reached, CV_ONE_STEP);
  if (h_->pending) {
    auto e = h_->pending;
    h_->pending = nullptr;
    std::rethrow_exception(e);
  }
  if (flag < 0) throw SolverError("CVode", flag, flag_name(flag) + ": " + h_->last_message);
  t_ = t_reached;
  const auto yv = view(h_->y);
  std::copy(yv.begin(), yv.end(), y_.begin());
  const bool located = flag == CV_ROOT_RETURN;
  if (located)
    check(CVodeGetRootInfo(h_->mem, root_info_.data()), "CVodeGetRootInfo");
  else
    std::fill(root_info_.begin(), root_info_.end(), 0);
  const bool step_end = mark_step_end_roots();
  if (located || step_end) {
    ++roots_found_;
    root_pending_ = true;
  }
  if (located) return StepResult::root;
  if (bounded && (flag == CV_TSTOP_RETURN || t_ >= t_stop)) {
    steps_since_stop_ = 0;
    return StepResult::reached;  // a root found here is applied by the next handle_roots or step
  }
  return step_end ? StepResult::root : StepResult::step;
}

void CvodeIntegrator::handle_roots() {
  if (!root_pending_) return;
  root_pending_ = false;
  const EventJump jump = system_.on_roots(t_, y_, root_info_);
  g_time_ = std::numeric_limits<double>::quiet_NaN();  // the functions have changed
  if (restarts_at(jump))
    restart(t_, y_);
  else if (jump != EventJump::none)
    follow_switched_rates();
  update_root_directions();
}

void CvodeIntegrator::follow_switched_rates() {
  // Between steps CVODE's history is the Nordsieck array z_j = h^j y^(j) / j! at the last step h
  // (it is rescaled to the next step when that step starts, cvode.c). Setting z_1 = h y' of a
  // component makes its next prediction follow y'; its higher columns keep their old values.
  // CVodeGetNonlinearSystemData hands out z_1 itself.
  long steps = 0;
  check(CVodeGetNumSteps(h_->mem, &steps), "CVodeGetNumSteps");
  double h = 0.0;
  check(CVodeGetLastStep(h_->mem, &h), "CVodeGetLastStep");
  if (steps == 0 || !(h > 0.0)) return;
  system_.switched_rates(y_, h, switched_rates_);
  if (switched_rates_.empty()) return;
  double t_current = 0.0, gamma = 0.0, rl1 = 0.0;
  N_Vector predicted = nullptr, y = nullptr, f = nullptr, z1 = nullptr;
  void* data = nullptr;
  check(CVodeGetNonlinearSystemData(h_->mem, &t_current, &predicted, &y, &f, &gamma, &rl1, &z1,
                                    &data),
        "CVodeGetNonlinearSystemData");
  double* z = N_VGetArrayPointer(z1);
  for (const auto& [component, rate] : switched_rates_) z[component] = h * rate;
}

void CvodeIntegrator::interpolate(double t, std::span<double> y) const {
  N_Vector out = check_ptr(N_VMake_Serial(static_cast<sunindextype>(y.size()), y.data(), h_->ctx),
                           "N_VMake_Serial");
  const int flag = CVodeGetDky(h_->mem, t, 0, out);
  N_VDestroy(out);
  check(flag, "CVodeGetDky");
}

void CvodeIntegrator::restart(double t, std::span<const double> y) {
  before_restart_ = statistics();
  ++before_restart_.restarts;
  step_end_root_evals_ = 0;
  double h_last = 0.0;
  check(CVodeGetLastStep(h_->mem, &h_last), "CVodeGetLastStep");
  std::copy(y.begin(), y.end(), N_VGetArrayPointer(h_->y));
  std::copy(y.begin(), y.end(), y_.begin());
  t_ = t;
  check(CVodeReInit(h_->mem, t, h_->y), "CVodeReInit");
  // A first-step guess persists across CVodeReInit; the last step makes the restart cheap.
  if (h_last > 0.0) check(CVodeSetInitStep(h_->mem, h_last), "CVodeSetInitStep");
}

IntegratorStatistics CvodeIntegrator::statistics() const {
  IntegratorStatistics s = before_restart_;
  long v = 0;
  check(CVodeGetNumSteps(h_->mem, &v), "CVodeGetNumSteps");
  s.steps += v;
  check(CVodeGetNumRhsEvals(h_->mem, &v), "CVodeGetNumRhsEvals");
  s.rhs_evals += v;
  check(CVodeGetNumErrTestFails(h_->mem, &v), "CVodeGetNumErrTestFails");
  s.error_test_failures += v;
  check(CVodeGetNumNonlinSolvIters(h_->mem, &v), "CVodeGetNumNonlinSolvIters");
  s.nonlinear_iterations += v;
  check(CVodeGetNumNonlinSolvConvFails(h_->mem, &v), "CVodeGetNumNonlinSolvConvFails");
  s.nonlinear_failures += v;
  if (h_->ls) {
    check(CVodeGetNumLinRhsEvals(h_->mem, &v), "CVodeGetNumLinRhsEvals");
    s.linear_rhs_evals += v;
    s.rhs_evals += v;
    check(CVodeGetNumLinIters(h_->mem, &v), "CVodeGetNumLinIters");
    s.linear_iterations += v;
  }
  if (!root_info_.empty()) {
    check(CVodeGetNumGEvals(h_->mem, &v), "CVodeGetNumGEvals");
    s.root_evals += v + step_end_root_evals_;
  }
  s.roots_found = roots_found_;
  return s;
}

double CvodeIntegrator::last_step() const {
  double h = 0.0;
  check(CVodeGetLastStep(h_->mem, &h), "CVodeGetLastStep");
  return h;
}

}  // namespace thicken
