#pragma once
/// @file
/// Private: the symplectic diagonal balancing of control::solve_care on distributed input.

#include <Eigen/Dense>

#include "beamlqr/distributed/distributed_matrix.hpp"

namespace beamlqr::distributed::detail {

/// control::detail::balance_hamiltonian (Osborne 1960 as in LAPACK dgebal, on the row and
/// column pairs i, n+i of the Hamiltonian, then SLICOT SB02MD's block scaling) for A, G and a
/// symmetric Q distributed on one grid, never gathered: each sum of the iteration is a local
/// partial sum over the process's block-cyclic piece, gathered from every process and added
/// in rank order, so that every process takes the same decisions; one reduction per sweep
/// and per accepted step. The same iteration, sums and acceptance test as the dense function
/// (control::detail::balancing_step), which adds its sums in another order (Eigen's dot
/// products): D is the same unless a rounding of a sum moves half the log2 of a ratio across
/// a half-integer or a step across the 5% acceptance threshold. G plays the role of the
/// dense function's Bt^T Bt. Collective; returns the same d on every process.
[[nodiscard]] Eigen::VectorXd balance_hamiltonian(const DistributedMatrix& A,
                                                  const DistributedMatrix& G,
                                                  const DistributedMatrix& Q);

}  // namespace beamlqr::distributed::detail
