// BlockRows (CG's product by block rows) against R's own product, on one thread and two; and
// ResistanceMatrix::add_pairs against add_pair pair by pair.
#include <gtest/gtest.h>

#include "support/resistance_fixture.hpp"
#include "thicken/core/parallel.hpp"
#include "thicken/dynamics/block_rows.hpp"

namespace thicken {
namespace {

TEST(BlockRows, ProductIsRsOwnOnOneThreadAndTheSameBitsOnTwo) {
  const Configuration c = dense_configuration(400, 0.4, 3);
  const ResistanceMatrix r = assemble(c, 0.2);
  ASSERT_GT(r.off_diagonal().size(), 1000u);
  BlockRows rows;
  rows.build(r);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(static_cast<Eigen::Index>(r.dimension()));
  Eigen::VectorXd expected, one, two;
  r.multiply(x, expected);
  rows.multiply(x, one);
  // The same sums in another order: equal to round-off.
  EXPECT_LT((one - expected).norm(), 1e-13 * expected.norm());
  EXPECT_GT(expected.norm(), 0.0);
  set_parallel_threads(2);
  rows.multiply(x, two);
  set_parallel_threads(1);
  for (Eigen::Index k = 0; k < x.size(); ++k) ASSERT_EQ(two[k], one[k]) << "entry " << k;
}

TEST(ResistanceMatrix, AddPairsIsAddPairForEachPairInOrder) {
  const Configuration c = dense_configuration(300, 0.5, 5);
  const Lubrication lub(LubricationParams{});
  const InteractionTerm* terms[] = {&lub};
  NeighbourList list(NeighbourSettings{0.5},
                     [&](double ai, double aj) { return lub.range(ai, aj); });
  list.build(c.particles.position, c.particles.radius, c.box, 0.1);
  Contributions out;
  out.reset(c.particles.size(), 1);
  accumulate_pair_forces(
      terms, list.pairs(),
      {c.particles.position, c.particles.radius, c.particles.species, &c.box, 0.1}, false, out);
  ASSERT_GT(out.hydrodynamics.size(), 2 * kParallelMinimum);
  const std::vector<double> t(c.particles.size(), 1.0), w(c.particles.size(), 2.0);
  ResistanceMatrix each, all;
  each.reset(t, w);
  all.reset(t, w);
  for (const auto& h : out.hydrodynamics) each.add_pair(h.i, h.j, h.resistance);
  set_parallel_threads(2);
  all.add_pairs(out.hydrodynamics);
  set_parallel_threads(1);
  ASSERT_EQ(all.off_diagonal().size(), each.off_diagonal().size());
  for (std::size_t k = 0; k < each.off_diagonal().size(); ++k) {
    ASSERT_EQ(all.off_diagonal()[k].i, each.off_diagonal()[k].i);
    ASSERT_EQ(all.off_diagonal()[k].j, each.off_diagonal()[k].j);
    ASSERT_EQ(all.off_diagonal()[k].block, each.off_diagonal()[k].block);
  }
  for (std::size_t p = 0; p < c.particles.size(); ++p)
    ASSERT_EQ(all.diagonal()[p], each.diagonal()[p]);
}

}  // namespace
}  // namespace thicken
