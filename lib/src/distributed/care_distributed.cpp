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

#include "beamlqr/control/detail/care_equation.hpp"
#include "beamlqr/control/detail/initial_solution.hpp"
#include "beamlqr/control/detail/input_checks.hpp"
#include "beamlqr/control/detail/riccati_driver.hpp"
#include "beamlqr/control/riccati_scaling.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "dense_operations.hpp"
#include "distributed_balancing.hpp"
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
const char* const kFunction = "solve_care_distributed";

double norm_or_one(double value) { return value > 0.0 ? value : 1.0; }

// A failure of the root's dense part (input checks, a dense method), thrown on every process
// with its type: std::invalid_argument or NumericalError. Collective.
struct RootFailure {
  enum class Kind { None, InvalidArgument, Numerical };
  Kind kind = Kind::None;
  std::string message;

  void throw_on_all(MPI_Comm comm) const {
    int code = static_cast<int>(kind);
    MPI_Bcast(&code, 1, MPI_INT, 0, comm);
    if (code == static_cast<int>(Kind::None)) return;
    int length = static_cast<int>(message.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, comm);
    std::string text = message;
    text.resize(static_cast<std::size_t>(length));
    MPI_Bcast(text.data(), length, MPI_CHAR, 0, comm);
    if (code == static_cast<int>(Kind::InvalidArgument)) throw std::invalid_argument(text);
    throw NumericalError(text);
  }
};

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

[[noreturn]] void throw_no_stabilizing_solution(const std::string& detail_text) {
  control::detail::throw_no_stabilizing_solution("solve_care_distributed", detail_text);
}

// Residual of A~^T P + P A~ - P G~ P + Q~ and its relative size in the balanced and in the
// caller's coordinates (every term maps to D^-1 M D^-1), as solve_care's riccati_residual.
struct Residual {
  DistributedMatrix matrix;
  control::detail::ResidualNorms norms;
};

Residual riccati_residual(const BalancedEquation& eq, const DistributedMatrix& P) {
  const ProcessGrid& grid = P.grid();
  const int n = P.rows();
  DistributedMatrix AtP(grid, n, n), GP(grid, n, n), PGP(grid, n, n);
  multiply(1.0, eq.A, true, P, false, 0.0, AtP);
  multiply(1.0, eq.G, false, P, false, 0.0, GP);
  multiply(1.0, P, true, GP, false, 0.0, PGP);
  Residual residual{copy_of(eq.Q), {}};
  add(1.0, AtP, whole(AtP), false, 1.0, residual.matrix, whole(residual.matrix));
  add(1.0, AtP, whole(AtP), true, 1.0, residual.matrix, whole(residual.matrix));
  add(-1.0, PGP, whole(PGP), false, 1.0, residual.matrix, whole(residual.matrix));
  control::detail::ResidualNorms& norms = residual.norms;
  norms.scale =
      norm(eq.Q, whole(eq.Q), 'F') + 2.0 * norm(AtP, whole(AtP), 'F') + norm(PGP, whole(PGP), 'F');
  norms.norm = norm(residual.matrix, whole(residual.matrix), 'F');
  norms.relative_balanced = norms.norm / norm_or_one(norms.scale);
  // The caller's norms through GP as the work matrix.
  const auto inverse = [&eq](int i) { return 1.0 / eq.d(i); };
  const auto caller_norm = [&](const DistributedMatrix& M) {
    add(1.0, M, whole(M), false, 0.0, GP, whole(GP));
    scale(GP, inverse, inverse);
    return norm(GP, whole(GP), 'F');
  };
  const double scale_caller = caller_norm(eq.Q) + 2.0 * caller_norm(AtP) + caller_norm(PGP);
  norms.relative = caller_norm(residual.matrix) / norm_or_one(scale_caller);
  return residual;
}

DistributedMatrix closed_loop_of(const BalancedEquation& eq, const DistributedMatrix& P) {
  DistributedMatrix closed_loop = copy_of(eq.A);
  multiply(-1.0, eq.G, false, P, false, 1.0, closed_loop);
  return closed_loop;
}

// ||sign(F) + I||_1 of a computed sign(F) (overwritten): the sign has eigenvalues +-1 to its
// convergence error, so a defect below 1 excludes an eigenvalue +1, i.e. F is stable.
double sign_defect(DistributedMatrix& sign) {
  detail::add_to_diagonal(sign, whole(sign), 1.0);
  return norm(sign, whole(sign), '1');
}

