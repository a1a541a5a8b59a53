#pragma once
/// @file
/// The continuous-time algebraic Riccati equation A^T P + P A - P G P + Q = 0 on a process
/// grid: the scaled sign function of the balanced Hamiltonian and Newton-Kleinman
/// refinement, in ScaLAPACK (Blackford et al. 1997). The distributed counterpart of
/// control::solve_care with its sign-function method.

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>

#include "beamlqr/control/care.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/distributed/distributed_matrix.hpp"
#include "beamlqr/distributed/process_grid.hpp"

namespace beamlqr::distributed {

/// Options of solve_care_distributed: control::CareOptions, with the same meaning, and the
/// sign function as the default method (the one that distributes its initial P).
///   method: SignFunction runs on the grid (the scaled sign function of the balanced
///     Hamiltonian, pdgetrf/pdgetri, the stable subspace by pdgels). Schur and Doubling run
///     on the root, on the same balanced equation (dense input only), and hand their P0 to
///     the grid; the refinement, the proof and the estimates are distributed for every method.
///   balance: dense input: computed on the root and broadcast; distributed input: the same
///     iteration on row and column sums reduced over the grid (never gathered).
///   The fallback of control::solve_care to balanced Schur does not exist here: a method that
///   finds no stabilizing solution is the answer.
struct DistributedCareOptions : control::CareOptions {
  DistributedCareOptions() { method = control::CareMethod::SignFunction; }
};

/// Solution and diagnostics: control::CareResult, the same on every process (P and gain: root
/// only), and the distributed solve's own. Starts as a failure. Every invariant of
/// control::CareResult holds: Success means P refined to the round-off floor, the closed
/// loop proved stable with stability_margin > 0, and the forward-error estimate within
/// options.max_forward_error. The proof (on the grid): sign(A - G P) = -I to the sign
/// iteration's convergence error, and the closed loop's distance to instability,
/// >= 1 / (2 * 3 ||Omega^-1||) (the power method on three Lyapunov sign solves), above its
/// rounding sqrt(n) eps (||A|| + ||G|| ||P||); closed_loop_poles from the Hessenberg form
/// (pdgehrd, pdlahqr); pole_error_bound stays NaN.
struct DistributedCareResult : control::CareResult {
  /// The solution on the grid (both overloads), exactly symmetric. (P and gain: the dense
  /// overload's P and F = R^-1 B^T P on the root, empty elsewhere.)
  std::optional<DistributedMatrix> P_distributed;
  /// The relative residual of the method's P before refinement.
  double unrefined_relative_residual = std::numeric_limits<double>::quiet_NaN();
  int lyapunov_iterations = 0;      ///< sign steps of the Newton steps' and proof's Lyapunov solves
  double sign_seconds = 0.0;        ///< wall time of the initial P (the method)
  double refinement_seconds = 0.0;  ///< wall time of the Newton steps and their residuals
  double estimate_seconds = 0.0;    ///< wall time of the stability proof and the estimates

  /// One line: method, info, residual, iterations, Newton and Lyapunov steps, estimates.
  [[nodiscard]] std::string report() const;
};

/// Stabilizing solution of A^T P + P A - P B R^-1 B^T P + Q = 0 from dense matrices on the
/// root (ignored elsewhere), computed on `grid` by control's Riccati driver
/// (control/detail/riccati_driver.hpp) over the ScaLAPACK backend: balancing as
/// control::solve_care, the initial P from options.method (by default the scaled sign
/// function of the symmetric W = J H, Byers 1987, with pdgetrf/pdgetri and the stable subspace
/// by least squares, pdgels), and Newton-Kleinman steps (Kleinman 1968) whose Lyapunov
/// equations are solved by the sign function (Roberts 1971), the stability proof and the
/// estimates. Collective.
///
/// Block size: a grid block larger than 2n, the order of the Hamiltonian (the largest matrix
/// of the solve), is clamped to 2n - the solve runs on a grid of the same processes with that
/// block, and P_distributed is copied back onto `grid`. Every block >= 2n leaves each matrix
/// whole on process (0, 0), so the result is the same; only ScaLAPACK's workspaces, which
/// grow as (LOCr + NB) NB, stay those of the matrices' size.
/// Memory: before any matrix of the solve exists, the local parts of the largest process
/// (11 n x n and 3 2n x 2n matrices, and the root's dense copies) are checked against
/// beamlqr::allocation_limit(), and each ScaLAPACK workspace before it is allocated.
/// @throws std::invalid_argument on every process: non-conforming or empty sizes,
///         non-finite entries, Q or R not symmetric, R not positive definite, bad options, a
///         workspace beyond ScaLAPACK's int length.
/// @throws beamlqr::AllocationError on every process when an estimate exceeds the limit.
/// @throws beamlqr::NumericalError on every process when the method finds no stabilizing
///         solution (a singular sign iterate, the root's Schur or doubling test), the
///         solution or its closed loop is not finite, or sign(A - G P) shows an unstable
///         closed loop.
[[nodiscard]] DistributedCareResult solve_care_distributed(
    const ProcessGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& A,
    const Eigen::Ref<const Eigen::MatrixXd>& B, const Eigen::Ref<const Eigen::MatrixXd>& Q,
    const Eigen::Ref<const Eigen::MatrixXd>& R, const DistributedCareOptions& options = {});

/// As above for A, G = B R^-1 B^T and Q already distributed on one grid (DistributedMatrix,
/// n x n each), so that no process ever holds a whole matrix; P is returned distributed only
/// (P_distributed; P and gain stay empty). A block larger than 2n is clamped as above: A, G
/// and Q are copied onto the clamped grid, P back onto theirs.
/// @throws std::invalid_argument on every process: matrices not n x n or on different grids,
///         non-finite entries, G or Q not symmetric, bad options (a method other than
///         SignFunction among them: only the sign function distributes its initial P).
/// @throws beamlqr::AllocationError, beamlqr::NumericalError as above.
[[nodiscard]] DistributedCareResult solve_care_distributed(
    const DistributedMatrix& A, const DistributedMatrix& G, const DistributedMatrix& Q,
    const DistributedCareOptions& options = {});

}  // namespace beamlqr::distributed
