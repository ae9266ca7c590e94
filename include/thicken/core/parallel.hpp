#pragma once
// Loops shared among threads (OpenMP where the build has it, CMake THICKEN_OPENMP; otherwise
// they run on the calling thread). A loop's indices are cut into one contiguous range per thread,
// and every index writes only its own outputs, so a result never depends on the thread count:
// runs with 1 and 2 threads are identical to the last bit (tests/unit/core/parallel_test.cpp).
#include <cstddef>
#include <type_traits>

namespace thicken {

// The threads the parallel loops use, >= 1; 1 until set. Process-wide: `thicken run --threads`
// sets it once at start-up.
int parallel_threads();
void set_parallel_threads(int threads);
// Whether this build runs parallel loops on more than one thread at all.
bool parallel_build();

// Loops over particles, pairs or 6x6 blocks shorter than this stay on one thread: each index
// is a few hundred operations, and waking a thread costs about as much as a hundred of them.
inline constexpr std::size_t kParallelMinimum = 256;

// How many contiguous parts parallel_parts cuts [0, n) into: one per thread when n is at least
// `minimum` (below it the threads' start-up would cost more than they save), else 1.
std::size_t parallel_part_count(std::size_t n, std::size_t minimum);

namespace detail {
using PartBody = void (*)(void* context, std::size_t part, std::size_t begin, std::size_t end);
void parallel_parts(std::size_t n, std::size_t minimum, PartBody body, void* context);
}  // namespace detail

// body(part, begin, end) for each of the parallel_part_count(n, minimum) parts of [0, n), in
// order of part, the parts on different threads.
template <class Body>
void parallel_parts(std::size_t n, std::size_t minimum, Body&& body) {
  auto call = [](void* context, std::size_t part, std::size_t begin, std::size_t end) {
    (*static_cast<std::remove_reference_t<Body>*>(context))(part, begin, end);
  };
  detail::parallel_parts(n, minimum, call, const_cast<void*>(static_cast<const void*>(&body)));
}

// body(k) for k in [0, n), shared among the threads as parallel_parts shares it.
template <class Body>
void parallel_for(std::size_t n, std::size_t minimum, Body&& body) {
  parallel_parts(n, minimum, [&body](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) body(k);
  });
}

}  // namespace thicken