// ||Omega^-1||_F for Omega(X) = F^T X + X F by the power method of
// control::lyapunov_operator_inverse_norm_estimate (same start, two iterations: Omega^-1,
// Omega^-*, Omega^-1), each solve a Lyapunov sign iteration (Roberts 1971) on a copy of F
// or F^T; the first solve's sign(F) gives *defect. Infinite if an iteration fails (the
// operator is singular to working precision).
double lyapunov_inverse_norm_estimate(const DistributedMatrix& closed_loop, int max_iterations,
                                      int& lyapunov_iterations, double* defect) {
  const ProcessGrid& grid = closed_loop.grid();
  const int n = closed_loop.rows();
  // Solves op(F)^T Y + Y op(F) = X in place (op(F) = F^T: the adjoint operator).
  const auto solve = [&](DistributedMatrix& X, bool adjoint, double* sign_defect_out) {
    DistributedMatrix F(grid, n, n);
    add(1.0, closed_loop, whole(closed_loop), adjoint, 0.0, F, whole(F));
    const detail::SignIteration sign = detail::lyapunov_sign_function(F, X, max_iterations);
    lyapunov_iterations += sign.iterations;
    if (sign_defect_out != nullptr) *sign_defect_out = sign_defect(F);
    return sign.info == ComputationInfo::Success;
  };
  DistributedMatrix X(grid, n, n);
  X.local().setOnes();
  detail::add_to_diagonal(X, whole(X), 1.0);
  X.local() /= norm(X, whole(X), 'F');
  if (!solve(X, false, defect)) return std::numeric_limits<double>::infinity();
  double estimate = norm(X, whole(X), 'F');
  X.local() /= estimate;
  if (!solve(X, true, nullptr)) return std::numeric_limits<double>::infinity();
  X.local() /= norm(X, whole(X), 'F');
  if (!solve(X, false, nullptr)) return std::numeric_limits<double>::infinity();
  return std::max(estimate, norm(X, whole(X), 'F'));
}

// The distributed backend of control's Riccati driver (control/detail/riccati_driver.hpp):
// DistributedMatrix, the Newton steps' Lyapunov equations and the proof's operator inverse
// by the sign function (Roberts 1971). Wall times go to `result`.
class DistributedBackend {
 public:
  using Matrix = DistributedMatrix;
  using Residual = distributed::Residual;

  DistributedBackend(const BalancedEquation& eq, int max_iterations, DistributedCareResult& result)
      : eq_(eq), max_iterations_(max_iterations), result_(result) {}

  Residual residual(const Matrix& P) {
    const double start = MPI_Wtime();
    Residual residual = riccati_residual(eq_, P);
    result_.refinement_seconds += MPI_Wtime() - start;
    return residual;
  }

  // A Newton-Kleinman step: (A~ - G~ P)^T X + X (A~ - G~ P) = -Res(P) by the Lyapunov sign
  // function, P + X, refused when the iteration fails or shows A~ - G~ P unstable.
  std::optional<Matrix> newton_candidate(const Matrix& P, const Residual& at, std::string& why) {
    const double start = MPI_Wtime();
    DistributedMatrix closed_loop = closed_loop_of(eq_, P);
    DistributedMatrix candidate = copy_of(at.matrix);
    candidate.local() *= -1.0;  // F^T X + X F = C with C = -Res.
    const detail::SignIteration lyapunov =
        detail::lyapunov_sign_function(closed_loop, candidate, max_iterations_);
    result_.lyapunov_iterations += lyapunov.iterations;
    result_.refinement_seconds += MPI_Wtime() - start;
    if (lyapunov.info != ComputationInfo::Success) {
      why = "the Newton step's Lyapunov sign iteration ended with " +
            std::string(to_string(lyapunov.info)) + " after " +
            std::to_string(lyapunov.iterations) + " steps";
      return std::nullopt;
    }
    const double defect = sign_defect(closed_loop);
    if (!(defect < 1.0)) {
      why = "the closed loop A - G P is not stable: ||sign(A - G P) + I||_1 = " +
            control::detail::to_text(defect);
      return std::nullopt;
    }
    add(1.0, P, whole(P), false, 1.0, candidate, whole(candidate));
    detail::symmetrize(candidate, closed_loop);
    return candidate;
  }

