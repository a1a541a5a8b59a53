#include "beamlqr/distributed/care_distributed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "beamlqr/control/riccati_scaling.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "dense_operations.hpp"
#include "distributed_balancing.hpp"
#include "hamiltonian_balancing.hpp"  // lib/src/control: the balancing of solve_care
#include "input_checks.hpp"           // lib/src/control: its input checks
#include "scalapack.hpp"
#include "sign_function.hpp"

namespace beamlqr::distributed {
namespace {

using detail::add;
using detail::Block;
using detail::multiply;
using detail::norm;
using detail::whole;
using Matrix = Eigen::MatrixXd;

double norm_or_one(double value) { return value > 0.0 ? value : 1.0; }

// M(i, j) <- M(i, j) * row(i) * col(j) for diagonal scalings given as functions of the
// global index (local: the scalings are replicated on every process).
template <class RowFactor, class ColFactor>
void scale(DistributedMatrix& M, RowFactor row, ColFactor col) {
  auto local = M.local();
  for (int j = 0; j < M.local_cols(); ++j) {
    const double cj = col(M.global_col(j));
    for (int i = 0; i < M.local_rows(); ++i) local(i, j) *= row(M.global_row(i)) * cj;
  }
}

DistributedMatrix copy_of(const DistributedMatrix& M) {
  DistributedMatrix result(M.grid(), M.rows(), M.cols());
  add(1.0, M, whole(M), false, 0.0, result, whole(result));
  return result;
}

// The equation in the balanced coordinates x = D x~ of control::solve_care: A~ = D^-1 A D,
// G~ = D^-1 G D^-1, Q~ = D Q D, P = D^-1 P~ D^-1.
struct BalancedEquation {
  Eigen::VectorXd d;
  DistributedMatrix A, G, Q;
};

// Residual of A~^T P + P A~ - P G~ P + Q~ and its relative size in the balanced and in the
// caller's coordinates (every term maps to D^-1 M D^-1), as solve_care's riccati_residual.
struct Residual {
  DistributedMatrix matrix;
  double relative = 0.0, relative_balanced = 0.0;
  double scale_balanced = 0.0;  // ||Q~||_F + 2 ||A~^T P||_F + ||P G~ P||_F
  [[nodiscard]] double merit() const { return std::max(relative, relative_balanced); }
};

Residual riccati_residual(const BalancedEquation& eq, const DistributedMatrix& P) {
  const ProcessGrid& grid = P.grid();
  const int n = P.rows();
  DistributedMatrix AtP(grid, n, n), GP(grid, n, n), PGP(grid, n, n);
  multiply(1.0, eq.A, true, P, false, 0.0, AtP);
  multiply(1.0, eq.G, false, P, false, 0.0, GP);
  multiply(1.0, P, true, GP, false, 0.0, PGP);
  Residual residual{copy_of(eq.Q), 0.0, 0.0};
  add(1.0, AtP, whole(AtP), false, 1.0, residual.matrix, whole(residual.matrix));
  add(1.0, AtP, whole(AtP), true, 1.0, residual.matrix, whole(residual.matrix));
  add(-1.0, PGP, whole(PGP), false, 1.0, residual.matrix, whole(residual.matrix));
  const double scale_balanced =
      norm(eq.Q, whole(eq.Q), 'F') + 2.0 * norm(AtP, whole(AtP), 'F') + norm(PGP, whole(PGP), 'F');
  residual.scale_balanced = scale_balanced;
  residual.relative_balanced =
      norm(residual.matrix, whole(residual.matrix), 'F') / norm_or_one(scale_balanced);
  // The caller's norms through GP as the work matrix.
  const auto inverse = [&eq](int i) { return 1.0 / eq.d(i); };
  const auto caller_norm = [&](const DistributedMatrix& M) {
    add(1.0, M, whole(M), false, 0.0, GP, whole(GP));
    scale(GP, inverse, inverse);
    return norm(GP, whole(GP), 'F');
  };
  const double scale_caller = caller_norm(eq.Q) + 2.0 * caller_norm(AtP) + caller_norm(PGP);
  residual.relative = caller_norm(residual.matrix) / norm_or_one(scale_caller);
  return residual;
}

[[noreturn]] void throw_no_stabilizing_solution(const std::string& detail_text) {
  throw NumericalError("solve_care_distributed: no stabilizing solution: " + detail_text +
                       " (the Hamiltonian has eigenvalues on or numerically at the imaginary "
                       "axis)");
}

// A Newton-Kleinman step (Kleinman 1968): (A~ - G~ P)^T X + X (A~ - G~ P) + Res(P) = 0 by the
// Lyapunov sign function, P + X. Also tells whether sign(A~ - G~ P) = -I, i.e. whether P is
// stabilizing: the computed sign has eigenvalues +-1 to its convergence error, so
// ||sign + I||_1 < 1 excludes an eigenvalue +1.
struct NewtonStep {
  DistributedMatrix candidate;
  detail::SignIteration lyapunov;
  double sign_defect = 0.0;  // ||sign(A~ - G~ P) + I||_1
};

NewtonStep newton_step(const BalancedEquation& eq, const DistributedMatrix& P,
                       const Residual& residual, int max_iterations) {
  DistributedMatrix closed_loop = copy_of(eq.A);
  multiply(-1.0, eq.G, false, P, false, 1.0, closed_loop);
  NewtonStep step{copy_of(residual.matrix), {}, 0.0};
  // F^T X + X F = C with C = -Res.
  step.candidate.local() *= -1.0;
  step.lyapunov = detail::lyapunov_sign_function(closed_loop, step.candidate, max_iterations);
  detail::add_to_diagonal(closed_loop, whole(closed_loop), 1.0);
  step.sign_defect = norm(closed_loop, whole(closed_loop), '1');
  add(1.0, P, whole(P), false, 1.0, step.candidate, whole(step.candidate));
  detail::symmetrize(step.candidate, closed_loop);
  return step;
}

// ||Omega^-1||_F for Omega(X) = F^T X + X F, F = A~ - G~ P, by the power method of
// control::lyapunov_operator_inverse_norm_estimate (same start, two iterations: Omega^-1,
// Omega^-*, Omega^-1), each solve a Lyapunov sign iteration (Roberts 1971) on a copy of F
// or F^T. Infinite if an iteration fails (the operator is singular to working precision).
double lyapunov_inverse_norm_estimate(const BalancedEquation& eq, const DistributedMatrix& P,
                                      int max_iterations) {
  const ProcessGrid& grid = P.grid();
  const int n = P.rows();
  DistributedMatrix closed_loop = copy_of(eq.A);
  multiply(-1.0, eq.G, false, P, false, 1.0, closed_loop);
  // Solves op(F)^T Y + Y op(F) = X in place (op(F) = F^T: the adjoint operator).
  const auto solve = [&](DistributedMatrix& X, bool adjoint) {
    DistributedMatrix F(grid, n, n);
    add(1.0, closed_loop, whole(closed_loop), adjoint, 0.0, F, whole(F));
    return detail::lyapunov_sign_function(F, X, max_iterations).info == ComputationInfo::Success;
  };
  DistributedMatrix X(grid, n, n);
  X.local().setOnes();
  detail::add_to_diagonal(X, whole(X), 1.0);
  X.local() /= norm(X, whole(X), 'F');
  if (!solve(X, false)) return std::numeric_limits<double>::infinity();
  double estimate = norm(X, whole(X), 'F');
  X.local() /= estimate;
  if (!solve(X, true)) return std::numeric_limits<double>::infinity();
  X.local() /= norm(X, whole(X), 'F');
  if (!solve(X, false)) return std::numeric_limits<double>::infinity();
  return std::max(estimate, norm(X, whole(X), 'F'));
}

// condition_estimate and forward_error_estimate as solve_care defines them, in the balanced
// coordinates: kappa = ||Omega^-1|| (||Q~|| + 2 ||A~|| ||P|| + ||G~|| ||P||^2) / ||P|| and
// ||Omega^-1|| (||Res|| + (n + 4) eps scale) / ||P||.
void estimate_errors(const BalancedEquation& eq, const DistributedMatrix& P,
                     const Residual& residual, int max_iterations, DistributedCareResult& result) {
  const double sep_inverse = lyapunov_inverse_norm_estimate(eq, P, max_iterations);
  const double p_norm = norm_or_one(norm(P, whole(P), 'F'));
  const double a_norm = norm(eq.A, whole(eq.A), 'F');
  result.condition_estimate = sep_inverse *
                              (norm(eq.Q, whole(eq.Q), 'F') + 2.0 * a_norm * p_norm +
                               norm(eq.G, whole(eq.G), 'F') * p_norm * p_norm) /
                              p_norm;
  const double rounding =
      (P.rows() + 4) * std::numeric_limits<double>::epsilon() * residual.scale_balanced;
  result.forward_error_estimate =
      sep_inverse * (norm(residual.matrix, whole(residual.matrix), 'F') + rounding) / p_norm;
}

// The grid of the solve when `grid`'s block exceeds 2n, the order of the Hamiltonian's W, the
// largest matrix of the solve: the same processes with block 2n. Both leave every matrix
// whole on process (0, 0), so the layout and the arithmetic are the same, but ScaLAPACK sizes
// its workspaces by the block, (LOCr + NB) NB, 10^12 doubles for NB = 10^6. Collective.
std::optional<ProcessGrid> clamped_grid(const ProcessGrid& grid, int n) {
  std::optional<ProcessGrid> clamped;
  if (grid.block_size() > 2 * n)
    clamped.emplace(grid.communicator(), grid.process_rows(), grid.process_cols(), 2 * n);
  return clamped;
}

// Refuses, on every process together, a solve whose matrices exceed the allocation limit on
// the process that holds the most: its local parts (numroc) of at most 11 n x n matrices (the
// caller's A, G, Q, their copies on a clamped grid, the symmetrized Q and its work matrix, the
// balanced copies) and of W with the sign iteration's two more copies of it, plus
// `root_dense_doubles` on the root (the dense overload's prepared copies). Collective.
void require_solve_memory(const ProcessGrid& grid, int n, std::int64_t root_dense_doubles) {
  const auto local = [&grid](int rows, int cols) {
    const int block = grid.block_size(), source = 0;
    const int my_row = grid.my_row(), my_col = grid.my_col();
    const int process_rows = grid.process_rows(), process_cols = grid.process_cols();
    const std::int64_t local_rows = numroc_(&rows, &block, &my_row, &source, &process_rows);
    const std::int64_t local_cols = numroc_(&cols, &block, &my_col, &source, &process_cols);
    return ByteCount::dense_matrix(std::max<std::int64_t>(1, local_rows),
                                   std::max<std::int64_t>(1, local_cols));
  };
  constexpr std::uint64_t kSquareMatrices = 11, kHamiltonianCopies = 3;
  const ByteCount own = kSquareMatrices * local(n, n) + kHamiltonianCopies * local(2 * n, 2 * n) +
                        ByteCount::doubles(grid.is_root() ? root_dense_doubles : 0);
  // The largest process's estimate, the same on every process (saturated counts stay so).
  const unsigned long long mine = own.bytes();
  unsigned long long largest = 0;
  MPI_Allreduce(&mine, &largest, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, grid.communicator());
  require_allocation("solve_care_distributed: n = " + std::to_string(n) + " on a " +
                         std::to_string(grid.process_rows()) + " x " +
                         std::to_string(grid.process_cols()) + " grid, block " +
                         std::to_string(grid.block_size()) +
                         " (the local parts of the largest process)",
                     ByteCount(largest));
}

void check_options(const DistributedCareOptions& options) {
  control::detail::require_iteration_options("solve_care_distributed", options.max_iterations,
                                             options.max_refinement_steps,
                                             options.refinement_target);
}

// The solver on the caller's A, G, Q (distributed) and the replicated balancing d.
DistributedCareResult solve_balanced(const DistributedMatrix& A, const DistributedMatrix& G,
                                     const DistributedMatrix& Q, const Eigen::VectorXd& d,
                                     const DistributedCareOptions& options) {
  const ProcessGrid& grid = A.grid();
  const int n = A.rows();
  const auto d_of = [&d](int i) { return d(i); };
  const auto inverse = [&d](int i) { return 1.0 / d(i); };
  BalancedEquation eq{d, copy_of(A), copy_of(G), copy_of(Q)};
  scale(eq.A, inverse, d_of);
  scale(eq.G, inverse, inverse);
  scale(eq.Q, d_of, d_of);

  DistributedCareResult result;
  const double sign_start = MPI_Wtime();
  // W = J H = [-Q, -A^T; -A, G].
  DistributedMatrix W(grid, 2 * n, 2 * n);
  add(-1.0, eq.Q, whole(eq.Q), false, 0.0, W, Block{0, 0, n, n});
  add(-1.0, eq.A, whole(eq.A), true, 0.0, W, Block{0, n, n, n});
  add(-1.0, eq.A, whole(eq.A), false, 0.0, W, Block{n, 0, n, n});
  add(1.0, eq.G, whole(eq.G), false, 0.0, W, Block{n, n, n, n});
  const detail::SignIteration sign = detail::riccati_sign_function(W, options.max_iterations);
  result.iterations = sign.iterations;
  if (sign.info == ComputationInfo::NumericalIssue) {
    throw_no_stabilizing_solution("the sign-function iterate became singular after " +
                                  std::to_string(sign.iterations) + " steps");
  }
  // Z = J^T W = [-W21, -W22; W11, W12]; (Z + I)[I; P] = 0: the least-squares solution of
  // [-W22; W12 + I] P = [W21 - I; -W11] (care_sign_function.hpp).
  DistributedMatrix lhs(grid, 2 * n, n), rhs(grid, 2 * n, n);
  add(-1.0, W, Block{n, n, n, n}, false, 0.0, lhs, Block{0, 0, n, n});
  add(1.0, W, Block{0, n, n, n}, false, 0.0, lhs, Block{n, 0, n, n});
  detail::add_to_diagonal(lhs, Block{n, 0, n, n}, 1.0);
  add(1.0, W, Block{n, 0, n, n}, false, 0.0, rhs, Block{0, 0, n, n});
  detail::add_to_diagonal(rhs, Block{0, 0, n, n}, -1.0);
  add(-1.0, W, Block{0, 0, n, n}, false, 0.0, rhs, Block{n, 0, n, n});
  if (!detail::least_squares(lhs, rhs)) {
    throw_no_stabilizing_solution("the stable invariant subspace is not a graph (pdgels failed)");
  }
  DistributedMatrix P(grid, n, n), work(grid, n, n);
  add(1.0, rhs, Block{0, 0, n, n}, false, 0.0, P, whole(P));
  add(1.0, P, whole(P), false, 0.0, work, whole(work));
  add(-1.0, P, whole(P), true, 1.0, work, whole(work));
  result.symmetry_defect = norm(work, whole(work), 'F') / norm_or_one(norm(P, whole(P), 'F'));
  detail::symmetrize(P, work);
  if (!detail::all_finite(P)) throw_no_stabilizing_solution("the computed solution is not finite");
  result.sign_seconds = MPI_Wtime() - sign_start;

  const double refinement_start = MPI_Wtime();
  Residual residual = riccati_residual(eq, P);
  result.unrefined_relative_residual = residual.relative;
  result.info = sign.info;
  // An unconverged iterate is returned as it is (as solve_care does): refining it would hide
  // the iteration limit.
  const bool converged = sign.info == ComputationInfo::Success;
  for (int step = 0; converged && step < options.max_refinement_steps &&
                     (step == 0 || residual.merit() > options.refinement_target);
       ++step) {
    NewtonStep newton = newton_step(eq, P, residual, options.max_iterations);
    result.lyapunov_iterations += newton.lyapunov.iterations;
    if (newton.lyapunov.info != ComputationInfo::Success) {
      result.info = ComputationInfo::NumericalIssue;
      result.info_detail = "the Newton step's Lyapunov sign iteration ended with " +
                           std::string(to_string(newton.lyapunov.info)) + " after " +
                           std::to_string(newton.lyapunov.iterations) + " steps";
      break;
    }
    if (!(newton.sign_defect < 1.0)) {
      result.info = ComputationInfo::NumericalIssue;
      result.info_detail = "the closed loop A - G P is not stable: ||sign(A - G P) + I||_1 = " +
                           control::detail::to_text(newton.sign_defect);
      break;
    }
    Residual candidate_residual = riccati_residual(eq, newton.candidate);
    // solve_care's rule: keep a step that reduces the residual; one that gains less than a
    // factor of 4 has reached the round-off floor and ends the refinement.
    if (!(candidate_residual.merit() < residual.merit())) break;
    const bool at_floor = candidate_residual.merit() > 0.25 * residual.merit();
    P = std::move(newton.candidate);
    residual = std::move(candidate_residual);
    ++result.refinement_steps;
    if (at_floor) break;
  }
  result.refinement_seconds = MPI_Wtime() - refinement_start;
  result.relative_residual = residual.relative;
  if (options.estimate_condition && result.info == ComputationInfo::Success) {
    const double estimate_start = MPI_Wtime();
    estimate_errors(eq, P, residual, options.max_iterations, result);
    result.estimate_seconds = MPI_Wtime() - estimate_start;
  }
  scale(P, inverse, inverse);
  result.P_distributed = std::move(P);
  return result;
}

// Root-side checks and preparation of the dense input: Bt = L^-1 B^T (R = L L^T) and the
// balancing d, as control::solve_care prepares them.
struct DenseEquation {
  Matrix Bt, G;
  Eigen::LLT<Matrix> cholesky;
  Eigen::VectorXd d;
};

DenseEquation prepare_on_root(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& B,
                              const Eigen::Ref<const Matrix>& Q, const Eigen::Ref<const Matrix>& R,
                              bool balance) {
  const std::string where = "solve_care_distributed";
  const Eigen::Index n = A.rows(), m = B.cols();
  using control::detail::size_text;
  require(n > 0 && A.cols() == n, where + ": A must be square and non-empty, got " + size_text(A));
  require(B.rows() == n && m > 0, where + ": B must have " + std::to_string(n) +
                                      " rows and at least one column, got " + size_text(B));
  require(Q.rows() == n && Q.cols() == n,
          where + ": Q must be " + size_text(A) + ", got " + size_text(Q));
  require(R.rows() == m && R.cols() == m, where + ": R must be " + std::to_string(m) + " x " +
                                              std::to_string(m) + ", got " + size_text(R));
  require(A.allFinite() && B.allFinite() && Q.allFinite() && R.allFinite(),
          where + ": A, B, Q or R has non-finite entries");
  control::detail::require_symmetric(where, "Q", Q);
  control::detail::require_symmetric(where, "R", R);
  DenseEquation eq;
  const Matrix R_symmetric = (R + R.transpose()) / 2.0;
  eq.cholesky.compute(R_symmetric);
  require(control::detail::positive_definite(eq.cholesky, R_symmetric),
          where + ": R is not positive definite");
  eq.Bt = eq.cholesky.matrixL().solve(B.transpose());
  eq.G = eq.Bt.transpose() * eq.Bt;
  const Matrix Q_symmetric = (Q + Q.transpose()) / 2.0;
  eq.d = balance ? control::detail::balance_hamiltonian(A, eq.Bt, Q_symmetric)
                 : Eigen::VectorXd::Ones(n);
  return eq;
}

// Throws on every process if the square M is not symmetric to the tolerance of
// control::detail::require_symmetric, 4 (n + 4) eps max |M|.
void require_symmetric(const DistributedMatrix& M, const char* name) {
  DistributedMatrix difference = copy_of(M);
  add(-1.0, M, whole(M), true, 1.0, difference, whole(difference));
  const double asymmetry = norm(difference, whole(difference), 'M');
  const double scale = norm(M, whole(M), 'M');
  const double tolerance = 4.0 * (M.rows() + 4) * std::numeric_limits<double>::epsilon() * scale;
  require_on_all(M.grid().communicator(), !(asymmetry <= tolerance),
                 std::string("solve_care_distributed: ") + name +
                     " is not symmetric (max |M - M^T| = " + control::detail::to_text(asymmetry) +
                     ", max |M| = " + control::detail::to_text(scale) + ")");
}

// The binary exponent of a max |M| (std::ilogb), empty for zero.
std::optional<int> exponent_of(double largest) {
  if (!(largest > 0.0)) return std::nullopt;
  return std::ilogb(largest);
}

// M 2^exponent, exact while the entries stay normal (each process scales its own part).
DistributedMatrix scaled_copy(const DistributedMatrix& M, int exponent) {
  DistributedMatrix scaled = copy_of(M);
  scaled.local() = control::scaled_by_power_of_two(scaled.local(), exponent);
  return scaled;
}

// P~ 2^exponent in place, and the refusal of a P that leaves the double range, on every
// process.
void unscale(int exponent, DistributedMatrix& P) {
  P.local() = control::scaled_by_power_of_two(P.local(), exponent);
  require_on_all(P.grid().communicator(), !P.local().allFinite(),
                 "solve_care_distributed: the stabilizing solution overflows the double range "
                 "in the caller's units (rescale the states, Q or R)");
}

// The distributed-input solve once the sizes and the grid are settled.
DistributedCareResult solve_distributed_input(const DistributedMatrix& A,
                                              const DistributedMatrix& G,
                                              const DistributedMatrix& Q,
                                              const DistributedCareOptions& options) {
  const ProcessGrid& grid = A.grid();
  const int n = A.rows();
  require_symmetric(G, "G");
  require_symmetric(Q, "Q");
  // The exact power-of-two scaling of control::solve_care (riccati_scaling.hpp) from the
  // global max |A|, |G|, |Q|: A 2^-t, G 2^(s - t), Q 2^-(t + s), P = 2^s P~.
  const control::RiccatiScaling scaling = control::choose_riccati_scaling(
      exponent_of(norm(A, whole(A), 'M')), exponent_of(norm(G, whole(G), 'M')),
      exponent_of(norm(Q, whole(Q), 'M')));
  const DistributedMatrix scaled_A = scaled_copy(A, -scaling.time);
  const DistributedMatrix scaled_G = scaled_copy(G, scaling.solution - scaling.time);
  DistributedMatrix Q_symmetric = scaled_copy(Q, -scaling.state_weight());
  DistributedMatrix work(grid, n, n);
  detail::symmetrize(Q_symmetric, work);
  // control::solve_care's balancing from distributed row and column sums, as the dense
  // overload computes it on the root from (Q + Q^T) / 2.
  const Eigen::VectorXd d = options.balance
                                ? detail::balance_hamiltonian(scaled_A, scaled_G, Q_symmetric)
                                : Eigen::VectorXd::Ones(n);
  DistributedCareResult result = solve_balanced(scaled_A, scaled_G, Q_symmetric, d, options);
  unscale(scaling.solution, *result.P_distributed);
  return result;
}

}  // namespace

std::string DistributedCareResult::report() const {
  std::ostringstream line;
  line.precision(3);
  line << "distributed CARE sign-function: " << to_string(info) << ", relative residual "
       << relative_residual << ", " << iterations << " iterations, " << refinement_steps
       << " Newton steps (" << lyapunov_iterations << " Lyapunov sign steps)";
  if (!std::isnan(condition_estimate)) {
    line << ", condition ~ " << condition_estimate << ", forward error ~ "
         << forward_error_estimate;
  }
  if (!info_detail.empty()) line << ": " << info_detail;
  return line.str();
}

DistributedCareResult solve_care_distributed(const ProcessGrid& grid,
                                             const Eigen::Ref<const Matrix>& A,
                                             const Eigen::Ref<const Matrix>& B,
                                             const Eigen::Ref<const Matrix>& Q,
                                             const Eigen::Ref<const Matrix>& R,
                                             const DistributedCareOptions& options) {
  check_options(options);
  const MPI_Comm comm = grid.communicator();
  // The sizes first, for the memory check before anything of their size exists.
  int sizes[2] = {grid.is_root() ? static_cast<int>(A.rows()) : 0,
                  grid.is_root() ? static_cast<int>(B.cols()) : 0};
  MPI_Bcast(sizes, 2, MPI_INT, 0, comm);
  const int n = sizes[0];
  const std::int64_t m = sizes[1];
  const std::optional<ProcessGrid> clamped = n > 0 ? clamped_grid(grid, n) : std::nullopt;
  const ProcessGrid& solve_grid = clamped ? *clamped : grid;
  // On the root: Bt, the gain (m x n each), G, (Q + Q^T) / 2, the gathered P (n x n each) and
  // the Cholesky factor of R.
  if (n > 0) require_solve_memory(solve_grid, n, 2 * m * n + 3 * std::int64_t{n} * n + m * m);
  // On the root: B 2^-b and R 4^-b (b the exponent of max |B|) leave G = B R^-1 B^T exactly
  // as it is while keeping its factors in range; then the scaling of the distributed-input
  // overload from max |A|, |G|, |Q| (so that both overloads solve bit-identical equations).
  DenseEquation eq;
  std::string failure;
  int exponents[3] = {0, 0, 0};  // time, solution, b
  Matrix scaled_A, scaled_G, scaled_Q;
  if (grid.is_root()) {
    try {
      const int b = A.allFinite() && B.allFinite() ? control::max_exponent(B).value_or(0) : 0;
      eq = prepare_on_root(A, control::scaled_by_power_of_two(B, -b), Q,
                           control::scaled_by_power_of_two(R, -2 * b), false);
      const control::RiccatiScaling scaling = control::choose_riccati_scaling(
          control::max_exponent(A), control::max_exponent(eq.G), control::max_exponent(Q));
      exponents[0] = scaling.time;
      exponents[1] = scaling.solution;
      exponents[2] = b;
      scaled_A = control::scaled_by_power_of_two(A, -scaling.time);
      scaled_G = control::scaled_by_power_of_two(eq.G, scaling.solution - scaling.time);
      const Matrix Q_scaled = control::scaled_by_power_of_two(Q, -scaling.state_weight());
      scaled_Q = (Q_scaled + Q_scaled.transpose()) / 2.0;
      // The multiples of the quantum keep (s - t) / 2 an integer: Bt~ = Bt 2^((s - t) / 2).
      eq.d =
          options.balance
              ? control::detail::balance_hamiltonian(
                    scaled_A,
                    control::scaled_by_power_of_two(eq.Bt, (scaling.solution - scaling.time) / 2),
                    scaled_Q)
              : Eigen::VectorXd::Ones(n);
    } catch (const std::invalid_argument& error) {
      failure = error.what();
    }
  }
  require_on_all(comm, !failure.empty(), failure);
  MPI_Bcast(exponents, 3, MPI_INT, 0, comm);
  if (!grid.is_root()) eq.d.resize(n);
  MPI_Bcast(eq.d.data(), n, MPI_DOUBLE, 0, comm);
  const DistributedMatrix A_distributed = DistributedMatrix::scatter(solve_grid, scaled_A);
  const DistributedMatrix G_distributed = DistributedMatrix::scatter(solve_grid, scaled_G);
  const DistributedMatrix Q_distributed = DistributedMatrix::scatter(solve_grid, scaled_Q);
  DistributedCareResult result =
      solve_balanced(A_distributed, G_distributed, Q_distributed, eq.d, options);
  unscale(exponents[1], *result.P_distributed);
  result.P = result.P_distributed->gather();
  if (clamped) result.P_distributed = detail::copy_to(*result.P_distributed, grid);
  // F = R^-1 B^T P = 2^-b (R 4^-b)^-1 (B 2^-b)^T P.
  if (grid.is_root())
    result.gain = control::scaled_by_power_of_two(eq.cholesky.matrixU().solve(eq.Bt * result.P),
                                                  -exponents[2]);
  return result;
}

DistributedCareResult solve_care_distributed(const DistributedMatrix& A, const DistributedMatrix& G,
                                             const DistributedMatrix& Q,
                                             const DistributedCareOptions& options) {
  check_options(options);
  const ProcessGrid& grid = A.grid();
  const MPI_Comm comm = grid.communicator();
  const int n = A.rows();
  require_on_all(comm, &G.grid() != &grid || &Q.grid() != &grid,
                 "solve_care_distributed: A, G and Q must be distributed on the same grid");
  const auto size_text = [](const DistributedMatrix& M) {
    return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
  };
  require_on_all(comm,
                 A.cols() != n || G.rows() != n || G.cols() != n || Q.rows() != n || Q.cols() != n,
                 "solve_care_distributed: A, G and Q must be n x n, got " + size_text(A) + ", " +
                     size_text(G) + " and " + size_text(Q));
  require_on_all(comm, !detail::all_finite(A) || !detail::all_finite(G) || !detail::all_finite(Q),
                 "solve_care_distributed: A, G or Q has non-finite entries");
  const std::optional<ProcessGrid> clamped = clamped_grid(grid, n);
  require_solve_memory(clamped ? *clamped : grid, n, 0);
  if (!clamped) return solve_distributed_input(A, G, Q, options);
  DistributedCareResult result =
      solve_distributed_input(detail::copy_to(A, *clamped), detail::copy_to(G, *clamped),
                              detail::copy_to(Q, *clamped), options);
  result.P_distributed = detail::copy_to(*result.P_distributed, grid);
  return result;
}

}  // namespace beamlqr::distributed
