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

#include "beamlqr/core/error.hpp"
#include "beamlqr/distributed/distributed_matrix.hpp"
#include "beamlqr/distributed/process_grid.hpp"

namespace beamlqr::distributed {

/// Options of solve_care_distributed (the same meaning as in control::CareOptions).
struct DistributedCareOptions {
  /// The symplectic diagonal balancing of control::solve_care (powers of two, exact). Dense
  /// input: computed on the root and broadcast. Distributed input: the same iteration on
  /// row and column sums reduced over the grid (the matrices are never gathered).
  bool balance = true;
  int max_iterations = 100;  ///< sign steps before info = NoConvergence
  /// Newton-Kleinman steps at most. When >= 1 the first is always taken, whatever the
  /// residual: its Lyapunov iteration is also the test that P is stabilizing.
  int max_refinement_steps = 3;
  /// Refine while the relative residual (caller's or balanced coordinates) exceeds this;
  /// the acceptance rule of control::solve_care.
  double refinement_target = 4.0 * std::numeric_limits<double>::epsilon();
  /// Estimate the condition and the forward error as control::solve_care does: three more
  /// Lyapunov sign iterations (each about a Newton step's), so off unless asked for.
  bool estimate_condition = false;
};

/// Solution and diagnostics, the same on every process (P and gain: root only). Starts as a
/// failure.
struct DistributedCareResult {
  Eigen::MatrixXd P;     ///< the dense overload: the solution on the root, empty elsewhere
  Eigen::MatrixXd gain;  ///< the dense overload: F = R^-1 B^T P on the root, empty elsewhere
  /// The solution on the grid (both overloads), exactly symmetric.
  std::optional<DistributedMatrix> P_distributed;
  /// ||A^T P + P A - P G P + Q||_F / (||Q||_F + 2||A^T P||_F + ||P G P||_F), the definition
  /// of control::CareResult, in the caller's coordinates.
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  /// The same for the sign method's P before refinement.
  double unrefined_relative_residual = std::numeric_limits<double>::quiet_NaN();
  /// ||P0 - P0^T||_F / ||P0||_F of the least-squares P0, before symmetrization.
  double symmetry_defect = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;               ///< sign steps on the Hamiltonian
  int refinement_steps = 0;         ///< accepted Newton-Kleinman steps
  int lyapunov_iterations = 0;      ///< sign steps of the Newton steps' Lyapunov equations
  double sign_seconds = 0.0;        ///< wall time of the Hamiltonian's sign iteration
  double refinement_seconds = 0.0;  ///< wall time of the Newton steps and their residuals
  /// With options.estimate_condition and Success: control::CareResult's estimates, through
  /// ||Omega^-1||_F of the closed loop at the returned P (the power method of
  /// control::lyapunov_operator_inverse_norm_estimate on Lyapunov sign solves); NaN
  /// otherwise, +inf if the Lyapunov operator is singular to working precision.
  double condition_estimate = std::numeric_limits<double>::quiet_NaN();
  double forward_error_estimate = std::numeric_limits<double>::quiet_NaN();
  double estimate_seconds = 0.0;  ///< wall time of the estimates
  /// Success; NoConvergence: the sign iteration hit max_iterations (P is from the last
  /// iterate, unrefined); NumericalIssue: the closed loop's sign, from the Newton step's
  /// Lyapunov iteration, is not -I (P not proved stabilizing) or that iteration did not
  /// converge (info_detail says which).
  ComputationInfo info = ComputationInfo::NumericalIssue;
  std::string info_detail;  ///< empty with Success

  /// One line: info, residual, iterations, Newton steps.
  [[nodiscard]] std::string report() const;
};

/// Stabilizing solution of A^T P + P A - P B R^-1 B^T P + Q = 0 from dense matrices on the
/// root (ignored elsewhere), computed on `grid`: balancing as control::solve_care, the scaled
/// sign function of the symmetric W = J H (Byers 1987) with pdgetrf/pdgetri, the stable
/// subspace by least squares (pdgels), and Newton-Kleinman steps (Kleinman 1968) whose
/// Lyapunov equations are solved by the sign function (Roberts 1971). Collective.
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
/// @throws beamlqr::NumericalError on every process when a sign iterate is singular or the
///         solution is not finite (no stabilizing solution to working precision).
[[nodiscard]] DistributedCareResult solve_care_distributed(
    const ProcessGrid& grid, const Eigen::Ref<const Eigen::MatrixXd>& A,
    const Eigen::Ref<const Eigen::MatrixXd>& B, const Eigen::Ref<const Eigen::MatrixXd>& Q,
    const Eigen::Ref<const Eigen::MatrixXd>& R, const DistributedCareOptions& options = {});

/// As above for A, G = B R^-1 B^T and Q already distributed on one grid (DistributedMatrix,
/// n x n each), so that no process ever holds a whole matrix; P is returned distributed only
/// (P_distributed; P and gain stay empty). A block larger than 2n is clamped as above: A, G
/// and Q are copied onto the clamped grid, P back onto theirs.
/// @throws std::invalid_argument on every process: matrices not n x n or on different grids,
///         non-finite entries, G or Q not symmetric, bad options.
/// @throws beamlqr::AllocationError, beamlqr::NumericalError as above.
[[nodiscard]] DistributedCareResult solve_care_distributed(
    const DistributedMatrix& A, const DistributedMatrix& G, const DistributedMatrix& Q,
    const DistributedCareOptions& options = {});

}  // namespace beamlqr::distributed