  // The closed loop F = A~ - G~ P proved stable with a margin: sign(F) = -I to its convergence
  // error (no eigenvalue in the closed right half-plane), and its distance to instability,
  // >= 1 / (2 * 3 ||Omega^-1||) (control::detail::sep_margin), above its rounding
  // sqrt(n) eps (||A~|| + ||G~|| ||P||). Its poles: eigenvalues of the Hessenberg form
  // (pdgehrd, pdlahqr). An unconverged iterate only gets its poles.
  control::detail::StabilityProof prove_stability(const Matrix& P, bool converged) {
    const double start = MPI_Wtime();
    const DistributedMatrix closed_loop = closed_loop_of(eq_, P);
    if (!detail::all_finite(closed_loop))
      throw_no_stabilizing_solution("the closed loop is not finite");
    control::detail::StabilityProof proof;
    proof.poles = detail::eigenvalues(closed_loop);
    if (converged) {
      double defect = std::numeric_limits<double>::quiet_NaN();
      const double sep_inverse = lyapunov_inverse_norm_estimate(
          closed_loop, max_iterations_, result_.lyapunov_iterations, &defect);
      if (defect >= 1.0) {
        throw_no_stabilizing_solution(
            "the closed loop A - G P is not stable: ||sign(A - G P) + I||_1 = " +
            control::detail::to_text(defect));
      }
      const double rounding = std::sqrt(static_cast<double>(P.rows())) *
                              std::numeric_limits<double>::epsilon() *
                              (norm(eq_.A, whole(eq_.A), 'F') +
                               norm(eq_.G, whole(eq_.G), 'F') * norm(P, whole(P), 'F'));
      control::detail::sep_margin(sep_inverse, rounding, proof);
    }
    result_.estimate_seconds += MPI_Wtime() - start;
    return proof;
  }

  double sep_inverse(const Matrix& P, const control::detail::StabilityProof& /*proof*/) {
    return lyapunov_inverse_norm_estimate(closed_loop_of(eq_, P), max_iterations_,
                                          result_.lyapunov_iterations, nullptr);
  }

  control::detail::EquationNorms equation_norms() const {
    return {norm(eq_.A, whole(eq_.A), 'F'), norm(eq_.G, whole(eq_.G), 'F'),
            norm(eq_.Q, whole(eq_.Q), 'F')};
  }
  static double frobenius_norm(const Matrix& P) { return norm(P, whole(P), 'F'); }

 private:
  const BalancedEquation& eq_;
  int max_iterations_;
  DistributedCareResult& result_;
};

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
  require(std::find(control::kCareMethods.begin(), control::kCareMethods.end(), options.method) !=
              control::kCareMethods.end(),
          std::string(kFunction) + ": options.method = " +
              std::to_string(static_cast<int>(options.method)) + " is not a CareMethod");
  control::detail::require_iteration_options(
      kFunction, options.max_iterations, options.max_refinement_steps, options.refinement_target);
  require(options.max_forward_error > 0.0,
          std::string(kFunction) + ": options.max_forward_error must be positive, got " +
              control::detail::to_text(options.max_forward_error));
}

// P0 of the balanced equation by the scaled sign function of the symmetric W = J H
// (Byers 1987) on the grid, its diagnostics in `result`.
ComputationInfo sign_function_solution(const BalancedEquation& eq, int max_iterations,
                                       DistributedMatrix& P, DistributedCareResult& result) {
  const ProcessGrid& grid = P.grid();
  const int n = P.rows();
  // W = J H = [-Q, -A^T; -A, G].
  DistributedMatrix W(grid, 2 * n, 2 * n);
  add(-1.0, eq.Q, whole(eq.Q), false, 0.0, W, Block{0, 0, n, n});
  add(-1.0, eq.A, whole(eq.A), true, 0.0, W, Block{0, n, n, n});
  add(-1.0, eq.A, whole(eq.A), false, 0.0, W, Block{n, 0, n, n});
  add(1.0, eq.G, whole(eq.G), false, 0.0, W, Block{n, n, n, n});
  const detail::SignIteration sign = detail::riccati_sign_function(W, max_iterations);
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
  DistributedMatrix work(grid, n, n);
  add(1.0, rhs, Block{0, 0, n, n}, false, 0.0, P, whole(P));
  add(1.0, P, whole(P), false, 0.0, work, whole(work));
  add(-1.0, P, whole(P), true, 1.0, work, whole(work));
  result.symmetry_defect = norm(work, whole(work), 'F') / norm_or_one(norm(P, whole(P), 'F'));
  return sign.info;
}

