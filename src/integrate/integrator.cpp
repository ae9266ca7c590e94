#include "thicken/integrate/integrator.hpp"

#include "thicken/integrate/cvode_integrator.hpp"
#include "thicken/integrate/fixed_step_integrator.hpp"

namespace thicken {

void Integrator::advance_to(double t_stop) {
  while (time() < t_stop) {
    const StepResult r = step(t_stop);
    handle_roots();
    if (r == StepResult::reached) break;
  }
}

std::unique_ptr<Integrator> make_integrator(OdeSystem& system, const IntegratorSettings& settings,
                                            double t0, std::span<const double> y0) {
  if (is_fixed_step(settings.method))
    return std::make_unique<FixedStepIntegrator>(system, settings, t0, y0);
  return std::make_unique<CvodeIntegrator>(system, settings, t0, y0);
}

}  // namespace thicken
