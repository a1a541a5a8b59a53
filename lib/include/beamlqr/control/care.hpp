#pragma once
/// @file
/// Continuous-time algebraic Riccati equation (CARE)
///   A^T P + P A - (P B + N) R^-1 (B^T P + N^T) + Q = 0
/// for the stabilizing solution P, with diagnostics (residual, condition, forward error).

#include <Eigen/Dense>
#include <array>
#include <limits>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::control {

/// Solution method of solve_care.
enum class CareMethod {
  /// Laub's (1979) Schur method: real Schur form of the Hamiltonian (LAPACK dgees), the
  /// stable invariant subspace [X1; X2] from the eigenvectors of its stable eigenvalues
  /// (dtrevc3) or, when those are ill conditioned, from the form reordered with the open
  /// left half-plane first (dtrsen: X = U11, U21); P = X2 X1^-1.
  Schur,
  /// Scaled matrix sign function of the Hamiltonian (Byers 1987), in its symmetric form.
  SignFunction,
  /// Structure-preserving doubling algorithm (Chu, Fan & Lin 2005) on n x n matrices after
  /// a Cayley transform of the Hamiltonian (care_doubling.hpp).
  Doubling,
};

/// Every CareMethod, in the order of the enum: the name table of to_string/parse_care_method.
inline constexpr std::array<CareMethod, 3> kCareMethods = {
    CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling};

/// "schur", "sign-function" or "doubling".
[[nodiscard]] const char* to_string(CareMethod method) noexcept;

/// Inverse of to_string(CareMethod). @throws std::invalid_argument naming the text.
[[nodiscard]] CareMethod parse_care_method(const std::string& text);

/// Whether CareResult::condition_estimate and forward_error_estimate were computed.
enum class CareEstimateStatus {
  NotRequested,      ///< CareOptions::estimate_condition = false (or the iteration limit hit)
  Estimated,         ///< both are finite estimates
  SingularOperator,  ///< the Lyapunov operator of the closed loop is singular to working
                     ///< precision in the basis the estimate uses: both are +infinity
};

/// "not-requested", "estimated" or "singular-operator".
[[nodiscard]] const char* to_string(CareEstimateStatus status) noexcept;

/// Options of solve_care; the defaults suit stiff structural models.
struct CareOptions {
  /// Schur: one real Schur form of the 2n x 2n Hamiltonian, about 25 (2n)^3 flops. The sign
  /// function costs about 2 (2n)^3 flops per step and doubling about 20 n^3 per step, so either
  /// is cheaper only when it converges in a few steps, which lightly damped structural models
  /// do not allow (scripts/bench-care measures all three); all three are equally accurate after
  /// refinement.
  CareMethod method = CareMethod::Schur;
  /// Symplectic diagonal balancing of the Hamiltonian by powers of two, which finds the
  /// energy coordinates (omega q, q') of a modal model and includes the block scaling
  /// P = c P', c = sqrt(||Q||/||G||) (SLICOT SB02MD, SCAL = 'G'). Exact: no rounding.
  bool balance = true;
  /// When the requested method or balance = false finds no stabilizing solution (a breakdown
  /// of the iteration, or a spectrum or closed loop not resolved to working precision in the
  /// unbalanced coordinates: CAREX 2.1 at eps <= 1e-10, 2.6 at 1e9, 4.1), hand the problem to
  /// the default, balanced Schur: CareResult::method then says Schur and
  /// CareResult::fallback_reason why. Off: the requested configuration's own verdict (a
  /// NumericalError or NumericalIssue) is the answer, and CareResult::method is always the
  /// method requested.
  bool fallback_to_schur = false;
  int max_iterations = 100;      ///< sign or doubling steps before info = NoConvergence
  int max_refinement_steps = 3;  ///< Newton-Kleinman steps at most
  /// Refine while the relative residual, in the caller's or in the balanced coordinates,
  /// exceeds this; a step that reduces neither is discarded and ends the refinement, a step
  /// that reduces it less than 4-fold (the round-off floor) is kept and ends it. Each step is
  /// one Lyapunov solve on the factored closed loop, about 10 n^3 flops.
  /// Refinement in working precision reduces the residual, not necessarily the forward
  /// error: once the correction is at the noise level ||Omega^-1|| eps (||Q|| + 2||A^T P|| +
  /// ||P G P||), a step can raise the forward error up to that level, which
  /// forward_error_estimate covers.
  /// The default, four unit roundoffs, is the floor of the residual's own evaluation (each
  /// of its terms carries a relative rounding error of order eps): it makes one Newton step
  /// the rule, which matters - a larger residual can leave the small entries of P (and of the
  /// gain) with errors far above eps - while a second step changes P by about one rounding.
  double refinement_target = 4.0 * std::numeric_limits<double>::epsilon();
  /// Fill condition_estimate and forward_error_estimate. The closed loop's stability is
  /// proved whatever this says.
  bool estimate_condition = true;
  /// Success requires forward_error_estimate <= this when the estimate is computed; a larger
  /// estimate gives NumericalIssue with P returned (info_detail names both numbers). The
  /// default, 0.1, is where the first-order estimate stops being an estimate (its neglected
  /// second-order term is of the order of its square); an application that needs d correct
  /// digits sets 10^-d. The ill-conditioned but correctly solved CAREX cases sit below it
  /// (their estimates: scripts/bench-carex).
  double max_forward_error = 0.1;
};

