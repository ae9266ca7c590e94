// The block LDL^T of R_FU (dynamics/block_ldlt): an exact solve on dense random configurations
// (and one to single precision by apply_single, from the float or the binary16 copy), a clear
// refusal of a matrix that is not positive definite, and, as CG's lagged preconditioner, exact in
// no iterations when fresh, a few when the configuration has drifted, and refactorised once a
// solve needs more than cg_refresh_iterations or its staleness has cost two factorisations.
#include "thicken/dynamics/block_ldlt.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "support/resistance_fixture.hpp"
#include "thicken/core/error.hpp"
#include "thicken/dynamics/resistance_solver.hpp"

namespace thicken {
namespace {

TEST(BlockLdlt, SolvesExactlyOnDenseConfigurationsAndToSinglePrecisionInSingle) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Configuration c = dense_configuration(150, 0.5, seed);
    const ResistanceMatrix m = assemble(c, 0.31 * static_cast<double>(seed));
    const Eigen::MatrixXd d = dense(m);
    BlockLdlt f;
    f.compute(m, ReducedCopy::single);
    // Fill-in: L has more blocks than R's lower triangle, or the factorisation was incomplete.
    EXPECT_GT(f.factor_blocks(), m.off_diagonal().size());
    const Eigen::VectorXd b = Eigen::VectorXd::Random(d.rows());
    Eigen::VectorXd x, x_single;
    f.apply(b, x);
    EXPECT_LT((d * x - b).norm(), 1e-12 * b.norm()) << "seed " << seed;
    // apply_single rounds the factor and the substitutions to float: it agrees with the exact
    // answer to single precision (times the substitutions' growth), and not better.
    f.apply_single(b, x_single);
    const double rounding = (x_single - x).norm() / x.norm();
    EXPECT_LT(rounding, 1e-5) << "seed " << seed;
    EXPECT_GT(rounding, 1e-10) << "seed " << seed << ": not rounded to single";
    EXPECT_LT((d * x_single - b).norm(), 1e-5 * b.norm()) << "seed " << seed;
  }
  // Without a reduced copy there is no float factor to apply.
  const ResistanceMatrix m = assemble(dense_configuration(150, 0.5, 1), 0.31);
  BlockLdlt plain;
  plain.compute(m);
  Eigen::VectorXd z;
  EXPECT_THROW(plain.apply_single(Eigen::VectorXd::Ones(6 * 150), z), Error);
}

// The half copy rounds L to binary16 (D^-1 stays in float): its solves agree with the exact ones
// to binary16's rounding times the substitutions' growth, and are not as good as float's. Where
// the build cannot keep it, compute keeps the float copy.
TEST(BlockLdlt, HalfCopySolvesToBinary16PrecisionWhereAvailableAndFallsBackToFloat) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ResistanceMatrix m = assemble(dense_configuration(150, 0.5, seed), 0.2);
    BlockLdlt f;
    f.compute(m, ReducedCopy::half);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(6 * 150);
    Eigen::VectorXd x, x_half;
    f.apply(b, x);
    f.apply_single(b, x_half);
    const double rounding = (x_half - x).norm() / x.norm();
    if (BlockLdlt::half_copy_available()) {
      EXPECT_EQ(f.reduced_copy(), ReducedCopy::half);
      EXPECT_LT(rounding, 1e-2) << "seed " << seed;
      EXPECT_GT(rounding, 1e-5) << "seed " << seed << ": not rounded to binary16";
    } else {
      EXPECT_EQ(f.reduced_copy(), ReducedCopy::single);
      EXPECT_LT(rounding, 1e-5) << "seed " << seed;
    }
  }
}

// A pivot of 1e-6 beside couplings of 1 makes entries of L of 1e6, beyond binary16's 65504:
// compute keeps the float copy, which solves to float's precision.
TEST(BlockLdlt, KeepsTheFloatCopyWhereLIsBeyondBinary16sRange) {
  ResistanceMatrix m;
  const std::vector<double> drag{1e-6, 1e7, 1e-6};
  m.reset(drag, drag);
  const PairResistance coupling{Mat6::Zero(), Mat6::Identity(), Mat6::Zero()};
  m.add_pair(0, 1, coupling);  // leaves 0 and 2 go first in any minimum-degree order
  m.add_pair(1, 2, coupling);
  BlockLdlt f;
  f.compute(m, ReducedCopy::half);
  EXPECT_EQ(f.reduced_copy(), ReducedCopy::single);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(18);
  Eigen::VectorXd x, x_single;
  f.apply(b, x);
  f.apply_single(b, x_single);
  EXPECT_LT((x_single - x).norm(), 1e-5 * x.norm());
  EXPECT_LT((dense(m) * x - b).norm(), 1e-9 * b.norm());
}

