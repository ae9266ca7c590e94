#pragma once
// The only thing an integrator sees: dy/dt = f(t, y), optional root functions g(t, y) for events,
// and the natural size of each component for the error test. No physics here.
#include <cstddef>
#include <span>
#include <vector>

namespace thicken {

// What a switch at a root does to the ODE, from mild to severe: nothing discontinuous; a jump in
// f confined to auxiliary components (rate: the velocities of a mechanical system stay
// continuous); a jump in f of the main coordinates too (force: the velocities jump); a jump in y
// (and so in f).
enum class EventJump { none, rate, force, state };

// Whether g is on the watched side of zero of a root watched one way (+1: g > 0, -1: g < 0): where
// a switch not located is made (OdeSystem::root_jumps). Never for a root watched both ways (0).
inline bool past_watched_zero(int direction, double g) {
  return direction * g > 0.0;
}

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  virtual std::size_t dimension() const = 0;

  // Writes f(t, y) into ydot. Pure: the result depends on (t, y) and the system's discrete state
  // (changed only in on_roots), never on the history of calls. May throw.
  virtual void rhs(double t, std::span<const double> y, std::span<double> ydot) = 0;

  // f for the Jacobian-vector difference quotients of implicit methods (CVODE's probes of f
  // near y): may be less accurate than rhs (a looser inner solve), and must not change what
  // later rhs calls return. Default: rhs.
  virtual void jacobian_rhs(double t, std::span<const double> y, std::span<double> ydot) {
    rhs(t, y, ydot);
  }

  // Natural size of each component, used instead of |y_i| in the relative error test
  // (IntegratorSettings::rtol). Default: 0 for all, meaning "use |y_i|" (CVODE's usual test).
  virtual void component_scales(std::span<double> scale) const;

  // The largest time step of a fixed-step method that moves no part of the system by more than
  // `displacement` (in natural scales), given ydot = f(t, y) just evaluated by rhs(t, y, ydot).
  // Default: displacement * scale_i / |ydot_i| over all components (|y_i| where scale_i = 0).
  virtual double largest_step(std::span<const double> y, std::span<const double> ydot,
                              double displacement) const;

  // Event functions: CVODE locates the zeros of g_k(t, y) between steps.
  virtual std::size_t root_count() const { return 0; }
  virtual void roots(double /*t*/, std::span<const double> /*y*/, std::span<double> /*g*/) {}
  // Which crossings of each g_k count: +1 upward only, -1 downward only, 0 both. Asked again
  // after every on_roots, so a switched event can watch the opposite direction.
  virtual void root_directions(std::span<int> direction) const {
    for (int& d : direction) d = 0;
  }
  // What the switch at each g_k's root does (see on_roots), asked with root_directions. An
  // integrator that does not restart at a switch carries on from the end of its step, where the
  // switch then takes effect whenever it was located: so it need not locate it, and may instead
  // check at each step's end whether g_k is on the watched side of zero (g_k > 0 for +1, g_k < 0
  // for -1; a root watched both ways is always located). A switch must therefore leave its own
  // new functions on their unwatched sides. Default: every switch a jump in y (all located).
  virtual void root_jumps(std::span<EventJump> jump) const {
    for (EventJump& j : jump) j = EventJump::state;
  }
  // Called at a root (located, or found at a step's end); which[k] = +1 / -1 for g_k crossing
  // upward / downward, 0 if not. May change the discrete state, and y only when it returns
  // EventJump::state. Says what the switch did, so that the integrator can restart by
  // IntegratorSettings::restart.
  virtual EventJump on_roots(double /*t*/, std::span<double> /*y*/,
                             std::span<const int> /*which*/) {
    return EventJump::none;
  }
  // After an on_roots that the integrator does not restart at: for the components whose rate
  // jumped there and is known without a full evaluation of f, their mean rate over the next
  // `step` (component, rate). The integrator puts them into its history, so that its next
  // prediction follows the new rates instead of extrapolating the old ones. Default: none.
  virtual void switched_rates(std::span<const double> /*y*/, double /*step*/,
                              std::vector<std::pair<std::size_t, double>>& rates) {
    rates.clear();
  }

  // A system whose state layout changes (e.g. spring slots following the neighbour list) says so
  // here; the integrator then restarts from new_layout(y), whose size is the new dimension().
  // Checked before every step, after the caller has used the last step (outputs).
  virtual bool needs_new_layout(std::span<const double> /*y*/) const { return false; }
  virtual std::vector<double> new_layout(std::span<const double> y) { return {y.begin(), y.end()}; }
};

}  // namespace thicken
