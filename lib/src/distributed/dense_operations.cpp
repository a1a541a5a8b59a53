#include "dense_operations.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"
#include "scalapack.hpp"

namespace beamlqr::distributed::detail {
namespace {

// Workspace queries (LWORK = -1) write their answer to WORK(1), but Debian's ScaLAPACK 2.2.1
// has been seen writing past it on 2 processes (PDGEHRD, PDORMHR, PDHSEQR): every query goes
// into a padded array, and the answer is taken twice, plus the routine's documented minimum.
constexpr std::size_t kQueryPadding = 64;

int local_size(int n, int block, int process, int processes) {
  const int source = 0;
  return numroc_(&n, &block, &process, &source, &processes);
}

bool any_on(MPI_Comm comm, bool local) {
  int in = local ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm);
  return out != 0;
}

}  // namespace

int workspace_size(MPI_Comm comm, const char* routine, double reported, std::int64_t minimum,
                   std::size_t entry_bytes) {
  // In doubles, which hold every candidate exactly below 2^53 and cannot wrap above it.
  const double answer = std::isfinite(reported) ? std::max(reported, 0.0) : 0.0;
  const double wanted = 2.0 * std::max(answer, static_cast<double>(minimum)) + 1024.0;
  double largest = 0.0;
  MPI_Allreduce(&wanted, &largest, 1, MPI_DOUBLE, MPI_MAX, comm);
  std::ostringstream count;
  count.precision(17);  // every integer below 2^53 in full
  count << largest;
  const std::string what =
      std::string(routine) + ": a ScaLAPACK workspace of " + count.str() + " entries";
  require(largest <= INT_MAX, what + " exceeds the int range of its length (" +
                                  std::to_string(INT_MAX) + "); use a smaller block size");
  require_allocation(what, ByteCount::array(static_cast<std::int64_t>(largest), entry_bytes));
  return static_cast<int>(largest);
}

DistributedMatrix copy_to(const DistributedMatrix& M, const ProcessGrid& grid) {
  DistributedMatrix copy(grid, M.rows(), M.cols());
  const int m = M.rows(), n = M.cols(), one = 1, context = M.grid().context();
  pdgemr2d_(&m, &n, M.local_data(), &one, &one, M.descriptor_data(), copy.local_data(), &one, &one,
            copy.descriptor_data(), &context);
  return copy;
}

Block whole(const DistributedMatrix& M) { return {0, 0, M.rows(), M.cols()}; }

void add(double alpha, const DistributedMatrix& A, Block a, bool transpose, double beta,
         DistributedMatrix& C, Block c) {
  const int ia = a.row + 1, ja = a.col + 1, ic = c.row + 1, jc = c.col + 1;
  if (transpose) {
    // pdtran: C := beta C + alpha A^T, with A m x n and C n x m.
    pdtran_(&c.rows, &c.cols, &alpha, A.local_data(), &ia, &ja, A.descriptor_data(), &beta,
            C.local_data(), &ic, &jc, C.descriptor_data());
  } else {
    pdgeadd_("N", &c.rows, &c.cols, &alpha, A.local_data(), &ia, &ja, A.descriptor_data(), &beta,
             C.local_data(), &ic, &jc, C.descriptor_data(), 1);
  }
}

void multiply(double alpha, const DistributedMatrix& A, bool transpose_a,
              const DistributedMatrix& B, bool transpose_b, double beta, DistributedMatrix& C) {
  const int m = C.rows(), n = C.cols(), k = transpose_a ? A.rows() : A.cols();
  const int one = 1;
  pdgemm_(transpose_a ? "T" : "N", transpose_b ? "T" : "N", &m, &n, &k, &alpha, A.local_data(),
          &one, &one, A.descriptor_data(), B.local_data(), &one, &one, B.descriptor_data(), &beta,
          C.local_data(), &one, &one, C.descriptor_data(), 1, 1);
}

void symmetrize(DistributedMatrix& M, DistributedMatrix& work) {
  add(1.0, M, whole(M), true, 0.0, work, whole(work));
  add(0.5, work, whole(work), false, 0.5, M, whole(M));
}

void add_to_diagonal(DistributedMatrix& M, Block b, double value) {
  auto local = M.local();
  for (int j = 0; j < M.local_cols(); ++j) {
    const int global_col = M.global_col(j) - b.col;
    if (global_col < 0 || global_col >= b.cols) continue;
    for (int i = 0; i < M.local_rows(); ++i) {
      if (M.global_row(i) - b.row == global_col && global_col < b.rows) local(i, j) += value;
    }
  }
}