/// Solution and diagnostics. Starts as a failure (info = NumericalIssue, NaN numbers).
/// (Up to version 0.1 info was Success whenever the computed poles had Re < 0.)
struct CareResult {
  Eigen::MatrixXd P;                   ///< stabilizing solution, exactly symmetric
  Eigen::MatrixXd gain;                ///< F = R^-1 (B^T P + N^T); u = -F x
  Eigen::VectorXcd closed_loop_poles;  ///< eigenvalues of A - B F, all with Re < 0
  /// A lower bound, balanced coordinates, on the distance of the closed loop's spectrum from
  /// the imaginary axis (pole_error_bound's path: -max Re - bound) or on the closed loop's
  /// distance to instability less its rounding error (1 / (2 * 3 ||Omega^-1||) - rounding,
  /// the estimate ||Omega^-1|| taken 3-fold; rounding = sqrt(n) eps (||A|| + ||G|| ||P||),
  /// the closed loop's formation and Schur form). Positive for every P returned with
  /// Success: no P is accepted whose stability this does not prove.
  double stability_margin = std::numeric_limits<double>::quiet_NaN();
  /// Every eigenvalue of A - B F lies within this distance of one of closed_loop_poles. The
  /// Schur method on a diagonalizable stable part reports the stable Hamiltonian eigenvalues
  /// with a Bauer-Fike bound (Bauer & Fike 1960) that proves them stable, and skips the
  /// closed loop's own Schur form; NaN when the poles are the eigenvalues of the computed
  /// A - B F (LAPACK dgees, backward stable, no bound attached).
  double pole_error_bound = std::numeric_limits<double>::quiet_NaN();
  /// ||A^T P + P A - P G P + Q||_F / (||Q||_F + 2||A^T P||_F + ||P G P||_F), G = B R^-1 B^T
  /// (with N: of the equivalent equation with A - B R^-1 N^T, Q - N R^-1 N^T).
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  /// ||P0 - P0^T||_F / ||P0||_F of the method's unsymmetrized P0 (U21 U11^-1, the
  /// least-squares solution of the sign method, or the last doubling iterate before its
  /// symmetrization), before refinement.
  double symmetry_defect = std::numeric_limits<double>::quiet_NaN();
  /// First-order relative condition number of P (Kenney & Hewer 1990), estimated as in
  /// SLICOT SB02RD: sep^-1 (||Q|| + 2||A|| ||P|| + ||G|| ||P||^2) / ||P|| (Frobenius norms,
  /// balanced coordinates), with sep^-1 = ||Omega^-1||, Omega(X) = Ac^T X + X Ac.
  double condition_estimate = std::numeric_limits<double>::quiet_NaN();
  /// Estimated ||P - P_exact||_F / ||P||_F: sep^-1 (||residual|| + its rounding error)
  /// / ||P|| (SB02RD's FERR in spirit; first order, balanced coordinates).
  double forward_error_estimate = std::numeric_limits<double>::quiet_NaN();
  /// Whether the two estimates above were computed; a singular operator makes them +inf and
  /// is never a failure of the solve.
  CareEstimateStatus estimate_status = CareEstimateStatus::NotRequested;
  int iterations = 0;        ///< sign-function or doubling steps (0 for Schur)
  int refinement_steps = 0;  ///< accepted Newton-Kleinman steps
  /// Schur method: the eigenvector basis of the stable subspace was ill conditioned (close
  /// or defective stable eigenvalues), so the Schur form was reordered instead.
  bool reordered_schur_form = false;
  CareMethod method = CareMethod::Schur;  ///< the method that produced P
  /// Empty, or (only with CareOptions::fallback_to_schur) the message of the requested method
  /// or balancing, which found no stabilizing solution: P then comes from the balanced Schur
  /// method (method = Schur).
  std::string fallback_reason;
  /// Success means proven: P was refined to the round-off floor (the refinement target met,
  /// or a step gaining less than 4-fold, or a stall below sqrt(eps)), the closed loop was
  /// proved stable with stability_margin > 0, and forward_error_estimate, when estimated, is
  /// at most CareOptions::max_forward_error. NoConvergence: the iteration limit was hit (P is
  /// the last iterate). NumericalIssue: every computed closed-loop pole has Re < 0 but one of
  /// the three tests failed; P is returned, info_detail says which test and with what numbers.
  ComputationInfo info = ComputationInfo::NumericalIssue;
  std::string info_detail;  ///< empty with Success