// With fill_drop the factor keeps only the fill that couples its particles by more than that:
// an approximate inverse (a residual of a few tenths) on which conjugate gradient converges in a
// few iterations. Where dropping leaves a pivot that is not positive definite (this
// configuration at 0.1), the exact factor is made instead.
TEST(BlockLdlt, AnIncompleteFactorDropsWeakFillAndFallsBackToTheExactOneWhereItBreaksDown) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ResistanceMatrix m = assemble(dense_configuration(150, 0.5, seed), 0.2);
    const Eigen::MatrixXd d = dense(m);
    BlockLdlt f;
    f.compute(m, ReducedCopy::none, 0.01);
    EXPECT_GT(f.dropped_blocks(), BlockLdlt::exact_factor_blocks(m) / 3) << "seed " << seed;
    EXPECT_EQ(f.factor_blocks() + f.dropped_blocks(), BlockLdlt::exact_factor_blocks(m));
    const Eigen::VectorXd b = Eigen::VectorXd::Random(d.rows());
    Eigen::VectorXd x, z;
    f.apply(b, x);
    const double residual = (d * x - b).norm() / b.norm();
    EXPECT_GT(residual, 1e-3) << "seed " << seed << ": not incomplete";
    EXPECT_LT(residual, 0.5) << "seed " << seed;
    // Preconditioned conjugate gradient to 1e-10.
    x.setZero();
    Eigen::VectorXd r = b, p;
    f.apply(r, z);
    p = z;
    double rz = r.dot(z);
    int it = 0;
    while (r.norm() > 1e-10 * b.norm() && it < 100) {
      const Eigen::VectorXd q = d * p;
      const double alpha = rz / p.dot(q);
      x += alpha * p;
      r -= alpha * q;
      f.apply(r, z);
      const double rz_new = r.dot(z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
      ++it;
    }
    EXPECT_LT(it, 25) << "seed " << seed;
    EXPECT_LT((d * x - b).norm(), 1e-9 * b.norm()) << "seed " << seed;
  }
  const ResistanceMatrix m = assemble(dense_configuration(150, 0.5, 1), 0.2);
  BlockLdlt f;
  f.compute(m, ReducedCopy::none, 0.1);
  EXPECT_EQ(f.dropped_blocks(), 0u);
  EXPECT_EQ(f.factor_blocks(), BlockLdlt::exact_factor_blocks(m));
  const Eigen::VectorXd b = Eigen::VectorXd::Random(6 * 150);
  Eigen::VectorXd x;
  f.apply(b, x);
  EXPECT_LT((dense(m) * x - b).norm(), 1e-12 * b.norm());
}

// The incomplete factor stores only the blocks it keeps, also after an exact factor (its
// fallback) has had room for the whole pattern.
TEST(BlockLdlt, AnIncompleteFactorStoresOnlyTheBlocksItKeeps) {
  const ResistanceMatrix m = assemble(dense_configuration(150, 0.5, 2), 0.2);
  BlockLdlt f;
  f.compute(m, ReducedCopy::none, 0.0);
  ASSERT_EQ(f.stored_blocks(), BlockLdlt::exact_factor_blocks(m));
  f.compute(m, ReducedCopy::none, 0.01);
  ASSERT_LT(2 * f.factor_blocks(), BlockLdlt::exact_factor_blocks(m));
  EXPECT_LE(f.stored_blocks(), 2 * f.factor_blocks());
  BlockLdlt fresh;
  fresh.compute(m, ReducedCopy::none, 0.01);
  EXPECT_LE(fresh.stored_blocks(), 2 * fresh.factor_blocks());
}

TEST(BlockLdlt, RefusesAMatrixThatIsNotPositiveDefinite) {
  ResistanceMatrix broken;
  std::vector<double> t(40, 1.0), r(40, 1.0);
  t[7] = -1.0;
  broken.reset(t, r);
  BlockLdlt f;
  EXPECT_THROW(f.compute(broken), Error);
}

Configuration moved(Configuration c, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (auto& p : c.particles.position) p += Vec3(u(rng), u(rng), u(rng));
  return c;
}

TEST(BlockLdlt, AsLaggedPreconditionerItIsReusedWhileItWorksAndRefreshedWhenItDoesNot) {
  const Configuration c = dense_configuration(150, 0.5, 5);
  ForceBalanceSettings s;
  s.factor_drop_coupling = 0.0;  // the exact factor (dropping: ResistanceSolver tests)
  s.cg_refresh_iterations = 10;
  auto solver = make_resistance_solver(s);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(6 * 150);
  Eigen::VectorXd x;

  const ResistanceMatrix m0 = assemble(c, 0.2);
  solver->factorize(m0);
  solver->solve(b, x);
  EXPECT_LT((dense(m0) * x - b).norm(), 1e-8 * b.norm());
  EXPECT_LE(solver->statistics().cg_iterations, 1);  // the fresh factor is the inverse
  EXPECT_EQ(solver->statistics().factorizations, 1);

  // Every particle moved at random by up to 1e-4 a (more than a step moves close pairs relative
  // to each other): the old factor still does it, in a few iterations, without refactorising.
  const ResistanceMatrix m1 = assemble(moved(c, 1e-4, 1), 0.2);
  solver->factorize(m1);
  solver->solve(b, x);
  EXPECT_LT((dense(m1) * x - b).norm(), 1e-8 * b.norm());
  EXPECT_LE(solver->statistics().cg_iterations, 1 + 10);
  EXPECT_EQ(solver->statistics().factorizations, 1);

  // Another configuration: correct still, but slow, so the next matrix is factorised afresh.
  const ResistanceMatrix m2 = assemble(dense_configuration(150, 0.5, 6), 0.2);
  solver->factorize(m2);
  const long before = solver->statistics().cg_iterations;
  solver->solve(b, x);
  EXPECT_LT((dense(m2) * x - b).norm(), 1e-8 * b.norm());
  EXPECT_GT(solver->statistics().cg_iterations - before, 10);
  solver->factorize(m2);
  EXPECT_EQ(solver->statistics().factorizations, 2);
  // forget_history drops the factor: a resumed run refactorises where the original did.
  solver->forget_history();
  solver->factorize(m2);
  EXPECT_EQ(solver->statistics().factorizations, 3);
}

