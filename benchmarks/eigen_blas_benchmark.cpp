// The dense kernels of the sign-function iteration (partial-pivoting LU with inverse, and a
// product) at the orders of the beam Hamiltonians, built twice: with Eigen's own kernels
// (bench_eigen_kernels) and with EIGEN_USE_BLAS + EIGEN_USE_LAPACKE handing them to
// OpenBLAS (bench_eigen_kernels_blas). Compare the two runs to decide whether the library
// should be built with Eigen's BLAS back end.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include "dense_kernels.hpp"
#include "run_benchmarks.hpp"

namespace {

void BM_Inverse(benchmark::State& state) {
  const Eigen::Index order = state.range(0);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(order, order) +
                            static_cast<double>(order) * Eigen::MatrixXd::Identity(order, order);
  Eigen::MatrixXd Y(order, order);
  for (auto _ : state) {
    Y = Eigen::PartialPivLU<Eigen::MatrixXd>(X).inverse();
    benchmark::DoNotOptimize(Y.data());
  }
}

void BM_Product(benchmark::State& state) {
  const Eigen::Index order = state.range(0);
  beamlqr::benchmarks::time_dense_product(state, Eigen::MatrixXd::Random(order, order),
                                          Eigen::MatrixXd::Random(order, order));
}

BENCHMARK(BM_Inverse)->Apply(beamlqr::benchmarks::hamiltonian_orders);
BENCHMARK(BM_Product)->Apply(beamlqr::benchmarks::hamiltonian_orders);

}  // namespace

int main(int argc, char** argv) { return beamlqr::benchmarks::run_benchmarks(argv[0], argc, argv); }