  /// One line: method, info, residual, iterations, condition and error estimates.
  [[nodiscard]] std::string report() const;
};

/// Stabilizing solution of A^T P + P A - P B R^-1 B^T P + Q = 0 (Laub 1979; paper eq. 42).
/// First scales the equation by powers of two to near unit scale (riccati_scaling.hpp: exact,
/// and equivariant, so data scaled by 2^k anywhere in the double range give exactly the
/// scaled solution, or a NumericalError naming the precision limit when P or the gain leaves
/// the normal range). Every norm of the residual and of the tests is computed without
/// squares that could underflow or overflow (Blue's algorithm), so a zero residual is an
/// exact one. Then balances the Hamiltonian (CareOptions::balance), solves with
/// CareOptions::method, refines by Newton-Kleinman (Kleinman 1968) until the residual reaches
/// round-off, proves the closed loop stable with a margin (CareResult::stability_margin), and
/// reports the diagnostics of CareResult. Q may be indefinite: Q >= 0 (with (A, B) stabilizable and
/// (Q, A) detectable) is sufficient for a stabilizing solution, not necessary; what the solution
/// needs is a Hamiltonian without eigenvalues on the imaginary axis whose stable subspace is a
/// graph, and that is what the methods test. (Up to version 0.1 an indefinite Q was rejected.)
/// @throws std::invalid_argument on non-conforming or empty sizes, non-finite entries, Q or
///         R not symmetric, R not positive definite, or invalid options (an out-of-range
///         method among them), naming the problem and the values.
/// @throws beamlqr::NumericalError when no stabilizing solution exists to working precision,
///         the message naming the test that showed it: the Hamiltonian's stable eigenvalue
///         count, a stable eigenvalue within its rounding error bound of the imaginary axis
///         (Schur method), its stable subspace not a graph, or a closed loop with a pole
///         within its rounding error of the imaginary axis or not provably stable; also when P
///         or the gain, finite in the balanced equation, overflows in the caller's coordinates.
///         A diagnostic that cannot be computed never throws (CareResult::estimate_status).
[[nodiscard]] CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    const Eigen::Ref<const Eigen::MatrixXd>& R,
                                    const CareOptions& options = {});

/// As above with the cross term: cost integrand x^T Q x + 2 x^T N u + u^T R u, gain
/// F = R^-1 (B^T P + N^T). [Q, N; N^T, R] need not be semidefinite (as Q above).
/// @throws as solve_care; also if N is not n x m.
[[nodiscard]] CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    const Eigen::Ref<const Eigen::MatrixXd>& R,
                                    const Eigen::Ref<const Eigen::MatrixXd>& N,
                                    const CareOptions& options);

/// The relative residual of CareResult for a given P (no cross term), G = B R^-1 B^T formed
/// through the Cholesky factor of R.
/// @throws std::invalid_argument on non-conforming sizes or R not positive definite.
[[nodiscard]] double care_relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                            const Eigen::Ref<const Eigen::MatrixXd>& B,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            const Eigen::Ref<const Eigen::MatrixXd>& R,
                                            const Eigen::Ref<const Eigen::MatrixXd>& P);

}  // namespace beamlqr::control