// Rent or buy: a factor that has gone stale is kept until the iterations beyond one per solve
// that it has cost add up to twice its own cost (BlockLdlt::cost_in_iterations), then made
// afresh; a factor that needs one iteration per solve is kept for ever.
TEST(BlockLdlt, AsLaggedPreconditionerItIsRefreshedOnceItsStalenessHasCostTwoFactorisations) {
  const Configuration c = dense_configuration(150, 0.5, 5);
  ForceBalanceSettings s;
  s.factor_drop_coupling = 0.0;    // the exact factor (dropping: ResistanceSolver tests)
  s.cg_refresh_iterations = 1000;  // the iteration cap out of the way
  auto solver = make_resistance_solver(s);
  const ResistanceMatrix m0 = assemble(c, 0.2);
  BlockLdlt reference;
  reference.compute(m0);
  const double budget = 2.0 * reference.cost_in_iterations(m0.off_diagonal().size());
  ASSERT_GT(budget, 4.0);
  Eigen::VectorXd x;

  // The same matrix, new right-hand sides: one iteration each, never refreshed.
  for (int k = 0; k < 50; ++k) {
    solver->factorize(m0);
    solver->solve(Eigen::VectorXd::Random(6 * 150), x);
  }
  EXPECT_LE(solver->statistics().cg_iterations, 50);
  EXPECT_EQ(solver->statistics().factorizations, 1);

  // Drifted by 1e-3 a: a few iterations per solve, refreshed at the first factorize after the
  // excess reaches the budget, and not before.
  const ResistanceMatrix m1 = assemble(moved(c, 1e-3, 2), 0.2);
  double excess = 0.0;
  int solves = 0;
  while (excess < budget) {
    solver->factorize(m1);
    ASSERT_EQ(solver->statistics().factorizations, 1) << "refreshed early, after " << solves;
    const long before = solver->statistics().cg_iterations;
    const Eigen::VectorXd b = Eigen::VectorXd::Random(6 * 150);
    solver->solve(b, x);
    EXPECT_LT((dense(m1) * x - b).norm(), 1e-8 * b.norm());
    excess += static_cast<double>(std::max(0L, solver->statistics().cg_iterations - before - 1));
    ASSERT_LT(++solves, 1000);
  }
  EXPECT_GT(solves, 2);  // it took several stale solves to pay for two factorisations
  solver->factorize(m1);
  EXPECT_EQ(solver->statistics().factorizations, 2);
  const long before = solver->statistics().cg_iterations;
  solver->solve(Eigen::VectorXd::Random(6 * 150), x);
  EXPECT_LE(solver->statistics().cg_iterations - before, 1);  // fresh again
}

// A factor without R's weak couplings takes many iterations even when fresh (about 26 here):
// those are its own, not staleness, so solves that take about as many seldom pay for a refresh
// (2 factorisations in 200 solves). Counted beyond one iteration a solve, as for an exact
// factor, they would refresh it at every solve.
TEST(BlockLdlt, AnApproximateLaggedFactorIsNotRefreshedForTheIterationsItTakesWhenFresh) {
  const ResistanceMatrix m = assemble(dense_configuration(150, 0.5, 5), 0.2);
  ASSERT_GT(static_cast<double>(BlockLdlt::exact_factor_blocks(m)),
            2.5 * static_cast<double>(m.off_diagonal().size()));  // dropping is on
  ForceBalanceSettings s;
  s.cg_refresh_iterations = 1000;  // the iteration cap out of the way
  auto solver = make_resistance_solver(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd b(6 * 150), x;
  for (int k = 0; k < 200; ++k) {
    for (auto& v : b) v = u(rng);
    solver->factorize(m);
    solver->solve(b, x);
  }
  EXPECT_GT(solver->statistics().cg_iterations, 10 * 200);
  EXPECT_LE(solver->statistics().factorizations, 10);
}

}  // namespace
}  // namespace thicken
