#pragma once
// How CVODE integrates the ODE system. Plain validated data (io/scene_file checks ranges).

namespace thicken {

// CVODE's linear multistep families: BDF (stiff; Newton iteration with matrix-free GMRES) or
// Adams-Moulton (non-stiff; fixed-point iteration, no linear solve); or the fixed-step baseline:
// explicit Euler or the midpoint predictor-corrector (integrate/fixed_step_integrator.hpp).
enum class IntegrationMethod { bdf, adams, euler, midpoint };

inline bool is_fixed_step(IntegrationMethod m) {
  return m == IntegrationMethod::euler || m == IntegrationMethod::midpoint;
}
inline const char* integration_method_name(IntegrationMethod m) {
  switch (m) {
    case IntegrationMethod::bdf:
      return "bdf";
    case IntegrationMethod::adams:
      return "adams";
    case IntegrationMethod::euler:
      return "euler";
    case IntegrationMethod::midpoint:
      return "midpoint";
  }
  return "unknown";
}

// When CVODE restarts (drops its history) at an event: at every one; where f or y jumps; where
// the forces (EventJump::force) or y jump; or only where y jumps (a jump in f alone left to the
// error control). A jump in y always restarts.
enum class RestartPolicy { every_event, on_jumps, on_force_jumps, on_state_jumps };

struct IntegratorSettings {
  IntegrationMethod method = IntegrationMethod::bdf;
  // Local error test per component i: |e_i| <= rtol * scale_i + atol, where scale_i is the
  // component's natural size from the ODE system (the particle radius for a position), not |y_i|:
  // unwrapped positions grow without bound under shear, their required accuracy does not.
  double rtol = 1e-3;   // dimensionless, in (0, 1); chosen by the accuracy study (docs/accuracy.md)
  double atol = 1e-10;  // in the component's unit (a for positions), >= 0
  long max_steps = 500000;  // CVODE steps allowed between two outputs, >= 1
  double max_step = 0.0;    // largest step in t*, 0 = unlimited
  RestartPolicy restart = RestartPolicy::on_state_jumps;  // measured fastest (docs/performance.md)
  // Fixed-step methods only: the largest displacement per step, in particle radii (LF-DEM's
  // disp_max), > 0.
  double disp_max = 1e-3;
  // Natural size of a tangential spring in the error test, in units of its Coulomb length
  // mu F* / k_t, > 0. At 1 a spring is held 5000 times tighter than a position (2e-8 a against
  // 1e-4 a at the paper's k_t) and the springs set nearly every step; 10 halves the steps at the
  // same accuracy (docs/performance.md, "Why CVODE takes many steps").
  // A constant: 30 and 100 only traded error for time as a looser rtol does (docs/accuracy.md).
  static constexpr double spring_scale = 10.0;
  // Where a contact law switches at a critical load F*, a position's natural size in the error
  // test is at most this many overlaps F*/k_n (the overlap at which a contact's normal force
  // reaches F*), and never more than its particle's radius. At the default rtol a normal force is
  // then held to about F*/10. Held to the radius (1e-3 a against F*'s 1e-4 a at the paper's
  // k_n), integration error alone pushed contacts across F* below the onset of thickening:
  // spurious friction switches, steps cut at them, Z far too low and eta_r 1-5 % high
  // (docs/accuracy.md).
  static constexpr double position_scale = 100.0;
  // CVODE's Newton (or fixed-point) convergence coefficient (CVodeSetNonlinConvCoef; CVODE's own
  // default 0.1): 0.3 saves 17 % of the right-hand sides at no loss of accuracy.
  static constexpr double nonlinear_convergence = 0.3;
  // GMRES's tolerance as a fraction of Newton's (CVodeSetEpsLin; CVODE's own default 0.05), in
  // (0, 1]. 0.5 takes 0.58-0.86x the right-hand sides of 0.05 at rtol 1e-3 on docs/accuracy.md's
  // five scenes, at 0.91x the position error and 0.69x the eta_r-history error (geometric
  // means), and 0.68-0.92x the CPU on the paper's scene (docs/performance.md).
  double linear_convergence = 0.5;
};

}  // namespace thicken
