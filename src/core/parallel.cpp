#include "thicken/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>

namespace thicken {

namespace {
std::atomic<int> threads_{1};
}

int parallel_threads() {
  return threads_.load(std::memory_order_relaxed);
}

void set_parallel_threads(int threads) {
  threads_.store(std::max(1, threads), std::memory_order_relaxed);
}

bool parallel_build() {
#ifdef _OPENMP
  return true;
#else
  return false;
#endif
}

std::size_t parallel_part_count(std::size_t n, std::size_t minimum) {
  const auto threads = static_cast<std::size_t>(parallel_threads());
  if (!parallel_build() || threads < 2 || n < std::max<std::size_t>(minimum, 2)) return 1;
  return std::min(threads, n);
}

namespace detail {

void parallel_parts(std::size_t n, std::size_t minimum, PartBody body, void* context) {
  const std::size_t parts = parallel_part_count(n, minimum);
  if (parts == 1) {
    body(context, 0, 0, n);
    return;
  }
#ifdef _OPENMP
  // An exception may not leave a parallel region: the first one is carried out of it.
  std::exception_ptr failure;
#pragma omp parallel for num_threads(static_cast <int>(parts)) schedule(static, 1)
  for (std::size_t t = 0; t < parts; ++t) {
    try {
      body(context, t, n * t / parts, n * (t + 1) / parts);
    } catch (...) {
#pragma omp critical(thicken_parallel_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
#endif
}

}  // namespace detail
}  // namespace thicken
