// Symplectic diagonal balancing (Osborne 1960; LAPACK dgebal) of distributed input, as
// control::detail::balance_hamiltonian computes it.
#include "distributed_balancing.hpp"

#include <mpi.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"

namespace beamlqr::distributed::detail {
namespace {

using control::detail::BalancingSums;

// The local index of global index `global` on process coordinate `coordinate` of `processes`
// in blocks of `block`, or -1 if another coordinate holds it (ScaLAPACK's INDXG2L/INDXG2P).
int local_index(int global, int block, int coordinate, int processes) {
  const int block_index = global / block;
  if (block_index % processes != coordinate) return -1;
  return (block_index / processes) * block + global % block;
}

// Every process's `values`, added in rank order: the same bits on every process (an
// MPI_Allreduce need not add in the same order everywhere, and the sweeps must not diverge).
std::vector<double> sum_over_processes(MPI_Comm comm, const std::vector<double>& values) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  const std::size_t count = values.size();
  std::vector<double> all(static_cast<std::size_t>(size) * count);
  MPI_Allgather(values.data(), static_cast<int>(count), MPI_DOUBLE, all.data(),
                static_cast<int>(count), MPI_DOUBLE, comm);
  std::vector<double> sum(count, 0.0);
  for (int rank = 0; rank < size; ++rank) {
    for (std::size_t k = 0; k < count; ++k)
      sum[k] += all[static_cast<std::size_t>(rank) * count + k];
  }
  return sum;
}

// The BalancingSums of indices first..n-1 in the scaling d: the local partial sums of the
// process's piece (in a fixed order), then sum_over_processes. Column i of A, Q, G lies in
// one process column, row i of A in one process row.
std::vector<BalancingSums> balancing_sums(const DistributedMatrix& A, const DistributedMatrix& G,
                                          const DistributedMatrix& Q, const Eigen::VectorXd& d,
                                          const Eigen::VectorXd& d_inverse, int first) {
  const ProcessGrid& grid = A.grid();
  const int n = A.rows(), block = grid.block_size();
  const auto a = A.local(), g = G.local(), q = Q.local();
  const std::size_t count = static_cast<std::size_t>(n - first);
  std::vector<double> partial(4 * count, 0.0);
  for (int i = first; i < n; ++i) {
    double* sums = &partial[4 * static_cast<std::size_t>(i - first)];
    const int local_col = local_index(i, block, grid.my_col(), grid.process_cols());
    if (local_col >= 0) {
      for (int k = 0; k < A.local_rows(); ++k) {
        const int j = A.global_row(k);
        sums[0] += std::abs(a(k, local_col)) * d_inverse(j);
        sums[1] += std::abs(q(k, local_col)) * d(j);
        sums[3] += std::abs(g(k, local_col)) * d_inverse(j);
      }
    }
    const int local_row = local_index(i, block, grid.my_row(), grid.process_rows());
    if (local_row >= 0) {
      for (int k = 0; k < A.local_cols(); ++k) {
        sums[2] += std::abs(a(local_row, k)) * d(A.global_col(k));
      }
    }
  }
  const std::vector<double> total = sum_over_processes(grid.communicator(), partial);
  std::vector<BalancingSums> result(count);
  for (std::size_t k = 0; k < count; ++k) {
    result[k] = BalancingSums{total[4 * k], total[4 * k + 1], total[4 * k + 2], total[4 * k + 3]};
  }
  return result;
}

}  // namespace

Eigen::VectorXd balance_hamiltonian(const DistributedMatrix& A, const DistributedMatrix& G,
                                    const DistributedMatrix& Q) {
  const ProcessGrid& grid = A.grid();
  const MPI_Comm comm = grid.communicator();
  const int n = A.rows();
  const auto a = A.local(), g = G.local(), q = Q.local();
  // The diagonals |a_ii|, |q_ii|, |g_ii|, replicated: each is held by one process and the
  // others add zeros, so the sum is exact in any order.
  Eigen::MatrixXd diagonals = Eigen::MatrixXd::Zero(n, 3);
  for (int j = 0; j < A.local_cols(); ++j) {
    for (int i = 0; i < A.local_rows(); ++i) {
      if (A.global_row(i) != A.global_col(j)) continue;
      diagonals.row(A.global_row(i)) << std::abs(a(i, j)), std::abs(q(i, j)), std::abs(g(i, j));
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, diagonals.data(), 3 * n, MPI_DOUBLE, MPI_SUM, comm);

  Eigen::VectorXi exponent = Eigen::VectorXi::Zero(n);
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n), d_inverse = Eigen::VectorXd::Ones(n);
  // The sequential sweep of the dense function needs index i's sums in the scaling updated
  // up to i - 1. Sums computed for i..n-1 in one reduction stay exact (the same terms, in the
  // same order) until a scale changes: one reduction per sweep and per accepted step, not
  // one per index.
  std::vector<BalancingSums> sums;
  int sums_from = n;  // sums[i - sums_from] is current for i >= sums_from
  for (int sweep = 0; sweep < control::detail::kBalancingMaxSweeps; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      if (i < sums_from) {
        sums = balancing_sums(A, G, Q, d, d_inverse, i);
        sums_from = i;
      }
      const int step = control::detail::balancing_step(
          sums[static_cast<std::size_t>(i - sums_from)], diagonals(i, 0), diagonals(i, 1),
          diagonals(i, 2), exponent(i));
      if (step == 0) continue;
      exponent(i) += step;
      d(i) = std::ldexp(1.0, exponent(i));
      d_inverse(i) = std::ldexp(1.0, -exponent(i));
      changed = true;
      sums_from = n;
    }
    sums_from = n;
    if (!changed) break;
  }
  // The common factor 2^k from ||D^-1 |G| D^-1||_F and ||D |Q| D||_F.
  std::vector<double> squares(2, 0.0);
  for (int k = 0; k < A.local_cols(); ++k) {
    const int j = A.global_col(k);
    for (int l = 0; l < A.local_rows(); ++l) {
      const int i = A.global_row(l);
      const double g_scaled = g(l, k) * d_inverse(i) * d_inverse(j);
      const double q_scaled = q(l, k) * d(i) * d(j);
      squares[0] += g_scaled * g_scaled;
      squares[1] += q_scaled * q_scaled;
    }
  }
  const std::vector<double> total = sum_over_processes(comm, squares);
  const int common =
      control::detail::block_scaling_exponent(std::sqrt(total[0]), std::sqrt(total[1]));
  for (int i = 0; i < n; ++i) d(i) = std::ldexp(1.0, exponent(i) + common);
  return d;
}

}  // namespace beamlqr::distributed::detail
