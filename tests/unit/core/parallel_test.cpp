// core/parallel: the parts cover [0, n) once, in order; short loops and one thread stay on the
// calling thread; an exception thrown on a worker reaches the caller.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "thicken/core/parallel.hpp"

namespace thicken {
namespace {

// Restores one thread after each test: the setting is process-wide.
class Parallel : public ::testing::Test {
 protected:
  void TearDown() override { set_parallel_threads(1); }
};

TEST_F(Parallel, EveryIndexIsVisitedOnceAndThePartsAreContiguousAndInOrder) {
  set_parallel_threads(2);
  const std::size_t n = 1001;
  const std::size_t parts = parallel_part_count(n, 10);
  EXPECT_EQ(parts, parallel_build() ? 2u : 1u);
  std::vector<int> visits(n, 0);
  parallel_for(n, 10, [&](std::size_t k) { ++visits[k]; });
  for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(visits[k], 1) << "index " << k;

  std::vector<std::size_t> begin(parts), end(parts);
  parallel_parts(n, 10, [&](std::size_t part, std::size_t b, std::size_t e) {
    begin[part] = b;
    end[part] = e;
  });
  EXPECT_EQ(begin.front(), 0u);
  EXPECT_EQ(end.back(), n);
  for (std::size_t p = 1; p < parts; ++p) EXPECT_EQ(begin[p], end[p - 1]);
}

TEST_F(Parallel, ShortLoopsAndOneThreadMakeOnePart) {
  set_parallel_threads(2);
  EXPECT_EQ(parallel_part_count(9, 10), 1u);
  EXPECT_EQ(parallel_part_count(1, 0), 1u);
  set_parallel_threads(1);
  EXPECT_EQ(parallel_part_count(100000, 10), 1u);
  set_parallel_threads(0);  // clamped: there is always the calling thread
  EXPECT_EQ(parallel_threads(), 1);
}

TEST_F(Parallel, AnExceptionInAPartReachesTheCaller) {
  set_parallel_threads(2);
  const std::size_t n = 1000;
  EXPECT_THROW(parallel_for(n, 10,
                            [&](std::size_t k) {
                              if (k == n - 1) throw std::runtime_error("the last index");
                            }),
               std::runtime_error);
}

}  // namespace
}  // namespace thicken
