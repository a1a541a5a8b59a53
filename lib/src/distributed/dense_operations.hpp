#pragma once
/// @file
/// Private: the dense operations of the distributed Riccati solver on DistributedMatrix
/// (PBLAS and ScaLAPACK, Blackford et al. 1997), with 0-based submatrix offsets. Every
/// function is collective over the matrices' grid and returns the same value on every process.

#include <mpi.h>

#include <cstddef>
#include <cstdint>

#include "beamlqr/distributed/distributed_matrix.hpp"
#include "beamlqr/distributed/process_grid.hpp"

namespace beamlqr::distributed::detail {

/// A rows x cols submatrix starting at global (row, col), 0-based.
struct Block {
  int row = 0, col = 0, rows = 0, cols = 0;
};

/// The whole of M as a Block.
[[nodiscard]] Block whole(const DistributedMatrix& M);

/// C(c) = beta C(c) + alpha op(A(a)), op = transpose or not (pdgeadd, pdtran); the blocks may
/// sit anywhere in their matrices (PBLAS redistributes as needed).
void add(double alpha, const DistributedMatrix& A, Block a, bool transpose, double beta,
         DistributedMatrix& C, Block c);

/// C = beta C + alpha op(A) op(B) (pdgemm) on whole matrices.
void multiply(double alpha, const DistributedMatrix& A, bool transpose_a,
              const DistributedMatrix& B, bool transpose_b, double beta, DistributedMatrix& C);

/// M <- (M + M^T) / 2 (square M), through `work` of M's size.
void symmetrize(DistributedMatrix& M, DistributedMatrix& work);

/// Adds `value` to the diagonal of the block of M (local: no communication).
void add_to_diagonal(DistributedMatrix& M, Block b, double value);

/// ||M(b)||, norm '1' (max column sum) or 'F' (Frobenius) (pdlange).
[[nodiscard]] double norm(const DistributedMatrix& M, Block b, char which);

/// Whether every entry of M is finite on every process (a local test, then MPI_Allreduce).
[[nodiscard]] bool all_finite(const DistributedMatrix& M);

/// Replaces the square M by M^-1 (pdgetrf + pdgetri) and sets log|det M| from the diagonal
/// of U (a sum of local log|u_kk|, then MPI_Allreduce). False, the same on every process, if
/// U has a zero pivot or the inverse is not finite.
[[nodiscard]] bool invert(DistributedMatrix& M, double& log_abs_determinant);

/// Overwrites the first cols rows of B by the least-squares solution X of A X = B, A of full
/// column rank with rows >= cols (pdgels, QR; A destroyed). False if pdgels fails or the
/// solution is not finite (pdgels does not test the rank).
[[nodiscard]] bool least_squares(DistributedMatrix& A, DistributedMatrix& B);

/// The eigenvalues of the square M, the same on every process: the Hessenberg form (pdgehrd,
/// about 10/3 n^3 flops) and its eigenvalues by the multishift QR of pdlahqr (about 10 n^3
/// flops, no Schur vectors). Collective.
/// @throws beamlqr::NumericalError on every process if pdlahqr does not converge.
[[nodiscard]] Eigen::VectorXcd eigenvalues(const DistributedMatrix& M);

/// M copied onto `grid`, a grid of M's processes with another block size (pdgemr2d).
/// Collective.
[[nodiscard]] DistributedMatrix copy_to(const DistributedMatrix& M, const ProcessGrid& grid);

/// The length of a ScaLAPACK workspace of `routine`: twice the larger of its workspace query's
/// answer `reported` and its documented `minimum`, plus 1024 (see dense_operations.cpp), the
/// largest over the processes of `comm`, so that it is the same on all. Collective.
/// @throws std::invalid_argument on every process if it exceeds ScaLAPACK's int LWORK.
/// @throws beamlqr::AllocationError on every process if its entries of `entry_bytes` bytes
///         exceed beamlqr::allocation_limit().
[[nodiscard]] int workspace_size(MPI_Comm comm, const char* routine, double reported,
                                 std::int64_t minimum, std::size_t entry_bytes);

}  // namespace beamlqr::distributed::detail
