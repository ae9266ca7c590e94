// The assembled force balance (M3) with lubrication: R_FU symmetric positive definite on dense
// random configurations, the three linear solvers agree, and stress control (M8) is exact.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "support/resistance_fixture.hpp"
#include "thicken/core/units.hpp"
#include "thicken/dynamics/block_ldlt.hpp"
#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/resistance_matrix.hpp"
#include "thicken/dynamics/resistance_solver.hpp"
#include "thicken/dynamics/suspension_dynamics.hpp"
#include "thicken/integrate/cvode_integrator.hpp"
#include "thicken/scene/initial_configuration.hpp"
#include "thicken/terms/lubrication.hpp"
#include "thicken/terms/stokes_drag.hpp"

namespace thicken {
namespace {

TEST(ForceBalance, ResistanceIsSymmetricPositiveDefiniteOnDenseConfigurations) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Configuration c = dense_configuration(150, 0.5, seed);
    const ResistanceMatrix m = assemble(c, 0.37 * static_cast<double>(seed));
    ASSERT_GT(m.off_diagonal().size(), 40u);  // dense: many lubricated pairs
    const Eigen::MatrixXd d = dense(m);
    EXPECT_LT((d - d.transpose()).norm(), 1e-12 * d.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // The sparse lower triangle is the same matrix.
    Eigen::SparseMatrix<double> lower;
    m.lower_triangle(lower);
    const Eigen::MatrixXd from_sparse = Eigen::MatrixXd(
        lower.selfadjointView<Eigen::Lower>() * Eigen::MatrixXd::Identity(d.rows(), d.cols()));
    EXPECT_LT((from_sparse - d).norm(), 1e-12 * d.norm());
  }
}

// The lagged factor of a dense pair graph drops the weakly coupled pairs
// (ForceBalanceSettings::factor_drop_coupling): what is left keeps R's diagonal and every strong
// block, is still positive definite, and as CG's preconditioner still reaches the tolerance.
TEST(ForceBalance, TheLaggedFactorDropsWeakCouplingsWhereTheExactOneWouldFillMost) {
  const Configuration c = dense_configuration(150, 0.5, 5);
  const ResistanceMatrix m = assemble(c, 0.2);
  const double threshold = ForceBalanceSettings{}.factor_drop_coupling;
  ResistanceMatrix sparse;
  sparse.sparsified(m, threshold);
  ASSERT_EQ(sparse.particles(), m.particles());
  for (std::size_t p = 0; p < m.particles(); ++p) EXPECT_EQ(sparse.diagonal()[p], m.diagonal()[p]);
  auto coupling = [&](const ResistanceMatrix::OffDiagonal& b) {
    return b.block.cwiseAbs().maxCoeff() / std::sqrt(m.diagonal()[b.i].cwiseAbs().maxCoeff() *
                                                     m.diagonal()[b.j].cwiseAbs().maxCoeff());
  };
  std::size_t strong = 0;
  for (const auto& b : m.off_diagonal()) strong += coupling(b) >= threshold ? 1 : 0;
  EXPECT_EQ(sparse.off_diagonal().size(), strong);
  for (const auto& b : sparse.off_diagonal()) EXPECT_GE(coupling(b), threshold);
  EXPECT_LT(strong, m.off_diagonal().size());  // some are dropped
  EXPECT_GT(strong, 0u);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(dense(sparse));
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);

  // This graph's exact factor fills more than kSparseFactorFill times: the solver drops.
  ASSERT_GT(static_cast<double>(BlockLdlt::exact_factor_blocks(m)),
            kSparseFactorFill * static_cast<double>(m.off_diagonal().size()));
  const Eigen::MatrixXd d = dense(m);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(d.rows());
  const Eigen::VectorXd reference = d.llt().solve(b);
  std::size_t factor_non_zeros[2] = {0, 0};
  for (int dropping = 0; dropping < 2; ++dropping) {
    ForceBalanceSettings s;
    s.cg_tolerance = 1e-12;
    if (dropping == 0) s.factor_drop_coupling = 0.0;
    auto solver = make_resistance_solver(s);
    solver->factorize(m);
    Eigen::VectorXd x;
    solver->solve(b, x);
    EXPECT_LT((x - reference).norm(), 1e-9 * reference.norm()) << dropping;
    factor_non_zeros[dropping] = solver->statistics().factor_non_zeros;
  }
  EXPECT_LT(factor_non_zeros[1], factor_non_zeros[0]);
}

