// The force balance's kernels on the paper's stored configurations (bench/configs): the block
// LDL^T factorisation, its triangular solves and R's product. Prints times per call; run alone
// (docs/performance.md).
#include <benchmark/benchmark.h>

#include <string>

#include "support/resistance_fixture.hpp"
#include "thicken/dynamics/block_ldlt.hpp"
#include "thicken/io/configuration_file.hpp"

namespace {

const thicken::ResistanceMatrix& matrix(int n) {
  static thicken::ResistanceMatrix m500, m2000;
  thicken::ResistanceMatrix& m = n == 500 ? m500 : m2000;
  if (m.particles() == 0) {
    const thicken::Configuration c = thicken::read_configuration_file(
        std::string(THICKEN_BENCH_CONFIGS) + "/paper_n" + std::to_string(n) + "_xi0.2.xyz");
    m = thicken::assemble(c, c.strain);
  }
  return m;
}

void factorise(benchmark::State& state) {
  const auto& r = matrix(static_cast<int>(state.range(0)));
  thicken::BlockLdlt f;
  for (auto _ : state) f.compute(r);
  state.counters["L blocks"] = static_cast<double>(f.factor_blocks());
  state.counters["updates"] = static_cast<double>(f.updates());
  state.counters["R blocks"] = static_cast<double>(r.off_diagonal().size());
  state.counters["model iterations"] = f.cost_in_iterations(r.off_diagonal().size());
}

// One application of the factor, in double (apply) or single precision (apply_single).
template <void (thicken::BlockLdlt::*apply)(const Eigen::VectorXd&, Eigen::VectorXd&) const>
void solve(benchmark::State& state) {
  const auto& r = matrix(static_cast<int>(state.range(0)));
  thicken::BlockLdlt f(/*single_copy=*/true);
  f.compute(r);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(static_cast<Eigen::Index>(r.dimension()));
  Eigen::VectorXd z;
  for (auto _ : state) {
    (f.*apply)(x, z);
    benchmark::DoNotOptimize(z.data());
  }
}
void solve_one(benchmark::State& state) {
  solve<&thicken::BlockLdlt::apply>(state);
}
void solve_one_single(benchmark::State& state) {
  solve<&thicken::BlockLdlt::apply_single>(state);
}

void multiply(benchmark::State& state) {
  const auto& r = matrix(static_cast<int>(state.range(0)));
  const Eigen::VectorXd x = Eigen::VectorXd::Random(static_cast<Eigen::Index>(r.dimension()));
  Eigen::VectorXd y;
  for (auto _ : state) {
    r.multiply(x, y);
    benchmark::DoNotOptimize(y.data());
  }
}

BENCHMARK(factorise)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(solve_one)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(solve_one_single)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(multiply)->Arg(500)->Arg(2000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
