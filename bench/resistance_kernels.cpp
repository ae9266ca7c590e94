// The force balance's kernels on the paper's stored configurations (bench/configs): the block
// LDL^T factorisation, its triangular solves and R's product. Prints times per call; run alone
// (docs/performance.md). Argument 500 or 2000: the mixture (xi = 0.2) at that N, sheared at
// sigma0, with the exact factor; 1: one species (xi = 1, N = 2000) in its thickened steady state
// at 100 sigma0, with the factor the solver makes there (couplings below 0.03 dropped, and fill
// below kFactorFillDrop).
#include <benchmark/benchmark.h>

#include <string>

#include "support/resistance_fixture.hpp"
#include "thicken/dynamics/block_ldlt.hpp"
#include "thicken/dynamics/resistance_solver.hpp"
#include "thicken/io/configuration_file.hpp"

namespace {

const thicken::ResistanceMatrix& matrix(int n) {
  static thicken::ResistanceMatrix m500, m2000, one_species;
  thicken::ResistanceMatrix& m = n == 500 ? m500 : n == 2000 ? m2000 : one_species;
  if (m.particles() == 0) {
    const std::string name =
        n == 1 ? "paper_n2000_xi1_100sigma0.xyz" : "paper_n" + std::to_string(n) + "_xi0.2.xyz";
    const thicken::Configuration c =
        thicken::read_configuration_file(std::string(THICKEN_BENCH_CONFIGS) + "/" + name);
    m = thicken::assemble(c, c.strain);
  }
  return m;
}

// The matrix the factor is made of: R itself, or R without its weak couplings (one species).
const thicken::ResistanceMatrix& factored(int n) {
  if (n != 1) return matrix(n);
  static thicken::ResistanceMatrix sparse;
  if (sparse.particles() == 0) sparse.sparsified(matrix(n), 0.03);
  return sparse;
}

double fill_drop(std::int64_t n) {
  return n == 1 ? thicken::kFactorFillDrop : 0.0;
}

void factorise(benchmark::State& state) {
  const auto& r = factored(static_cast<int>(state.range(0)));
  thicken::BlockLdlt f;
  for (auto _ : state) f.compute(r, thicken::ReducedCopy::none, fill_drop(state.range(0)));
  state.counters["L blocks"] = static_cast<double>(f.factor_blocks());
  state.counters["updates"] = static_cast<double>(f.updates());
  state.counters["R blocks"] = static_cast<double>(r.off_diagonal().size());
  state.counters["model iterations"] = f.cost_in_iterations(r.off_diagonal().size());
}

// One application of the factor, in double (apply) or single precision (apply_single).
template <void (thicken::BlockLdlt::*apply)(const Eigen::VectorXd&, Eigen::VectorXd&) const,
          thicken::ReducedCopy copy>
void solve(benchmark::State& state) {
  const auto& r = factored(static_cast<int>(state.range(0)));
  thicken::BlockLdlt f;
  f.compute(r, copy, fill_drop(state.range(0)));
  const Eigen::VectorXd x = Eigen::VectorXd::Random(static_cast<Eigen::Index>(r.dimension()));
  Eigen::VectorXd z;
  for (auto _ : state) {
    (f.*apply)(x, z);
    benchmark::DoNotOptimize(z.data());
  }
}
void solve_one(benchmark::State& state) {
  solve<&thicken::BlockLdlt::apply, thicken::ReducedCopy::none>(state);
}
void solve_one_single(benchmark::State& state) {
  solve<&thicken::BlockLdlt::apply_single, thicken::ReducedCopy::single>(state);
}
void solve_one_half(benchmark::State& state) {
  solve<&thicken::BlockLdlt::apply_single, thicken::ReducedCopy::half>(state);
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

BENCHMARK(factorise)->Arg(500)->Arg(2000)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(solve_one)->Arg(500)->Arg(2000)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(solve_one_single)->Arg(500)->Arg(2000)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(solve_one_half)->Arg(500)->Arg(2000)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(multiply)->Arg(500)->Arg(2000)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