TEST(ForceBalance, LinearSolversAgreeWithADenseSolve) {
  const Configuration c = dense_configuration(150, 0.5, 5);
  const ResistanceMatrix m = assemble(c, 0.2);
  const Eigen::MatrixXd d = dense(m);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(d.rows());
  const Eigen::VectorXd reference = d.llt().solve(b);
  for (LinearSolverKind kind : {LinearSolverKind::ldlt, LinearSolverKind::cg}) {
    ForceBalanceSettings s;
    s.solver = kind;
    s.cg_tolerance = 1e-12;
    auto solver = make_resistance_solver(s);
    solver->factorize(m);
    Eigen::VectorXd x;
    solver->solve(b, x);
    EXPECT_LT((x - reference).norm(), 1e-9 * reference.norm()) << linear_solver_name(kind);
    // A second solve (warm-started for cg) gives the same answer.
    solver->solve(b, x);
    EXPECT_LT((x - reference).norm(), 1e-9 * reference.norm()) << linear_solver_name(kind);
  }
}

TEST(ForceBalance, ProbeSolvesMeetTheirLooserToleranceAndLeaveTheMainSolvesAlone) {
  const Configuration c = dense_configuration(150, 0.5, 5);
  Configuration moved = c;
  for (auto& r : moved.particles.position) r += 2e-3 * Vec3::Random();
  const ResistanceMatrix older = assemble(c, 0.2), m = assemble(moved, 0.2);
  const Eigen::MatrixXd d = dense(m);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(d.rows());
  ForceBalanceSettings s;
  s.solver = LinearSolverKind::cg;
  s.cg_probe_tolerance = 1e-4;
  s.factor_drop_coupling = 0.0;
  auto with_probes = make_resistance_solver(s);
  auto without = make_resistance_solver(s);
  Eigen::VectorXd x, y, probe;
  // The factor of an older matrix, so that CG iterates: with a fresh, exact factor one
  // iteration would meet any tolerance.
  for (auto* solver : {with_probes.get(), without.get()}) {
    solver->factorize(older);
    solver->solve(b, x);
    solver->factorize(m);  // the older factor is kept
  }
  with_probes->solve(b, x);
  without->solve(b, y);
  // A probe of a nearby right-hand side: to its tolerance, from the main solution.
  const Eigen::VectorXd near = b + 1e-3 * Eigen::VectorXd::Random(d.rows());
  const long before = with_probes->statistics().cg_iterations;
  with_probes->solve_probe(near, probe);
  EXPECT_LE((d * probe - near).norm(), 1e-4 * near.norm());
  EXPECT_GT((d * probe - near).norm(), 1e-9 * near.norm())
      << "a probe solved to the main tolerance";
  EXPECT_LT(with_probes->statistics().cg_iterations - before, 40);
  // The next main solves are bit for bit those of a solver that saw no probe.
  const Eigen::VectorXd next = b + 1e-2 * Eigen::VectorXd::Ones(d.rows());
  with_probes->solve(next, x);
  without->solve(next, y);
  EXPECT_EQ(x, y);
}

