// Two equal spheres (radius 1) pushed together head-on by a constant force F, with Stokes drag
// and regularised squeeze lubrication (docs/model.md M3, M4): the gap h obeys
//   dh/dt = -2F / (1 + 1 / (2 (h + delta))),   so   (h - h0) + ln((h + delta)/(h0 + delta)) / 2 =
//   -2 F t.
// The driver shows how to build a system from terms, one of them the user's own, integrate it
// with CVODE and read the state. It prints the gap against the closed form over four decades.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/cvode_integrator.hpp"
#include "thicken/terms/interaction_term.hpp"
#include "thicken/terms/lubrication.hpp"
#include "thicken/terms/stokes_drag.hpp"

using namespace thicken;

// A pair force of one's own: pushes every pair within range together with a constant force.
class ConstantSqueeze final : public InteractionTerm {
 public:
  explicit ConstantSqueeze(double force) : force_(force) {}
  std::string_view name() const override { return "constant_squeeze"; }
  bool is_pair_term() const override { return true; }
  double range(double, double) const override { return 1.0; }
  void add_pair_force(const PairGeometry& pair, PairForce& out) const override {
    out.force_on_i += force_ * pair.normal;  // towards j
  }

 private:
  double force_;
};

int main() {
  const double h0 = 0.4, delta = 1e-6, force = 1.0;
  Configuration start{Particles{}, LeesEdwardsBox(30.0), 0.0, 0.0};
  start.particles.add(Vec3(10.0, 10.0, 10.0), 1.0, Species::small);
  start.particles.add(Vec3(12.0 + h0, 10.0, 10.0), 1.0, Species::small);

  std::vector<std::unique_ptr<InteractionTerm>> terms;
  terms.push_back(std::make_unique<StokesDrag>());
  terms.push_back(std::make_unique<Lubrication>(LubricationParams{delta, 0.5}));
  terms.push_back(std::make_unique<ConstantSqueeze>(force));
  SuspensionDynamics system(start, RateControl{0.0}, std::move(terms), NeighbourSettings{0.5});

  IntegratorSettings settings;
  settings.rtol = 1e-11;
  settings.atol = 1e-14;
  CvodeIntegrator integrator(system, settings, 0.0, system.initial_state());

  std::printf("%12s %14s %14s %10s\n", "t", "gap", "closed form", "rel. error");
  double worst = 0.0;
  for (const double exact : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
    const double t = -((exact - h0) + 0.5 * std::log((exact + delta) / (h0 + delta))) / (2 * force);
    integrator.advance_to(t);
    const auto y = integrator.state();
    const double gap = (Vec3(y[3], y[4], y[5]) - Vec3(y[0], y[1], y[2])).norm() - 2.0;
    const double error = std::abs(gap / exact - 1.0);
    worst = std::max(worst, error);
    std::printf("%12.6f %14.6e %14.6e %10.1e\n", t, gap, exact, error);
  }
  // The physics tests hold the same run to 1e-4 (tests/physics/squeeze_flow_test.cpp).
  return worst < 1e-4 ? 0 : 1;
}
