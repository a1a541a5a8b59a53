// Cost of the analytic spectrum: one root of cos k cosh k = 1, and one stable mode
// evaluation with its three derivatives, as n grows (both should be flat in n).
#include <benchmark/benchmark.h>

#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "run_benchmarks.hpp"

namespace {

void BM_ClampedClampedRoot(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(beamlqr::analytic::clamped_clamped_root(n));
}
BENCHMARK(BM_ClampedClampedRoot)->RangeMultiplier(100)->Range(1, 1'000'000);

void BM_ModeDerivatives(benchmark::State& state) {
  const beamlqr::analytic::ClampedClampedMode mode(static_cast<int>(state.range(0)));
  double x = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mode.derivatives(x));
    x = x < 0.999 ? x + 1e-3 : 0.0;
  }
}
BENCHMARK(BM_ModeDerivatives)->RangeMultiplier(100)->Range(1, 1'000'000);

}  // namespace

int main(int argc, char** argv) {
  return beamlqr::benchmarks::run_benchmarks("bench_spectrum", argc, argv);
}