// The lagged factor is applied in single precision where cg_tolerance leaves room for its rounding
// (the scenes' 0.01 rtol), in double below kSingleFactorTolerance; either way CG reaches its
// tolerance. A probe's change is one application of the same (older) factor at both tolerances,
// so the two differ by the single factor's rounding alone.
TEST(ForceBalance, TheLaggedFactorIsAppliedInSinglePrecisionWhereTheToleranceAllows) {
  const Configuration c = dense_configuration(150, 0.5, 5);
  Configuration moved = c;
  for (auto& r : moved.particles.position) r += 2e-4 * Vec3::Random();
  const ResistanceMatrix older = assemble(c, 0.2), current = assemble(moved, 0.2);
  const Eigen::MatrixXd d_current = dense(current);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(d_current.rows());
  const Eigen::VectorXd change = 1e-3 * Eigen::VectorXd::Random(d_current.rows());
  struct Result {
    Eigen::VectorXd x, probe;
    long iterations;
  };
  auto run = [&](double tolerance) {
    ForceBalanceSettings s;
    s.cg_tolerance = s.cg_probe_tolerance = tolerance;
    s.factor_drop_coupling = 0.0;
    auto solver = make_resistance_solver(s);
    Result r;
    solver->factorize(older);
    solver->solve(b, r.x);
    solver->factorize(current);  // the older factor is kept
    solver->solve(b, r.x);
    EXPECT_LE((d_current * r.x - b).norm(), tolerance * b.norm());
    solver->solve_probe_change(change, r.probe, 2, b.norm());
    r.iterations = solver->statistics().cg_iterations;
    return r;
  };
  ASSERT_GE(1e-5, kSingleFactorTolerance);
  ASSERT_LT(1e-8, kSingleFactorTolerance);
  const Result single = run(1e-5);
  const Result exact = run(1e-8);
  const double rounding = (single.probe - exact.probe).norm() / exact.probe.norm();
  EXPECT_LT(rounding, 1e-5);
  EXPECT_GT(rounding, 1e-10) << "the probe was not solved in single precision";
  // The same at a tolerance just below the threshold: double, to round-off.
  const Result just_below = run(0.9 * kSingleFactorTolerance);
  EXPECT_EQ(just_below.probe, exact.probe);
}

// A frozen probe's change of forcing (ProbeSolve): with lagged_factor, one application of the
// lagged LDL^T, so the answer is that of the factor's own (older) matrix and costs no CG
// iteration; with cg, CG to cg_probe_tolerance on the current matrix.
TEST(ForceBalance, ProbeChangesAreOneApplicationOfTheLaggedFactor) {
  const Configuration c = dense_configuration(150, 0.5, 5);
  Configuration moved = c;
  for (auto& r : moved.particles.position) r += 2e-3 * Vec3::Random();
  const ResistanceMatrix older = assemble(c, 0.2), current = assemble(moved, 0.2);
  const Eigen::MatrixXd d_older = dense(older), d_current = dense(current);
  ASSERT_GT((d_current - d_older).norm(), 1e-6 * d_older.norm());
  const Eigen::VectorXd b = Eigen::VectorXd::Random(d_older.rows());
  const Eigen::VectorXd change = 1e-3 * Eigen::VectorXd::Random(d_older.rows());
  for (ProbeSolve kind : {ProbeSolve::lagged_factor, ProbeSolve::cg}) {
    ForceBalanceSettings s;
    s.cg_tolerance = s.cg_probe_tolerance = 1e-10;
    s.probe_solve = kind;
    s.factor_drop_coupling = 0.0;  // one application of the exact factor
    auto solver = make_resistance_solver(s);
    Eigen::VectorXd x, probe;
    solver->factorize(older);  // the factor
    solver->solve(b, x);
    solver->factorize(current);  // kept: it is fresh, so CG on current uses older's factor
    solver->solve(b, x);
    EXPECT_LE((d_current * x - b).norm(), 1e-10 * b.norm());
    const long before = solver->statistics().cg_iterations;
    solver->solve_probe_change(change, probe, 2, b.norm());
    const long iterations = solver->statistics().cg_iterations - before;
    if (kind == ProbeSolve::lagged_factor) {
      EXPECT_EQ(iterations, 0);
      const Eigen::VectorXd exact_older = d_older.llt().solve(change);
      EXPECT_LT((probe - exact_older).norm(), 1e-10 * exact_older.norm());
      EXPECT_GT((d_current * probe - change).norm(), 1e-6 * change.norm())
          << "the probe was solved with the current matrix";
    } else {
      EXPECT_GT(iterations, 0);
      EXPECT_LE((d_current * probe - change).norm(), 1e-10 * b.norm());
    }
  }
}