// P0 of the balanced equation from a dense method on the root (`initial`, ignored
// elsewhere), scattered, its diagnostics broadcast.
ComputationInfo root_solution(const control::detail::InitialSolution* initial, DistributedMatrix& P,
                              DistributedCareResult& result) {
  const ProcessGrid& grid = P.grid();
  int values[3] = {0, 0, 0};
  double defect = 0.0;
  if (grid.is_root()) {
    values[0] = initial->iterations;
    values[1] = static_cast<int>(initial->info);
    values[2] = initial->reordered_schur_form ? 1 : 0;
    defect = initial->symmetry_defect;
  }
  MPI_Bcast(values, 3, MPI_INT, 0, grid.communicator());
  MPI_Bcast(&defect, 1, MPI_DOUBLE, 0, grid.communicator());
  result.iterations = values[0];
  result.reordered_schur_form = values[2] != 0;
  result.symmetry_defect = defect;
  P = DistributedMatrix::scatter(grid, grid.is_root() ? initial->P : Eigen::MatrixXd());
  return static_cast<ComputationInfo>(values[1]);
}

// The solver on the caller's A, G, Q (distributed, scaled) and the replicated balancing d:
// the initial P from options.method - the sign function on the grid, or a dense method's P0
// of the same balanced equation on the root (`initial`) - then control's driver: refinement,
// stability proof, estimates and the success rule.
DistributedCareResult solve_balanced(const DistributedMatrix& A, const DistributedMatrix& G,
                                     const DistributedMatrix& Q, const Eigen::VectorXd& d,
                                     const DistributedCareOptions& options,
                                     const control::detail::InitialSolution* initial) {
  const ProcessGrid& grid = A.grid();
  const int n = A.rows();
  const auto d_of = [&d](int i) { return d(i); };
  const auto inverse = [&d](int i) { return 1.0 / d(i); };
  BalancedEquation eq{d, copy_of(A), copy_of(G), copy_of(Q)};
  scale(eq.A, inverse, d_of);
  scale(eq.G, inverse, inverse);
  scale(eq.Q, d_of, d_of);

  DistributedCareResult result;
  result.method = options.method;
  const double start = MPI_Wtime();
  DistributedMatrix P(grid, n, n), work(grid, n, n);
  const ComputationInfo method_info =
      options.method == control::CareMethod::SignFunction
          ? sign_function_solution(eq, options.max_iterations, P, result)
          : root_solution(initial, P, result);
  detail::symmetrize(P, work);
  if (!detail::all_finite(P)) throw_no_stabilizing_solution("the computed solution is not finite");
  result.sign_seconds = MPI_Wtime() - start;

  DistributedBackend backend(eq, options.max_iterations, result);
  result.unrefined_relative_residual = backend.residual(P).norms.relative;
  control::detail::finish_solution(backend, P, method_info, options, result);
  scale(P, inverse, inverse);
  result.P_distributed = std::move(P);
  return result;
}

