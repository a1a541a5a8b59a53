#pragma once
/// @file
/// LQR of a second-order structural model M q'' + C q' + K q = L u with the costs in nodal
/// form, solved in mass-normalised modal energy coordinates.

#include <Eigen/Dense>
#include <memory>

#include "beamlqr/control/care.hpp"

namespace beamlqr::control {

/// M q'' + C q' + K q = L u on n generalized coordinates.
struct StructuralSystem {
  Eigen::MatrixXd mass;       ///< M, n x n symmetric positive definite
  Eigen::MatrixXd stiffness;  ///< K, n x n symmetric positive semidefinite
  Eigen::MatrixXd damping;    ///< C, n x n symmetric PSD; empty: modal damping below
  /// zeta: C = M Phi diag(2 zeta omega) Phi^T M (used when damping is empty)
  double modal_damping_ratio = 0.0;
  Eigen::MatrixXd input;  ///< L, n x m
  /// Optional B, r x n with K = B^T B (e.g. fem::stiffness_factor: the curvature at the
  /// quadrature points). The modal solve then takes the singular values of B L^-T, whose
  /// absolute error eps omega_max leaves the low omega_i a relative error eps omega_max /
  /// omega_i instead of the eps omega_max^2 / omega_i^2 of the eigensolver on L^-1 K L^-T.
  Eigen::MatrixXd stiffness_factor;
};

/// J = int (q^T Q_q q + q'^T Q_v q' + u^T R u) dt.
struct StructuralCost {
  Eigen::MatrixXd displacement;  ///< Q_q, n x n symmetric PSD
  Eigen::MatrixXd velocity;      ///< Q_v, n x n symmetric PSD
  Eigen::MatrixXd control;       ///< R, m x m symmetric positive definite
  /// Optional W, r x n with Q_q = W^T W: Phi^T Q_q Phi is then the Gram matrix of W Phi,
  /// accurate in the low modes where Phi^T Q_q Phi loses eps ||Q_q|| (e.g. an energy cost,
  /// Q_q = a K, with W = sqrt(a) B).
  Eigen::MatrixXd displacement_factor;
};

struct StructuralLqrOptions {
  CareOptions care;             ///< for the coupled modal CARE
  bool use_closed_form = true;  ///< decoupled modal problems by the 2x2 closed form
};

struct StructuralLqrResult {
  /// P (2n x 2n) and gain [F_1, F_2] (m x 2n) on x = (q, q'), nodal; poles; diagnostics
  /// for the nodal problem. relative_residual is that of the nodal CARE with
  /// A_x = [[0, I], [-M^-1 K, -M^-1 C]], B_x = [0; M^-1 L], Q_x = blockdiag(Q_q, Q_v), evaluated
  /// without M^-1 (see structural_lqr). The closed-loop poles are invariant under the change
  /// of coordinates. condition_estimate and forward_error_estimate are those of the modal
  /// energy-coordinate CARE, the equation actually solved, in the balanced coordinates of
  /// solve_care on both paths (the closed form: exact sep over its 2x2 mode blocks): that
  /// condition governs the accuracy of P; the nodal form's own (1e12-1e16 on the beam at
  /// 40-160 elements) only measures how badly that form is scaled. Closed form:
  /// symmetry_defect = 0, iterations = refinement_steps = 0, pole_error_bound NaN, method
  /// not used; stability_margin the least -Re(pole) - 4 eps |pole| of the exact 2x2 poles,
  /// estimate_status Estimated, and info Success only with a positive margin and a nodal
  /// relative residual at most sqrt(eps) (nothing to refine; the normwise forward-error
  /// estimate over all modes is reported, not tested: it can exceed 0.1 on a decoupled
  /// problem solved mode by mode to a few eps), NumericalIssue with info_detail otherwise.
  CareResult care;
  Eigen::MatrixXd displacement_gain;  ///< F_1, m x n
  Eigen::MatrixXd velocity_gain;      ///< F_2, m x n
  Eigen::VectorXd frequencies;        ///< omega_i of (K, M), ascending, rad/s
  bool closed_form = false;           ///< the decoupled closed form was used
};

/// Optimal u = -F_1 q - F_2 q' for M q'' + C q' + K q = L u and the cost of StructuralCost,
/// without forming M^-1 K (whose nodal CARE is ill conditioned on fine meshes):
/// 1. K Phi = M Phi Omega^2, Phi^T M Phi = I (Cholesky of M, dense symmetric eigensolver:
///    Phi is M-orthonormal to round-off, which the exact decoupling and the nodal residual
///    need; the price is an absolute error ~ eps omega_max^2 in the low omega_i^2, or, with
///    a stiffness factor, an SVD of B L^-T and an absolute error ~ eps omega_max in omega_i).
///    Frequencies below the eigensolver's rounding are zero (rigid-body modes).
/// 2. Energy coordinates z = (Sigma eta, eta'), q = Phi eta, Sigma = diag(omega_i, or 1 where
///    omega_i = 0): A_z = [[0, Sigma], [-Omega^2 Sigma^-1, -Phi^T C Phi]], B_z = [0; Phi^T L],
///    Q_z = blockdiag(Sigma^-1 Phi^T Q_q Phi Sigma^-1, Phi^T Q_v Phi), R.
/// 3. When Phi^T Q_q Phi, Phi^T Q_v Phi, Phi^T C Phi and Phi^T L R^-1 L^T Phi are diagonal to
///    round-off and options.use_closed_form: each mode's 2x2 ARE in closed form, O(n);
///    otherwise solve_care(A_z, B_z, Q_z, R, options.care).
/// 4. P_x = S^T P_z S, F_x = F_z S, S = blockdiag(Sigma Phi^T M, Phi^T M) (Phi^-1 = Phi^T M).
/// Dense O(n^3) in the eigenproblem and the back transformation.
/// @throws std::invalid_argument (naming structural_lqr and the values) on non-conforming
///         or empty sizes, non-finite entries, M not SPD, K not symmetric PSD, C not
///         symmetric PSD, Q_q or Q_v not symmetric PSD, R not SPD, a negative or non-finite
///         damping ratio, or damping given both as C and as a ratio; and as solve_care on
///         invalid options.care (coupled path).
/// @throws beamlqr::NumericalError when no stabilizing solution exists (a mode neither
///         damped nor controlled, or undamped and unobserved, or a rigid-body mode without
///         control or displacement weight).
[[nodiscard]] StructuralLqrResult structural_lqr(const StructuralSystem& system,
                                                 const StructuralCost& cost,
                                                 const StructuralLqrOptions& options = {});

/// structural_lqr split in two: step 1 (the modal basis of (K, M), a dense symmetric
/// eigenproblem or SVD, ~9 n^3 flops) once per system, then steps 2-4 for each cost. A solve
/// still forms the modal weights, the nodal P and gains and the nodal residual, a few dense
/// products of order n (about 8 n^3 flops, in BLAS-3), so a sweep over control weights pays
/// for one eigenproblem.
/// solve(cost, options) returns what structural_lqr(system, cost, options) returns, bit for bit.
/// Copies share the basis (immutable); solve is const and may run concurrently.
class StructuralLqrFactorization {
 public:
  /// @throws std::invalid_argument as structural_lqr on the system's data (M, K, C, L, the
  ///   stiffness factor, the damping ratio).
  explicit StructuralLqrFactorization(StructuralSystem system);

  /// @throws as structural_lqr on the cost and the solve.
  [[nodiscard]] StructuralLqrResult solve(const StructuralCost& cost,
                                          const StructuralLqrOptions& options = {}) const;

  /// omega_i of (K, M), ascending, rad/s.
  [[nodiscard]] const Eigen::VectorXd& frequencies() const noexcept;

 private:
  struct Basis;
  std::shared_ptr<const Basis> basis_;
};

}  // namespace beamlqr::control