Scene lubricated_scene(const Control& control) {
  Scene scene;
  scene.control = control;
  scene.terms = {StokesDragParams{}, ContactSpringParams{1e4}, LubricationParams{}};
  return scene;
}

TEST(ForceBalance, StressControlHitsTheTargetAndRateControlAtThatRateAgrees) {
  const Configuration c = dense_configuration(120, 0.5, 7);
  const double target = 2.5;  // sigma_xz / sigma0
  // The exact lagged factor, so that a fresh solver's first solve is exact to round-off.
  ForceBalanceSettings exact;
  exact.factor_drop_coupling = 0.0;
  SuspensionDynamics stress(c, lubricated_scene(StressControl{target}), NeighbourSettings{0.5},
                            exact);
  IntegratorSettings settings;
  settings.rtol = 1e-6;
  CvodeIntegrator integrator(stress, settings, 0.0, stress.initial_state());
  for (double t : {0.0, 0.05, 0.1}) {
    integrator.advance_to(t);
    const auto y = integrator.state();
    const Observation o = stress.observe(t, y);
    EXPECT_NEAR(o.total_stress(0, 2), target, 1e-10 * target) << "t = " << t;
    ASSERT_GT(o.shear_rate, 0.0);
    // The same configuration under rate control at the rate stress control chose.
    Configuration same = stress.configuration(t, y);
    SuspensionDynamics rate(same, lubricated_scene(RateControl{o.shear_rate}),
                            NeighbourSettings{0.5}, exact);
    const Observation r = rate.observe(t, rate.initial_state());
    EXPECT_NEAR(r.total_stress(0, 2), target, 1e-8 * target);
    for (std::size_t k = 0; k < o.stress_parts.size(); ++k)
      EXPECT_NEAR(r.stress_parts[k].stress(0, 2), o.stress_parts[k].stress(0, 2), 1e-8 * target)
          << o.stress_parts[k].name;
    // The strain advances at the chosen rate, to ten times the solves' tolerance of 1e-8: the
    // two evaluations start from different warm starts and rate guesses.
    std::vector<double> ydot(stress.dimension());
    stress.rhs(t, y, ydot);
    EXPECT_NEAR(ydot[stress.strain_index()], o.shear_rate, 1e-7 * o.shear_rate);
  }
}

// Jacobian probes with the resistance frozen (ForceBalanceSettings::freeze_probe_resistance).
// J v from a difference quotient lacks R^-1 (dR/dy v) U, the derivative of the resistance along
// v times the velocities, so it matches the full right-hand side's J v where contact forces of
// order F* dominate and drifts from it as forces and velocities grow (both checked); at the base
// state a probe returns the base's rates; and a probe at any other time than the last main
// evaluation's is a full evaluation.
double frozen_jv_deviation(double overlap_scale, const Control& control, bool check_base) {
  Configuration c = dense_configuration(120, 0.5, 12);
  for (auto& r : c.particles.radius) r *= overlap_scale;
  double deviation = 0.0;
  {
    Scene scene = lubricated_scene(control);
    // Solves far below the difference quotient's resolution: sigma |J v| against tol |U|.
    ForceBalanceSettings frozen_settings;
    frozen_settings.cg_tolerance = frozen_settings.cg_probe_tolerance = 1e-14;
    frozen_settings.factor_drop_coupling = 0.0;  // an exact factor: probes exact at zero change
    ForceBalanceSettings full_settings = frozen_settings;
    full_settings.freeze_probe_resistance = false;
    SuspensionDynamics frozen(c, scene, NeighbourSettings{0.5}, frozen_settings);
    SuspensionDynamics full(c, scene, NeighbourSettings{0.5}, full_settings);
    EXPECT_GT(frozen.observe(0.0, frozen.initial_state()).contacts, 20u);
    const std::vector<double> y = frozen.initial_state();
    const std::size_t n = y.size();
    std::vector<double> f0(n), f0_full(n), fp(n), fp_full(n);
    frozen.rhs(0.0, y, f0);
    full.rhs(0.0, y, f0_full);
    std::vector<double> yp = y;
    Eigen::VectorXd v = Eigen::VectorXd::Random(static_cast<Eigen::Index>(n));
    v[static_cast<Eigen::Index>(frozen.strain_index())] = 0.0;
    const double sigma = 1e-6;
    for (std::size_t k = 0; k < n; ++k) yp[k] += sigma * v[static_cast<Eigen::Index>(k)];
    frozen.jacobian_rhs(0.0, yp, fp);
    full.jacobian_rhs(0.0, yp, fp_full);
    double diff = 0.0, norm = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double jv = (fp[k] - f0[k]) / sigma, jv_full = (fp_full[k] - f0_full[k]) / sigma;
      diff += (jv - jv_full) * (jv - jv_full);
      norm += jv_full * jv_full;
    }
    EXPECT_GT(norm, 0.0);
    deviation = std::sqrt(diff / norm);
    if (!check_base) return deviation;
    // At the base itself: the base's rates.
    frozen.jacobian_rhs(0.0, y, fp);
    for (std::size_t k = 0; k < n; ++k) EXPECT_NEAR(fp[k], f0[k], 1e-9 * (1.0 + std::abs(f0[k])));
    // Another time: no base, so a full evaluation, as the full dynamics gives.
    frozen.jacobian_rhs(0.5, yp, fp);
    full.rhs(0.5, yp, fp_full);
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_NEAR(fp[k], fp_full[k], 1e-6 * (1.0 + std::abs(fp_full[k])));
  }
  return deviation;
}

