#pragma once
/// @file
/// Private: the Lyapunov operator Omega(X) = Ac^T X + X Ac of the closed loop Ac = A - G P0
/// at a CARE method's solution P0, kept factored for Newton-Kleinman refinement, the
/// condition estimate and the closed-loop poles. Never included by a public header.

#include <Eigen/Dense>
#include <optional>

namespace beamlqr::control::detail {

/// Closed-loop eigenvalues with a bound: each eigenvalue of the closed loop lies within
/// `error_bound` of one of `values`.
struct BoundedPoles {
  Eigen::VectorXcd values;
  double error_bound = 0.0;
};

/// Omega from a quasi-triangular T and a basis V with Ac V = V T: with Y = V^T X V the
/// equation Ac^T X + X Ac + R = 0 is T^T Y + Y T = -V^T R V, Bartels-Stewart on T (Bartels &
/// Stewart 1972). V is either the orthogonal Schur vectors of Ac, or the top block X1 of a
/// basis of the Hamiltonian's stable subspace with H X = X T, for which A X1 - G X2 = X1 T
/// makes Ac = X1 T X1^-1 at P0 = X2 X1^-1, so that the Schur method needs no factorization
/// of the closed loop.
class ClosedLoopLyapunov {
 public:
  /// Ac = U T U^T, U orthogonal.
  static ClosedLoopLyapunov orthogonal(Eigen::MatrixXd T, Eigen::MatrixXd U);
  /// Ac = V T V^-1, given V^-1 (V well conditioned: the caller checks rcond(V)).
  static ClosedLoopLyapunov similar(Eigen::MatrixXd T, Eigen::MatrixXd V,
                                    Eigen::MatrixXd V_inverse);

  /// X with Ac^T X + X Ac + R = 0 (R symmetric).
  /// @throws beamlqr::NumericalError if lambda_i + lambda_j ~ 0 for eigenvalues of T.
  [[nodiscard]] Eigen::MatrixXd solve(const Eigen::MatrixXd& R) const;
  /// X with Ac X + X Ac^T + S = 0 (S symmetric), the adjoint equation.
  [[nodiscard]] Eigen::MatrixXd solve_adjoint(const Eigen::MatrixXd& S) const;
  /// Estimate of ||Omega^-1||_F = 1/sep (lyapunov_operator_inverse_norm_estimate). Through a
  /// non-orthogonal V its iterates carry rounding errors of relative size ~ eps
  /// basis_condition()^2.
  [[nodiscard]] double inverse_norm_estimate() const;
  /// ||V||_F ||V^-1||_F, an upper bound of kappa_2(V); 1 for an orthogonal V.
  [[nodiscard]] double basis_condition() const;

  /// The eigenvalues of T as the poles of `closed_loop` (a nearby Ac1, e.g. at the refined
  /// P), with a Bauer-Fike bound, when T is block diagonal with normal blocks (the
  /// eigenvector basis): Ac1 V = V T + R gives Ac1 = V (T + V^-1 R) V^-1, so every eigenvalue
  /// of Ac1 lies within ||V^-1 R||_2 of an eigenvalue of the normal T (Bauer & Fike 1960).
  /// The bound adds the rounding of R's evaluation and doubles the whole for the rounding of
  /// V^-1 (relative error ~ eps / rcond(V) <= sqrt(eps)). Empty for any other T.
  [[nodiscard]] std::optional<BoundedPoles> bounded_poles(const Eigen::MatrixXd& closed_loop) const;

 private:
  ClosedLoopLyapunov(Eigen::MatrixXd T, Eigen::MatrixXd V,
                     std::optional<Eigen::MatrixXd> V_inverse);

  Eigen::MatrixXd schur_form_;
  Eigen::MatrixXd basis_;
  std::optional<Eigen::MatrixXd> basis_inverse_;  // empty: V orthogonal, V^-1 = V^T
};

}  // namespace beamlqr::control::detail
