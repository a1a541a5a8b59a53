#pragma once
// What the benchmark binaries share about dense kernels: the orders of the beam
// Hamiltonians, and the product of two square matrices that every dense O(n^3) method is
// measured against.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

namespace beamlqr::benchmarks {

/// Orders 2n of the distributed-scenario Hamiltonians at 20, 50, 100, 200 elements.
inline void hamiltonian_orders(benchmark::internal::Benchmark* benchmark) {
  for (const int order : {152, 392, 792, 1592}) benchmark->Arg(order);
  benchmark->ArgName("order");
  benchmark->Unit(benchmark::kMillisecond);
  benchmark->MeasureProcessCPUTime();
  benchmark->UseRealTime();
}

/// Times Z = X Y (X, Y square, of one order): the floor of a dense O(n^3) method.
inline void time_dense_product(benchmark::State& state, const Eigen::MatrixXd& X,
                               const Eigen::MatrixXd& Y) {
  Eigen::MatrixXd Z(X.rows(), Y.cols());
  for (auto _ : state) {
    Z.noalias() = X * Y;
    benchmark::DoNotOptimize(Z.data());
  }
}

}  // namespace beamlqr::benchmarks