// With friction a frozen probe sums the contact forces over the spring slots, not the
// neighbour list: at the base state it must find every contact the main evaluation found, and so
// return the base's rates.
TEST(ForceBalance, FrozenProbesWithFrictionFindEveryContactOverTheSlots) {
  Configuration c = dense_configuration(120, 0.5, 12);
  for (auto& r : c.particles.radius) r *= 1.0002;
  Scene scene = lubricated_scene(StressControl{0.5});
  FrictionParams friction;
  friction.mu = 1.0;
  friction.critical_load = 0.01;  // low: many contacts frictional
  scene.terms.push_back(friction);
  SuspensionDynamics dynamics(c, scene, NeighbourSettings{0.5});
  ASSERT_TRUE(dynamics.has_friction());
  const std::vector<double> y = dynamics.initial_state();
  EXPECT_GT(dynamics.observe(0.0, y).contacts, 20u);
  std::vector<double> f0(y.size()), fp(y.size());
  dynamics.rhs(0.0, y, f0);
  dynamics.jacobian_rhs(0.0, y, fp);
  // To round-off: the probe composes its velocity from the base's and a solve for a zero change.
  for (std::size_t k = 0; k < y.size(); ++k)
    ASSERT_NEAR(fp[k], f0[k], 1e-10 * (1.0 + std::abs(f0[k]))) << "component " << k;
}

TEST(ForceBalance, FrozenProbesLineariseAroundTheLastMainEvaluation) {
  const Control stress = StressControl{0.5};
  // Overlaps up to 4e-4 a (contact forces up to a few F*), as in the paper's scenes.
  const double small = frozen_jv_deviation(1.0002, stress, true);
  EXPECT_LT(small, 0.1);
  EXPECT_GT(small, 1e-6) << "the probe was not frozen";
  // Larger forces, larger velocities: the missing term grows.
  const double larger = frozen_jv_deviation(1.001, stress, false);
  const double largest = frozen_jv_deviation(1.005, stress, false);
  EXPECT_LT(small, larger);
  EXPECT_LT(larger, largest);
  frozen_jv_deviation(1.0002, RateControl{0.3}, true);  // the base and fallback checks
}