// Throws on every process if the square M is not symmetric to the tolerance of
// control::detail::require_symmetric (symmetry_tolerance).
void require_symmetric(const DistributedMatrix& M, const char* name) {
  DistributedMatrix difference = copy_of(M);
  add(-1.0, M, whole(M), true, 1.0, difference, whole(difference));
  const double asymmetry = norm(difference, whole(difference), 'M');
  const double scale = norm(M, whole(M), 'M');
  require_on_all(M.grid().communicator(),
                 !(asymmetry <= control::detail::symmetry_tolerance(M.rows(), scale)),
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

// The solution of the scaled equation in the caller's units (as solve_care's unscale): P~
// 2^s in place, the poles and margins 2^t; a P that leaves the double range is refused on
// every process.
void unscale(const control::RiccatiScaling& scaling, DistributedCareResult& result) {
  DistributedMatrix& P = *result.P_distributed;
  P.local() = control::scaled_by_power_of_two(P.local(), scaling.solution);
  require_on_all(P.grid().communicator(), !P.local().allFinite(),
                 "solve_care_distributed: the stabilizing solution overflows the double range "
                 "in the caller's units (rescale the states, Q or R)");
  result.closed_loop_poles *= std::ldexp(1.0, scaling.time);
  result.stability_margin = std::ldexp(result.stability_margin, scaling.time);
}

void unscale(const int exponents[3], DistributedCareResult& result) {
  control::RiccatiScaling scaling;
  scaling.time = exponents[0];
  scaling.solution = exponents[1];
  unscale(scaling, result);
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
  DistributedCareResult result =
      solve_balanced(scaled_A, scaled_G, Q_symmetric, d, options, nullptr);
  unscale(scaling, result);
  return result;
}

}  // namespace

std::string DistributedCareResult::report() const {
  std::ostringstream line;
  line.precision(3);
  line << "distributed " << CareResult::report() << " (" << lyapunov_iterations
       << " Lyapunov sign steps)";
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
  control::detail::RiccatiData data;
  Eigen::VectorXd d;
  std::optional<control::detail::InitialSolution> initial;
  RootFailure failure;
  int exponents[3] = {0, 0, 0};  // time, solution, b
  Matrix scaled_A, scaled_G, scaled_Q;
  if (grid.is_root()) {
    try {
      control::detail::check_care_inputs(kFunction, A, B, Q, R, nullptr);
      const int b = control::max_exponent(B).value_or(0);
      data = control::detail::prepare_care_equation(
          kFunction, A, control::scaled_by_power_of_two(B, -b), Q,
          control::scaled_by_power_of_two(R, -2 * b), nullptr);
      const Matrix G = data.Bt.transpose() * data.Bt;
      const control::RiccatiScaling scaling = control::choose_riccati_scaling(
          control::max_exponent(A), control::max_exponent(G), control::max_exponent(Q));
      exponents[0] = scaling.time;
      exponents[1] = scaling.solution;
      exponents[2] = b;
      scaled_A = control::scaled_by_power_of_two(A, -scaling.time);
      scaled_G = control::scaled_by_power_of_two(G, scaling.solution - scaling.time);
      const Matrix Q_scaled = control::scaled_by_power_of_two(Q, -scaling.state_weight());
      scaled_Q = (Q_scaled + Q_scaled.transpose()) / 2.0;
      // The multiples of the quantum keep (s - t) / 2 an integer: Bt~ = Bt 2^((s - t) / 2).
      control::detail::RiccatiData scaled;
      scaled.A = scaled_A;
      scaled.Q = scaled_Q;
      scaled.Bt = control::scaled_by_power_of_two(data.Bt, (scaling.solution - scaling.time) / 2);
      const control::detail::BalancedEquation balanced =
          control::detail::balanced_equation(scaled, options.balance);
      d = balanced.d;
      // A dense method's P0 of the same balanced equation, on the root.
      if (options.method != control::CareMethod::SignFunction)
        initial =
            control::detail::initial_solution(options.method, balanced, options.max_iterations);
    } catch (const std::invalid_argument& error) {
      failure = {RootFailure::Kind::InvalidArgument, error.what()};
    } catch (const NumericalError& error) {
      failure = {RootFailure::Kind::Numerical, error.what()};
    }
  }
  failure.throw_on_all(comm);
  MPI_Bcast(exponents, 3, MPI_INT, 0, comm);
  if (!grid.is_root()) d.resize(n);
  MPI_Bcast(d.data(), n, MPI_DOUBLE, 0, comm);
  const DistributedMatrix A_distributed = DistributedMatrix::scatter(solve_grid, scaled_A);
  const DistributedMatrix G_distributed = DistributedMatrix::scatter(solve_grid, scaled_G);
  const DistributedMatrix Q_distributed = DistributedMatrix::scatter(solve_grid, scaled_Q);
  DistributedCareResult result = solve_balanced(A_distributed, G_distributed, Q_distributed, d,
                                                options, initial ? &*initial : nullptr);
  unscale(exponents, result);
  result.P = result.P_distributed->gather();
  if (clamped) result.P_distributed = detail::copy_to(*result.P_distributed, grid);
  // F = R^-1 B^T P = 2^-b (R 4^-b)^-1 (B 2^-b)^T P.
  if (grid.is_root())
    result.gain = control::scaled_by_power_of_two(data.cholesky.matrixU().solve(data.Bt * result.P),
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
  require_on_all(comm, options.method != control::CareMethod::SignFunction,
                 std::string(kFunction) + ": options.method = " + to_string(options.method) +
                     " needs the dense input on the root; distributed input is solved by "
                     "sign-function only");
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