double norm(const DistributedMatrix& M, Block b, char which) {
  const ProcessGrid& grid = M.grid();
  // PDLANGE's WORK: LOCc(N + offset) for '1'; none for 'F'.
  const int columns = local_size(b.cols + b.col % grid.block_size(), grid.block_size(),
                                 grid.my_col(), grid.process_cols());
  std::vector<double> work(static_cast<std::size_t>(columns) + kQueryPadding);
  const int ia = b.row + 1, ja = b.col + 1;
  const char kind[2] = {which, '\0'};
  return pdlange_(kind, &b.rows, &b.cols, M.local_data(), &ia, &ja, M.descriptor_data(),
                  work.data(), 1);
}

bool all_finite(const DistributedMatrix& M) {
  return !any_on(M.grid().communicator(), !M.local().allFinite());
}

bool invert(DistributedMatrix& M, double& log_abs_determinant) {
  const ProcessGrid& grid = M.grid();
  const int n = M.rows(), one = 1, block = grid.block_size();
  std::vector<int> pivots(static_cast<std::size_t>(M.local_rows() + block) + kQueryPadding);
  int info = 0;
  pdgetrf_(&n, &n, M.local_data(), &one, &one, M.descriptor_data(), pivots.data(), &info);
  // log|det| from the diagonal of U that this process holds.
  double local_log = 0.0;
  bool zero_pivot = info != 0;
  auto local = M.local();
  for (int j = 0; j < M.local_cols(); ++j) {
    for (int i = 0; i < M.local_rows(); ++i) {
      if (M.global_row(i) != M.global_col(j)) continue;
      const double pivot = std::abs(local(i, j));
      if (!(pivot > 0.0)) zero_pivot = true;
      local_log += std::log(pivot);
    }
  }
  if (any_on(grid.communicator(), zero_pivot)) return false;
  MPI_Allreduce(&local_log, &log_abs_determinant, 1, MPI_DOUBLE, MPI_SUM, grid.communicator());

  std::vector<double> work_query(kQueryPadding, 0.0);
  std::vector<int> iwork_query(kQueryPadding, 0);
  const int query = -1;
  pdgetri_(&n, M.local_data(), &one, &one, M.descriptor_data(), pivots.data(), work_query.data(),
           &query, iwork_query.data(), &query, &info);
  // PDGETRI's minimum: LWORK = LOCr(N) NB, LIWORK <= LOCc(N) + LOCr(N) + 2 NB (all grids).
  const std::int64_t rows = M.local_rows(), cols = M.local_cols();
  const MPI_Comm comm = grid.communicator();
  const int lwork =
      workspace_size(comm, "pdgetri", work_query[0], (rows + block) * block, sizeof(double));
  const int liwork =
      workspace_size(comm, "pdgetri", iwork_query[0], rows + cols + 2L * block, sizeof(int));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  std::vector<int> iwork(static_cast<std::size_t>(liwork));
  pdgetri_(&n, M.local_data(), &one, &one, M.descriptor_data(), pivots.data(), work.data(), &lwork,
           iwork.data(), &liwork, &info);
  return !any_on(grid.communicator(), info != 0) && all_finite(M);
}