// What matters to CVODE: with frozen probes Newton converges to the same solution (as close to
// a tight reference as with full probes) at about the same cost.
TEST(ForceBalance, FrozenProbesGiveCvodeTheSameSolutionAtTheSameCost) {
  Configuration c = dense_configuration(120, 0.5, 13);
  for (auto& r : c.particles.radius) r *= 1.0002;
  auto integrate = [&](bool frozen, double rtol, long& rhs) {
    ForceBalanceSettings fb;
    fb.freeze_probe_resistance = frozen;
    SuspensionDynamics system(c, lubricated_scene(StressControl{1.0}), NeighbourSettings{0.5}, fb);
    IntegratorSettings settings;
    settings.rtol = rtol;
    CvodeIntegrator integrator(system, settings, 0.0, system.initial_state());
    integrator.advance_to(2.0);
    rhs = integrator.statistics().rhs_evals;
    const auto y = integrator.state();
    return std::vector<double>(y.begin(), y.end());
  };
  long rhs_reference = 0, rhs_full = 0, rhs_frozen = 0;
  const auto reference = integrate(false, 1e-9, rhs_reference);
  const auto full = integrate(false, 1e-6, rhs_full);
  const auto frozen = integrate(true, 1e-6, rhs_frozen);
  auto distance = [&](const std::vector<double>& y) {
    double worst = 0.0;
    for (std::size_t k = 0; k < y.size(); ++k)
      worst = std::max(worst, std::abs(y[k] - reference[k]));
    return worst;
  };
  EXPECT_LT(distance(frozen), 3.0 * distance(full) + 1e-7)
      << "full " << distance(full) << ", frozen " << distance(frozen);
  EXPECT_LT(static_cast<double>(rhs_frozen), 1.3 * static_cast<double>(rhs_full));
  EXPECT_GT(static_cast<double>(rhs_frozen), 0.7 * static_cast<double>(rhs_full));
}

// The same with the probes' changes solved by the lagged factor alone: CVODE reaches the same
// solution at about the same count of right-hand sides, with fewer CG iterations.
TEST(ForceBalance, LaggedFactorProbesGiveCvodeTheSameSolutionWithFewerCgIterations) {
  Configuration c = dense_configuration(120, 0.5, 13);
  for (auto& r : c.particles.radius) r *= 1.0002;
  struct Run {
    std::vector<double> y;
    long rhs = 0, cg_iterations = 0;
  };
  auto integrate = [&](ProbeSolve probes, double rtol) {
    ForceBalanceSettings fb;
    fb.probe_solve = probes;
    fb.cg_tolerance = fb.cg_probe_tolerance = 0.01 * rtol;  // the scene files' default
    SuspensionDynamics system(c, lubricated_scene(StressControl{1.0}), NeighbourSettings{0.5}, fb);
    IntegratorSettings settings;
    settings.rtol = rtol;
    CvodeIntegrator integrator(system, settings, 0.0, system.initial_state());
    integrator.advance_to(2.0);
    const auto y = integrator.state();
    return Run{std::vector<double>(y.begin(), y.end()), integrator.statistics().rhs_evals,
               system.solver_statistics()->cg_iterations};
  };
  const Run reference = integrate(ProbeSolve::cg, 1e-9);
  const Run cg = integrate(ProbeSolve::cg, 1e-5);
  const Run factor = integrate(ProbeSolve::lagged_factor, 1e-5);
  auto distance = [&](const Run& r) {
    double worst = 0.0;
    for (std::size_t k = 0; k < r.y.size(); ++k)
      worst = std::max(worst, std::abs(r.y[k] - reference.y[k]));
    return worst;
  };
  EXPECT_LT(distance(factor), 3.0 * distance(cg) + 1e-7)
      << "cg " << distance(cg) << ", lagged_factor " << distance(factor);
  EXPECT_LT(static_cast<double>(factor.rhs), 1.3 * static_cast<double>(cg.rhs));
  EXPECT_GT(static_cast<double>(factor.rhs), 0.7 * static_cast<double>(cg.rhs));
  EXPECT_LT(factor.cg_iterations, cg.cg_iterations);
}

