// Whether the sign-function iteration should invert its symmetric iterate W = J H with a
// symmetric indefinite factorization (Bunch-Kaufman dsytrf + dsytri2, or the bounded
// Bunch-Kaufman dsytrf_rk + dsytri_3), which needs half the flops of the LU inverse
// (dgetrf + dgetri) it uses, as SLICOT SB02PD suggests. Timed at the orders 2n of the beam
// Hamiltonians, with one product of the same order and the symmetric factorization alone
// for scale. The kernels' cost does not depend on the entries beyond the pivoting, so a
// random symmetric indefinite matrix stands for W.
//
//   OPENBLAS_NUM_THREADS=1 build/release/benchmarks/bench_symmetric_inverse
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "dense_kernels.hpp"
#include "run_benchmarks.hpp"

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetri_(const int* n, double* a, const int* lda, const int* ipiv, double* work,
             const int* lwork, int* info);
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info, std::size_t uplo_length);
void dsytri2_(const char* uplo, const int* n, double* a, const int* lda, const int* ipiv,
              double* work, const int* lwork, int* info, std::size_t uplo_length);
void dsytrf_rk_(const char* uplo, const int* n, double* a, const int* lda, double* e, int* ipiv,
                double* work, const int* lwork, int* info, std::size_t uplo_length);
void dsytri_3_(const char* uplo, const int* n, double* a, const int* lda, const double* e,
               const int* ipiv, double* work, const int* lwork, int* info, std::size_t uplo_length);
}

namespace {

// Symmetric and indefinite (eigenvalues of both signs, like W = J H), well conditioned.
Eigen::MatrixXd symmetric_indefinite(int order) {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(order, order);
  Eigen::MatrixXd W = X + X.transpose();
  for (int k = 0; k < order; ++k) W(k, k) += (k % 2 == 0 ? 1.0 : -1.0) * order;
  return W;
}

// Pivots and generous workspace for every routine below (their optimal sizes are a few
// columns).
struct Workspace {
  explicit Workspace(int order)
      : pivots(static_cast<std::size_t>(order)),
        subdiagonal(static_cast<std::size_t>(order)),
        lwork(64 * order + 4096),
        work(static_cast<std::size_t>(lwork)) {}
  std::vector<int> pivots;
  std::vector<double> subdiagonal;
  int lwork;
  std::vector<double> work;
};

// Times `kernel` overwriting a copy of W (the copy is part of every row's time).
template <class Kernel>
void time_in_place(benchmark::State& state, const Kernel& kernel) {
  const int order = static_cast<int>(state.range(0));
  const Eigen::MatrixXd W = symmetric_indefinite(order);
  Eigen::MatrixXd M(order, order);
  Workspace workspace(order);
  int info = 0;
  for (auto _ : state) {
    M = W;
    kernel(order, M.data(), workspace, info);
    benchmark::DoNotOptimize(M.data());
  }
  if (info != 0) state.SkipWithError("LAPACK returned INFO != 0");
}

void BM_LuInverse(benchmark::State& state) {
  time_in_place(state, [](const int& n, double* a, Workspace& w, int& info) {
    dgetrf_(&n, &n, a, &n, w.pivots.data(), &info);
    dgetri_(&n, a, &n, w.pivots.data(), w.work.data(), &w.lwork, &info);
  });
}

void BM_BunchKaufmanFactor(benchmark::State& state) {
  time_in_place(state, [](const int& n, double* a, Workspace& w, int& info) {
    dsytrf_("L", &n, a, &n, w.pivots.data(), w.work.data(), &w.lwork, &info, 1);
  });
}

void BM_BunchKaufmanInverse(benchmark::State& state) {
  time_in_place(state, [](const int& n, double* a, Workspace& w, int& info) {
    dsytrf_("L", &n, a, &n, w.pivots.data(), w.work.data(), &w.lwork, &info, 1);
    dsytri2_("L", &n, a, &n, w.pivots.data(), w.work.data(), &w.lwork, &info, 1);
  });
}

void BM_BoundedBunchKaufmanInverse(benchmark::State& state) {
  time_in_place(state, [](const int& n, double* a, Workspace& w, int& info) {
    dsytrf_rk_("L", &n, a, &n, w.subdiagonal.data(), w.pivots.data(), w.work.data(), &w.lwork,
               &info, 1);
    dsytri_3_("L", &n, a, &n, w.subdiagonal.data(), w.pivots.data(), w.work.data(), &w.lwork, &info,
              1);
  });
}

void BM_Product(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  beamlqr::benchmarks::time_dense_product(state, symmetric_indefinite(order),
                                          symmetric_indefinite(order));
}

BENCHMARK(BM_LuInverse)->Apply(beamlqr::benchmarks::hamiltonian_orders);
BENCHMARK(BM_BunchKaufmanFactor)->Apply(beamlqr::benchmarks::hamiltonian_orders);
BENCHMARK(BM_BunchKaufmanInverse)->Apply(beamlqr::benchmarks::hamiltonian_orders);
BENCHMARK(BM_BoundedBunchKaufmanInverse)->Apply(beamlqr::benchmarks::hamiltonian_orders);
BENCHMARK(BM_Product)->Apply(beamlqr::benchmarks::hamiltonian_orders);

}  // namespace

int main(int argc, char** argv) {
  return beamlqr::benchmarks::run_benchmarks("bench_symmetric_inverse", argc, argv);
}
