// The quasi-triangular Lyapunov kernel on a block-diagonal T of 2 x 2 blocks, the form in
// which solve_care's refinement step and condition estimate solve (eigenvalue block form
// of the closed loop): normal blocks [a, b; -b, a], solved pair by pair in closed form, and
// non-normal blocks [a, b; -c, a] (b != c) of the same eigenvalues' size, which take the
// 4 x 4 Kronecker LU. Orders n of the beam models at 50, 100, 200 elements; one core.
//   OPENBLAS_NUM_THREADS=1 build/release/benchmarks/bench_lyapunov
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>

#include "beamlqr/control/lyapunov.hpp"
#include "run_benchmarks.hpp"

namespace {

// Lightly damped pairs a +- i sqrt(b c), as in the beam's closed loop: a = -1 - k/100,
// sqrt(b c) = 20 (k + 1); normal when b = c.
Eigen::MatrixXd block_diagonal_form(Eigen::Index n, bool normal) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k + 1 < n; k += 2) {
    const double a = -1.0 - static_cast<double>(k) / 100.0;
    const double omega = 20.0 * static_cast<double>(k + 1);
    const double skew = normal ? 1.0 : 2.0;
    T(k, k) = T(k + 1, k + 1) = a;
    T(k, k + 1) = omega * skew;
    T(k + 1, k) = -omega / skew;
  }
  if (n % 2 == 1) T(n - 1, n - 1) = -1.0;
  return T;
}

void time_kernel(benchmark::State& state, bool normal) {
  const Eigen::Index n = state.range(0);
  const Eigen::MatrixXd T = block_diagonal_form(n, normal);
  const Eigen::MatrixXd random = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd C = random + random.transpose();
  Eigen::MatrixXd Y(n, n);
  for (auto _ : state) {
    Y = C;
    beamlqr::control::solve_quasi_triangular_lyapunov<double>(T, Y);
    benchmark::DoNotOptimize(Y.data());
  }
  const Eigen::MatrixXd residual = T.transpose() * Y + Y * T - C;
  state.counters["relative_residual"] = residual.norm() / C.norm();
}

void BM_NormalBlocks(benchmark::State& state) { time_kernel(state, true); }
void BM_NonNormalBlocks(benchmark::State& state) { time_kernel(state, false); }

void orders(benchmark::internal::Benchmark* benchmark) {
  for (const int order : {196, 396, 796}) benchmark->Arg(order);
  benchmark->ArgName("order");
  benchmark->Unit(benchmark::kMillisecond);
  benchmark->MeasureProcessCPUTime();
  benchmark->UseRealTime();
}

BENCHMARK(BM_NormalBlocks)->Apply(orders);
BENCHMARK(BM_NonNormalBlocks)->Apply(orders);

}  // namespace

int main(int argc, char** argv) {
  return beamlqr::benchmarks::run_benchmarks("bench_lyapunov", argc, argv);
}