TEST(ForceBalance, StressControlWithDragOnly) {
  const Configuration c = dense_configuration(120, 0.5, 8);
  Scene scene;
  scene.control = StressControl{0.7};
  scene.terms = {StokesDragParams{}, ContactSpringParams{1e3}};
  SuspensionDynamics system(c, scene, NeighbourSettings{0.5});
  EXPECT_FALSE(system.has_resistance_terms());
  const Observation o = system.observe(0.0, system.initial_state());
  EXPECT_NEAR(o.total_stress(0, 2), 0.7, 1e-12);
}

TEST(ForceBalance, StressPartsAddUpWithLubrication) {
  const Configuration c = dense_configuration(120, 0.5, 9);
  SuspensionDynamics system(c, lubricated_scene(RateControl{0.3}), NeighbourSettings{0.5});
  const Observation o = system.observe(0.0, system.initial_state());
  ASSERT_EQ(o.stress_parts.size(), 3u);
  EXPECT_EQ(o.stress_parts[2].name, "hydrodynamic");
  Mat3 sum = Mat3::Zero();
  for (const auto& p : o.stress_parts) sum += p.stress;
  EXPECT_LT((sum - o.total_stress).norm(), 1e-12 * o.total_stress.norm());
  // Lubrication dissipates: the hydrodynamic part raises the shear stress above the solvent's.
  EXPECT_GT(o.stress_parts[2].stress(0, 2), 0.0);
}

// Two spheres stacked along the gradient direction z, sheared: the system's velocities equal an
// independent dense solve of (drag + pair blocks) dU = gamma_dot R_FE : E_hat.
TEST(ForceBalance, TwoSpheresShearedAlongTheGradientMatchADenseSolve) {
  for (double aj : {1.0, 4.0}) {
    const double L = 30.0, gap = 0.02, rate = 0.8;
    Configuration c{Particles{}, LeesEdwardsBox(L), 0.0, 0.0};
    c.particles.add(Vec3(10.0, 10.0, 10.0), 1.0, Species::small);
    c.particles.add(Vec3(10.0, 10.0, 10.0 + 1.0 + aj + gap), aj,
                    aj > 1 ? Species::large : Species::small);
    Scene scene;
    scene.control = RateControl{rate};
    scene.terms = {StokesDragParams{}, LubricationParams{}};
    SuspensionDynamics system(c, scene, NeighbourSettings{0.5});
    std::vector<double> ydot(system.dimension());
    const auto y = system.initial_state();
    system.rhs(0.0, y, ydot);

    const auto co = lubrication_coefficients(1.0, aj, 2.0 * gap / (1.0 + aj), 1e-3);
    const Vec3 n(0, 0, 1);
    const PairResistance pr = pair_resistance(co, n);
    Eigen::Matrix<double, 12, 12> r = Eigen::Matrix<double, 12, 12>::Zero();
    r.topLeftCorner<6, 6>() = pr.ii;
    r.topRightCorner<6, 6>() = pr.ij;
    r.bottomLeftCorner<6, 6>() = pr.ij.transpose();
    r.bottomRightCorner<6, 6>() = pr.jj;
    const double a[2] = {1.0, aj};
    for (int k = 0; k < 2; ++k) {
      for (int d = 0; d < 3; ++d) r(6 * k + d, 6 * k + d) += a[k];
      for (int d = 3; d < 6; ++d) r(6 * k + d, 6 * k + d) += 4.0 / 3.0 * a[k] * a[k] * a[k];
    }
    const StrainCoupling sc = strain_coupling(co, n, rate * unit_shear_strain());
    Eigen::Matrix<double, 12, 1> f;
    f << sc.on_i, sc.on_j;
    const Eigen::Matrix<double, 12, 1> du = r.ldlt().solve(f);
    for (int k = 0; k < 2; ++k) {
      const Vec3 affine = system.box().affine_velocity(c.particles.position[k], rate);
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(ydot[3 * k + d], affine[d] + du[6 * k + d], 1e-12) << aj << ' ' << k << d;
    }
    // Lubrication drags the spheres along each other: the relative x velocity is below affine.
    const double relative = ydot[3] - ydot[0];
    EXPECT_LT(relative, rate * (1.0 + aj + gap));
    EXPECT_GT(relative, 0.0);
  }
}

}  // namespace
}  // namespace thicken
