// Known answers for the critical-load friction model (M5, M6) and its events.
#include <gtest/gtest.h>

#include <cmath>

#include "support/constant_squeeze.hpp"
#include "thicken/core/units.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/cvode_integrator.hpp"
#include "thicken/rheology/contact_statistics.hpp"
#include "thicken/terms/contact_spring.hpp"
#include "thicken/terms/stokes_drag.hpp"

namespace thicken {
namespace {

using testing::ConstantSqueeze;

constexpr double kn = 1000.0;

std::vector<std::unique_ptr<InteractionTerm>> squeeze_terms(double force) {
  std::vector<std::unique_ptr<InteractionTerm>> terms;
  terms.push_back(std::make_unique<StokesDrag>());
  terms.push_back(std::make_unique<ContactSpring>(ContactSpringParams{kn}));
  terms.push_back(std::make_unique<ConstantSqueeze>(force, 0.5));
  return terms;
}

// Two unit spheres along x in the mid-plane, overlap delta0, at rest in the flow (gamma_dot = 0).
Configuration pair_along_x(double delta0) {
  Configuration c{Particles{}, LeesEdwardsBox(20.0), 0.0, 0.0};
  c.particles.add(Vec3(8.0, 10.0, 10.0), 1.0, Species::small);
  c.particles.add(Vec3(10.0 - delta0, 10.0, 10.0), 1.0, Species::small);
  return c;
}

IntegratorSettings tight() {
  IntegratorSettings s;
  s.rtol = 1e-10;
  s.atol = 1e-15;
  return s;
}

// Pressed by a constant force F0 with drag only, the overlap obeys d delta/dt = 2 (F0 - k_n delta),
// so F_n(t) = F0 + (F_n(0) - F0) exp(-2 k_n t) and F_n crosses F* = 1 at a known time.
struct SwitchOn {
  double step_start = -1.0;  // of the step that ended at the switch
  double time = -1.0;        // of the switch
  double crossing = 0.0;     // predicted
  double tolerance = 0.0;    // of a located crossing
};

SwitchOn switch_on_under_load(RestartPolicy restart) {
  const double f0 = 3.0;
  SuspensionDynamics system(pair_along_x(0.0), RateControl{0.0}, squeeze_terms(f0),
                            NeighbourSettings{0.5}, {}, {FrictionParams{}});
  EXPECT_TRUE(system.has_friction());
  IntegratorSettings settings = tight();
  settings.restart = restart;
  CvodeIntegrator integrator(system, settings, 0.0, system.initial_state());
  SwitchOn out;
  out.crossing = -std::log(1.0 - 1.0 / f0) / (2.0 * kn);
  // To within what the positions' accuracy (rtol a) allows in F_n = k_n overlap:
  // dt = k_n rtol / (dF_n/dt), dF_n/dt = 2 k_n (F0 - F*).
  out.tolerance = 10.0 * kn * settings.rtol / (2.0 * kn * (f0 - 1.0));
  while (integrator.time() < 10.0 * out.crossing) {
    const double start = integrator.time();
    const auto r = integrator.step(10.0 * out.crossing);
    if (r == CvodeIntegrator::StepResult::root && out.time < 0) {
      out.time = integrator.time();
      out.step_start = start;
    }
    integrator.handle_roots();
    if (r == CvodeIntegrator::StepResult::reached) break;
  }
  EXPECT_EQ(system.events().friction_on, 1);
  EXPECT_EQ(system.events().friction_off, 0);
  const Observation o = system.observe(integrator.time(), integrator.state());
  EXPECT_EQ(o.frictional_by_type[2], 1u);
  EXPECT_EQ(contact_fractions(o).f, 1.0);
  return out;
}

// Switch-on makes only the spring's rate jump. Where CVODE restarts at it (on_jumps), the switch
// is located at the crossing; where it does not (the default), CVODE's step goes on to its end
// with the old rate whatever time the switch is given, so the switch is made at the end of the
// step that crosses, unlocated.
TEST(CriticalLoad, FrictionSwitchesOnWhenTheLoadCrossesFStarAtThePredictedTime) {
  const SwitchOn located = switch_on_under_load(RestartPolicy::on_jumps);
  EXPECT_NEAR(located.time, located.crossing, located.tolerance);

  const SwitchOn step_end = switch_on_under_load(RestartPolicy::on_state_jumps);
  EXPECT_LT(step_end.step_start, step_end.crossing + step_end.tolerance);
  EXPECT_GT(step_end.time, step_end.crossing - step_end.tolerance);
  // It is a step's end, not the crossing: CVODE did not locate it.
  EXPECT_GT(step_end.time - step_end.crossing, 100.0 * step_end.tolerance);
}

// Start at F_n = 2 F* (frictional from the start, with a stretched spring) and relax towards
// F0 = 0.5 F*: F_n falls through F* (1 - hysteresis) at a known time.
struct SwitchOff {
  SwitchOn timing;
  long restarts = 0;
  Vec3 tangential_force_before = Vec3::Zero();  // of the contact record just before the switch
  Vec3 tangential_force_after = Vec3::Ones();   // at the end of the run
  FrictionState state_after = FrictionState::sticking;
  double spring_change = -1.0;  // largest |coordinate at the end - at the switch|
};

SwitchOff switch_off_under_load(RestartPolicy restart) {
  const double f0 = 0.5, fn0 = 2.0;
  // Under mu F_n the spring sticks all the way down to the switch (under the default
  // mu (F_n - F*) it would slide to zero length first, and the first root would be the slip).
  FrictionParams friction;
  friction.bound = CoulombBound::normal_load;
  SuspensionDynamics system(pair_along_x(fn0 / kn), RateControl{0.0}, squeeze_terms(f0),
                            NeighbourSettings{0.5}, {}, {friction});
  // Springs held to their Coulomb length (not the default 10 times it), like the positions: the
  // crossing time is checked to 10 rtol.
  system.set_spring_scale(1.0);
  std::vector<double> y = system.initial_state();
  EXPECT_EQ(system.root_count(), 2u);
  // A tangential stretch (along y, within the Coulomb limit), whose force the switch must drop.
  const std::size_t spring = system.dimension() - 3;
  y[spring + 1] = 1e-4;
  IntegratorSettings settings = tight();
  settings.restart = restart;
  CvodeIntegrator integrator(system, settings, 0.0, y);
  const double hysteresis = FrictionParams{}.hysteresis;
  SwitchOff out;
  out.timing.crossing = std::log((fn0 - f0) / (1.0 - hysteresis - f0)) / (2.0 * kn);
  out.timing.tolerance = 10.0 * kn * settings.rtol / (2.0 * kn * (1.0 - f0));
  const double t_end = 3.0 * out.timing.crossing;
  std::vector<double> at_switch;
  while (integrator.time() < t_end) {
    const double start = integrator.time();
    const auto before = system.contact_records(integrator.state());
    const auto r = integrator.step(t_end);
    if (r == CvodeIntegrator::StepResult::root && out.timing.time < 0) {
      out.timing.time = integrator.time();
      out.timing.step_start = start;
      out.tangential_force_before = before.at(0).tangential_force;
      at_switch.assign(integrator.state().begin(), integrator.state().end());
    }
    integrator.handle_roots();
    if (r == CvodeIntegrator::StepResult::reached) break;
  }
  EXPECT_EQ(system.events().friction_off, 1);
  EXPECT_EQ(system.events().friction_on, 0);
  out.restarts = integrator.statistics().restarts;
  const auto records = system.contact_records(integrator.state());
  EXPECT_EQ(records.size(), 1u);  // still in contact, at F_n = F0
  if (!records.empty()) {
    out.tangential_force_after = records[0].tangential_force;
    out.state_after = records[0].state;
  }
  if (!at_switch.empty()) {
    double change = 0.0;
    for (int c = 0; c < 3; ++c)
      change = std::max(change, std::abs(integrator.state()[spring + c] - at_switch[spring + c]));
    out.spring_change = change;
  }
  return out;
}

// Friction off drops F_t to zero, a jump of the forces only: the spring's coordinates stay (and
// stay frozen), so CVODE restarts only under on_force_jumps (or on_jumps), which locates the switch
// at the crossing; by default it is made at the end of the step that crosses.
TEST(CriticalLoad, FrictionSwitchesOffWhenTheLoadFallsBelowFStarAndTheTangentialForceDrops) {
  const SwitchOff located = switch_off_under_load(RestartPolicy::on_force_jumps);
  EXPECT_NEAR(located.timing.time, located.timing.crossing, located.timing.tolerance);
  EXPECT_EQ(located.restarts, 1);
  // From the restart on, the spring's rate is zero: its coordinates stay where they were, not
  // zeroed. (Without a restart, BDF's history moves them a little for a few steps; no force
  // depends on them until friction on anchors them anew.)
  EXPECT_LT(located.spring_change, 1e-12);

  const SwitchOff step_end = switch_off_under_load(RestartPolicy::on_state_jumps);
  EXPECT_LT(step_end.timing.step_start, step_end.timing.crossing + step_end.timing.tolerance);
  EXPECT_GT(step_end.timing.time, step_end.timing.crossing - step_end.timing.tolerance);
  EXPECT_EQ(step_end.restarts, 0);

  for (const SwitchOff& run : {located, step_end}) {
    // The stretch relaxes under drag from k_t 1e-4 = 0.05 F*, but is far from zero at the switch.
    EXPECT_GT(run.tangential_force_before.y(), 0.01);
    EXPECT_EQ(run.state_after, FrictionState::frictionless);
    EXPECT_EQ(run.tangential_force_after, Vec3::Zero());
  }
}

// The spring of a contact that switches off and on again starts at zero however its coordinates
// moved meanwhile (it is anchored at friction on, not zeroed at off), and checkpoints and relayouts
// carry the spring relative to its anchor.
TEST(CriticalLoad, ASpringSwitchedOffAndOnAgainStartsAtZeroFromWhereItsCoordinatesAre) {
  SuspensionDynamics system(pair_along_x(2.0 / kn), RateControl{0.0}, squeeze_terms(2.0),
                            NeighbourSettings{0.5}, {}, {FrictionParams{}});
  std::vector<double> y = system.initial_state();
  const std::size_t spring = system.dimension() - 3;
  const double kt = 0.5 * kn;
  auto tangential = [&](std::span<const double> state) {
    return system.contact_records(state).at(0).tangential_force;
  };
  y[spring + 1] = 1e-4;
  EXPECT_NEAR(tangential(y).y(), kt * 1e-4, 1e-15);

  const std::vector<int> off{-1, 0}, on{+1, 0};
  EXPECT_EQ(system.on_roots(0.0, y, off), EventJump::force);
  EXPECT_EQ(y[spring + 1], 1e-4);  // the coordinates stay
  EXPECT_EQ(tangential(y), Vec3::Zero());

  y[spring + 1] = 3e-4;  // wherever the coordinates are at the next friction on
  EXPECT_EQ(system.on_roots(0.0, y, on), EventJump::rate);
  EXPECT_EQ(tangential(y), Vec3::Zero());
  y[spring + 1] += 2e-5;
  EXPECT_NEAR(tangential(y).y(), kt * 2e-5, 1e-12);

  const DynamicsSnapshot snap = system.snapshot(y);
  ASSERT_EQ(snap.springs.size(), 3u);
  EXPECT_NEAR(snap.springs[1], 2e-5, 1e-18);
  const std::vector<double> restored = system.restore(snap);
  EXPECT_NEAR(restored[spring + 1], 2e-5, 1e-18);
  EXPECT_NEAR(tangential(restored).y(), kt * 2e-5, 1e-12);

  y = restored;
  y[spring + 1] += 1e-5;
  const std::vector<double> relaid = system.new_layout(y);
  ASSERT_EQ(relaid.size(), y.size());
  EXPECT_NEAR(relaid[spring + 1], 3e-5, 1e-18);
  EXPECT_NEAR(tangential(relaid).y(), kt * 3e-5, 1e-12);
}

// The rates a switch hands to CVODE's history (OdeSystem::switched_rates) are those of the
// right-hand side after the switch: forces are continuous there (F_t starts at zero, or stays at
// the Coulomb limit), so the velocities of the evaluation before it hold. A new spring's mean rate
// over a step of length h is backward Euler's, rate / (1 + h lambda), lambda = 0.3 k_t times the
// pair's Stokes mobility.
TEST(CriticalLoad, TheRatesASwitchGivesTheHistoryAreTheRightHandSidesAfterIt) {
  const std::vector<int> on{+1, 0}, slip{0, +1};
  auto spring_rates = [](SuspensionDynamics& system, std::span<const double> y) {
    std::vector<double> ydot(system.dimension());
    system.rhs(0.0, y, ydot);
    return std::vector<double>(ydot.end() - 3, ydot.end());
  };
  auto rates_of = [](SuspensionDynamics& system, std::span<const double> y, double step) {
    std::vector<std::pair<std::size_t, double>> rates;
    system.switched_rates(y, step, rates);
    return rates;
  };
  // Friction on: two unit spheres side by side in shear flow, whose rotation with the vorticity
  // slides their surfaces past each other at the contact.
  {
    SuspensionDynamics system(pair_along_x(0.5 / kn), RateControl{1.0}, squeeze_terms(0.5),
                              NeighbourSettings{0.5}, {}, {FrictionParams{}});
    const std::vector<double> y0 = system.initial_state();
    std::vector<double> y = y0;
    spring_rates(system, y);  // the main evaluation before the switch
    EXPECT_EQ(system.on_roots(0.0, y, on), EventJump::rate);
    const auto at_once = rates_of(system, y, 0.0);
    const double h = 1e-3;
    const auto over_step = rates_of(system, y, h);
    const std::vector<double> after = spring_rates(system, y);
    ASSERT_EQ(at_once.size(), 3u);
    ASSERT_EQ(over_step.size(), 3u);
    const double lambda = 0.3 * 0.5 * kn * 2.0 / units::translational_drag(1.0);
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_EQ(at_once[c].first, system.dimension() - 3 + c);
      EXPECT_NEAR(at_once[c].second, after[c], 1e-14);
      EXPECT_NEAR(over_step[c].second, after[c] / (1.0 + h * lambda), 1e-14);
    }
    EXPECT_GT(std::abs(after[2]), 0.5);  // u_t = (a_i + a_j) gamma_dot / 2 along z
  }
  // Stick to slide: a spring stretched just beyond the Coulomb limit mu F_n / k_t, along the
  // shear's relative surface velocity (gamma_dot (a_i + a_j) / 2 along z), fast enough to beat
  // the spring's own relaxation: its outward rate is dropped.
  {
    SuspensionDynamics system(pair_along_x(2.0 / kn), RateControl{20.0}, squeeze_terms(2.0),
                              NeighbourSettings{0.5}, {}, {FrictionParams{}});
    std::vector<double> y = system.initial_state();
    y[system.dimension() - 1] = 1.01 * 2.0 / (0.5 * kn);
    const std::vector<double> sticking = spring_rates(system, y);
    EXPECT_EQ(system.on_roots(0.0, y, slip), EventJump::rate);
    const auto rates = rates_of(system, y, 1e-3);
    const std::vector<double> sliding = spring_rates(system, y);
    ASSERT_EQ(rates.size(), 3u);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(rates[c].second, sliding[c], 1e-14);
    EXPECT_GT(sticking[2], 1.0);         // outward
    EXPECT_NEAR(sliding[2], 0.0, 1e-9);  // dropped (F_n, so the limit, nearly steady)
  }
}

TEST(CriticalLoad, ALoadHoveringAtFStarDoesNotChatter) {
  // F0 = F* exactly: F_n approaches F* from below and sits there to within the integration error:
  // it may be seen to reach F* once, never to switch back and forth.
  {
    SuspensionDynamics system(pair_along_x(0.0), RateControl{0.0}, squeeze_terms(1.0),
                              NeighbourSettings{0.5}, {}, {FrictionParams{}});
    CvodeIntegrator integrator(system, tight(), 0.0, system.initial_state());
    integrator.advance_to(0.1);  // 200 relaxation times
    EXPECT_LE(system.events().friction_on, 1);
    EXPECT_EQ(system.events().friction_off, 0);
  }
  // F0 just above F*: exactly one switch on, then F_n sits within 1e-9 F* of F* for good;
  // the hysteresis band (1e-6 F*) keeps it from switching off again.
  {
    SuspensionDynamics system(pair_along_x(0.0), RateControl{0.0}, squeeze_terms(1.0 + 1e-9),
                              NeighbourSettings{0.5}, {}, {FrictionParams{}});
    CvodeIntegrator integrator(system, tight(), 0.0, system.initial_state());
    integrator.advance_to(0.1);
    EXPECT_EQ(system.events().friction_on, 1);
    EXPECT_EQ(system.events().friction_off, 0);
  }
}

// Where friction switches at F*, the error test holds a position to 100 overlaps F*/k_n (0.1 a
// here), so that at the default rtol the normal force it allows is F*/10: below the onset of
// thickening a contact must not cross F* through integration error. Without friction the radius.
TEST(CriticalLoad, ThePositionsAreHeldFinelyEnoughToResolveTheCriticalLoad) {
  auto scales = [](const SuspensionDynamics& system) {
    std::vector<double> scale(system.dimension());
    system.component_scales(scale);
    return scale;
  };
  FrictionParams friction;
  friction.critical_load = 0.5;
  const SuspensionDynamics frictional(pair_along_x(0.0), RateControl{1.0}, squeeze_terms(0.1),
                                      NeighbourSettings{0.5}, {}, {friction});
  const std::vector<double> with = scales(frictional);
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(with[k], 100.0 * 0.5 / kn) << k;
  EXPECT_LE(IntegratorSettings{}.rtol * with[0] * kn, 0.1 * friction.critical_load);
  const SuspensionDynamics frictionless(pair_along_x(0.0), RateControl{1.0}, squeeze_terms(0.1),
                                        NeighbourSettings{0.5}, {}, {});
  const std::vector<double> without = scales(frictionless);
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(without[k], 1.0) << k;
  // A critical load whose overlap is beyond a hundredth of the radius leaves the radius.
  friction.critical_load = 20.0;
  const SuspensionDynamics soft(pair_along_x(0.0), RateControl{1.0}, squeeze_terms(0.1),
                                NeighbourSettings{0.5}, {}, {friction});
  EXPECT_DOUBLE_EQ(scales(soft)[0], 1.0);
}

// A frictional doublet in shear flow: two unit spheres stacked along the gradient direction,
// held together by F0; the flow tries to slide them past each other.
struct DoubletRun {
  long stick_to_slide = 0;
  double largest_ratio = 0.0;   // max over outputs of |F_t| / limit
  double sliding_ratio = 0.0;   // |F_t| / limit at the last sliding output
  double sliding_force = 0.0;   // |F_t| at that output
  double sliding_normal = 0.0;  // F_n there
  bool stuck_below_limit = true;
  double torque_imbalance = 0.0;
};

// F0 = 20 F* keeps F_n well above F* (between about 10 and 30 F*): the excess-load bound's
// Coulomb circle shrinks to a point as F_n falls to F*, which is not what this test is about.
DoubletRun shear_a_doublet(CoulombBound bound) {
  const double f0 = 20.0, rate = 20.0;
  Configuration c{Particles{}, LeesEdwardsBox(20.0), 0.0, 0.0};
  c.particles.add(Vec3(10.0, 10.0, 9.0), 1.0, Species::small);
  c.particles.add(Vec3(10.0, 10.0, 11.0 - f0 / kn), 1.0, Species::small);
  FrictionParams friction;
  friction.mu = 0.1;
  friction.bound = bound;
  SuspensionDynamics system(c, RateControl{rate}, squeeze_terms(f0), NeighbourSettings{0.5}, {},
                            {friction});
  CvodeIntegrator integrator(system, tight(), 0.0, system.initial_state());
  const CriticalLoadFriction law(friction, kn);
  DoubletRun run;
  for (int k = 1; k <= 200; ++k) {
    integrator.advance_to(0.002 * k);
    const auto y = integrator.state();
    const Observation o = system.observe(integrator.time(), y, true);
    if (o.contact_records.size() != 1) continue;
    const ContactRecord& cr = o.contact_records[0];
    if (cr.state == FrictionState::frictionless) continue;
    const double limit = law.coulomb_limit(cr.normal_force);
    const double ft = cr.tangential_force.norm();
    run.largest_ratio = std::max(run.largest_ratio, ft / limit);
    if (cr.state == FrictionState::sticking && !(ft < limit)) run.stuck_below_limit = false;
    if (cr.state == FrictionState::sliding) {
      run.sliding_ratio = ft / limit;
      run.sliding_force = ft;
      run.sliding_normal = cr.normal_force;
    }
    // Internal torques balance: sum of torques plus moments of the pair forces vanishes up to
    // the overlap times |F_t| (the contact point is not unique in an overlap).
    const Vec3 ri(y[0], y[1], y[2]), rj(y[3], y[4], y[5]);
    const Vec3 d = system.box().separation(ri, rj, system.strain(y));
    const Vec3 n = d.normalized();
    const Vec3 torques = 2.0 * n.cross(cr.tangential_force);  // a_i = a_j = 1
    const Vec3 moments = (-d).cross(cr.tangential_force);     // r_i x F_t + r_j x (-F_t)
    run.torque_imbalance =
        std::max(run.torque_imbalance, (torques + moments).norm() / std::max(1e-300, ft * -cr.gap));
  }
  run.stick_to_slide = system.events().stick_to_slide;
  return run;
}

TEST(CriticalLoad, ASheardDoubletSticksThenSlidesAtTheCoulombLimitNeverAbove) {
  const DoubletRun run = shear_a_doublet(CoulombBound::normal_load);
  EXPECT_GE(run.stick_to_slide, 1);
  EXPECT_TRUE(run.stuck_below_limit);
  EXPECT_LE(run.largest_ratio, 1.0 + 1e-12);     // never above the limit at any output
  EXPECT_NEAR(run.sliding_ratio, 1.0, 1e-6);     // on the limit while sliding
  EXPECT_NEAR(run.torque_imbalance, 1.0, 1e-6);  // |imbalance| = overlap |F_t| exactly
}

TEST(CriticalLoad, TheTwoCoulombBoundsGiveDifferentSlidingForces) {
  const DoubletRun paper = shear_a_doublet(CoulombBound::normal_load);
  const DoubletRun lfdem = shear_a_doublet(CoulombBound::excess_load);
  ASSERT_GT(paper.sliding_normal, 1.0);
  ASSERT_GT(lfdem.sliding_normal, 1.0);
  EXPECT_NEAR(paper.sliding_force, 0.1 * paper.sliding_normal, 1e-6 * paper.sliding_force);
  EXPECT_NEAR(lfdem.sliding_force, 0.1 * (lfdem.sliding_normal - 1.0), 1e-6 * lfdem.sliding_force);
  // The friction coefficient a sliding contact shows, |F_t| / F_n: mu under the paper's bound,
  // mu (1 - F*/F_n) under LF-DEM's, a difference of mu F*/F_n that a test can see.
  const double paper_mu = paper.sliding_force / paper.sliding_normal;
  const double lfdem_mu = lfdem.sliding_force / lfdem.sliding_normal;
  EXPECT_NEAR(paper_mu, 0.1, 1e-7);
  EXPECT_GT(paper_mu - lfdem_mu, 0.5 * 0.1 / lfdem.sliding_normal);
}

TEST(CriticalLoad, FrictionFractionsByContactTypeOnAHandMadeConfiguration) {
  // Three separated pairs: 11 (two large, radius 4), 12 and 22, with normal forces 2, 0.5 and
  // 3 F* (k_n = 1000): frictional are 11 and 22. f = 2/3, f_11 = f_22 = 1/3, f_12 = 0.
  Configuration c{Particles{}, LeesEdwardsBox(80.0), 0.0, 0.0};
  auto overlap = [](double f) { return f / kn; };
  c.particles.add(Vec3(10, 10, 10), 4.0, Species::large);
  c.particles.add(Vec3(18.0 - overlap(2.0), 10, 10), 4.0, Species::large);
  c.particles.add(Vec3(40, 40, 40), 4.0, Species::large);
  c.particles.add(Vec3(45.0 - overlap(0.5), 40, 40), 1.0, Species::small);
  c.particles.add(Vec3(60, 60, 60), 1.0, Species::small);
  c.particles.add(Vec3(62.0 - overlap(3.0), 60, 60), 1.0, Species::small);
  Scene scene;
  scene.control = RateControl{1.0};
  scene.terms = {StokesDragParams{}, ContactSpringParams{kn}, FrictionParams{}};
  SuspensionDynamics system(c, scene, NeighbourSettings{0.5});
  const Observation o = system.observe(0.0, system.initial_state());
  EXPECT_EQ(o.contacts, 3u);
  EXPECT_EQ(o.contacts_by_type, (ByType<std::size_t>{1, 1, 1}));
  EXPECT_EQ(o.frictional_by_type, (ByType<std::size_t>{1, 0, 1}));
  const ContactFractions f = contact_fractions(o);
  EXPECT_DOUBLE_EQ(f.f, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(f.f_by_type[0], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(f.f_by_type[1], 0.0);
  EXPECT_DOUBLE_EQ(f.f_by_type[2], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(f.f_by_type[0] + f.f_by_type[1] + f.f_by_type[2], f.f);
}

TEST(CriticalLoad, MuZeroIsTheFrictionlessModelExactly) {
  const Configuration c = pair_along_x(0.003);
  FrictionParams none;
  none.mu = 0.0;
  SuspensionDynamics with(c, RateControl{1.0}, squeeze_terms(2.0), NeighbourSettings{0.5}, {},
                          {none});
  SuspensionDynamics without(c, RateControl{1.0}, squeeze_terms(2.0), NeighbourSettings{0.5});
  EXPECT_FALSE(with.has_friction());
  EXPECT_EQ(with.dimension(), without.dimension());
  EXPECT_EQ(with.root_count(), 0u);
  CvodeIntegrator a(with, tight(), 0.0, with.initial_state());
  CvodeIntegrator b(without, tight(), 0.0, without.initial_state());
  a.advance_to(0.01);
  b.advance_to(0.01);
  for (std::size_t k = 0; k < with.dimension(); ++k) EXPECT_EQ(a.state()[k], b.state()[k]);
  EXPECT_EQ(a.statistics().restarts, 0);
}

}  // namespace
}  // namespace thicken