Eigen::VectorXcd eigenvalues(const DistributedMatrix& M) {
  // pdlahqr needs square blocks of at least kMinimumBlock: a smaller block is copied onto a
  // grid of the same processes with that block.
  constexpr int kMinimumBlock = 6;
  std::optional<ProcessGrid> wider;
  if (M.grid().block_size() < kMinimumBlock)
    wider.emplace(M.grid().communicator(), M.grid().process_rows(), M.grid().process_cols(),
                  kMinimumBlock);
  const ProcessGrid& grid = wider ? *wider : M.grid();
  const int n = M.rows(), one = 1, block = grid.block_size();
  DistributedMatrix H = copy_to(M, grid);
  const int query = -1;
  int info = 0;
  std::vector<double> tau(static_cast<std::size_t>(std::max(1, H.local_cols())) + 1);
  std::vector<double> work_query(kQueryPadding, 0.0);
  pdgehrd_(&n, &one, &n, H.local_data(), &one, &one, H.descriptor_data(), tau.data(),
           work_query.data(), &query, &info);
  // PDGEHRD's minimum: NB (NB + max(LOCr, LOCc) + 1) (ScaLAPACK Users' Guide).
  const std::int64_t local_extent = std::max(H.local_rows(), H.local_cols()) + 1;
  int lwork = workspace_size(grid.communicator(), "pdgehrd", work_query[0],
                             std::int64_t{block} * (block + local_extent), sizeof(double));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  pdgehrd_(&n, &one, &n, H.local_data(), &one, &one, H.descriptor_data(), tau.data(), work.data(),
           &lwork, &info);
  require_on_all(grid.communicator(), info != 0,
                 "eigenvalues: pdgehrd failed with info = " + std::to_string(info));
  // The reflectors below the subdiagonal are not part of the Hessenberg form.
  auto local = H.local();
  for (int j = 0; j < H.local_cols(); ++j) {
    const int column = H.global_col(j);
    for (int i = 0; i < H.local_rows(); ++i)
      if (H.global_row(i) > column + 1) local(i, j) = 0.0;
  }
  // The Schur form T (wantt): its eigenvalues are those of its 1 x 1 and 2 x 2 diagonal
  // blocks, read from the three central diagonals, each entry from the one process that owns
  // it (pdlahqr's own WR, WI are local output).
  const int want_schur_form = 1, no_vectors = 0;
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  double z_unused = 0.0;
  // PDLAHQR's minimum: 3 N + max(2 max(LLD) + 2 LOCc(N), 7 ceil(N / NB) / lcm(P_r, P_c)).
  const std::int64_t minimum =
      3L * n + 2L * H.leading_dimension() + 2L * H.local_cols() + 7L * (n / block + 1);
  lwork = workspace_size(grid.communicator(), "pdlahqr", 0.0, minimum, sizeof(double));
  work.assign(static_cast<std::size_t>(lwork), 0.0);
  std::vector<int> iwork(static_cast<std::size_t>(n) + 16);
  const int ilwork = static_cast<int>(iwork.size());
  pdlahqr_(&want_schur_form, &no_vectors, &n, &one, &n, H.local_data(), H.descriptor_data(),
           wr.data(), wi.data(), &one, &n, &z_unused, H.descriptor_data(), work.data(), &lwork,
           iwork.data(), &ilwork, &info);
  if (any_on(grid.communicator(), info != 0))
    throw NumericalError("eigenvalues: pdlahqr did not converge (info = " + std::to_string(info) +
                         ")");
  // diagonals[k] = T(k, k), [n + k] = T(k + 1, k), [2n + k] = T(k, k + 1).
  std::vector<double> diagonals(3 * static_cast<std::size_t>(n), 0.0);
  const auto at = [n](int offset, int k) { return static_cast<std::size_t>(offset * n + k); };
  for (int j = 0; j < H.local_cols(); ++j) {
    const int column = H.global_col(j);
    for (int i = 0; i < H.local_rows(); ++i) {
      const int row = H.global_row(i);
      if (row == column) diagonals[at(0, row)] = local(i, j);
      if (row == column + 1) diagonals[at(1, column)] = local(i, j);
      if (row + 1 == column) diagonals[at(2, row)] = local(i, j);
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, diagonals.data(), static_cast<int>(diagonals.size()), MPI_DOUBLE,
                MPI_SUM, grid.communicator());
  Eigen::VectorXcd values(n);
  for (int k = 0; k < n; ++k) {
    if (k + 1 < n && diagonals[at(1, k)] != 0.0) {
      // The 2 x 2 block [a, b; c, d]: (a + d) / 2 +- sqrt(((a - d) / 2)^2 + b c).
      const double a = diagonals[at(0, k)], d = diagonals[at(0, k + 1)];
      const double b = diagonals[at(2, k)], c = diagonals[at(1, k)];
      const double mean = (a + d) / 2.0, half = (a - d) / 2.0;
      const double discriminant = half * half + b * c;
      const std::complex<double> root = std::sqrt(std::complex<double>(discriminant, 0.0));
      values(k) = mean + root;
      values(k + 1) = mean - root;
      ++k;
    } else {
      values(k) = diagonals[at(0, k)];
    }
  }
  return values;
}

bool least_squares(DistributedMatrix& A, DistributedMatrix& B) {
  const ProcessGrid& grid = A.grid();
  const int m = A.rows(), n = A.cols(), nrhs = B.cols(), one = 1, block = grid.block_size();
  std::vector<double> work_query(kQueryPadding, 0.0);
  const int query = -1;
  int info = 0;
  pdgels_("N", &m, &n, &nrhs, A.local_data(), &one, &one, A.descriptor_data(), B.local_data(), &one,
          &one, B.descriptor_data(), work_query.data(), &query, &info, 1);
  // PDGELS's minimum is below LTAU + (LOCr(M) + LOCc(N) + LOCc(NRHS) + 2 NB) NB.
  const std::int64_t local_extent =
      A.local_rows() + A.local_cols() + B.local_cols() + B.local_rows() + 2L * block;
  const int lwork = workspace_size(grid.communicator(), "pdgels", work_query[0],
                                   (local_extent + block) * block, sizeof(double));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  pdgels_("N", &m, &n, &nrhs, A.local_data(), &one, &one, A.descriptor_data(), B.local_data(), &one,
          &one, B.descriptor_data(), work.data(), &lwork, &info, 1);
  return !any_on(grid.communicator(), info != 0) && all_finite(B);
}

}  // namespace beamlqr::distributed::detail
