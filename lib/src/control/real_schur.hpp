#pragma once
/// @file
/// Private: the real Schur form from LAPACK's dgees (Fortran interface), its reordering with
/// the open-left-half-plane eigenvalues first (dtrsen) and the eigenvectors of those
/// (dtrevc3). Never included by a public header.

#include <Eigen/Dense>

namespace beamlqr::control::detail {

/// Whether dgees accumulates the Schur vectors U (about half its work) or returns T alone.
enum class SchurVectors { Compute, Skip };

/// A = U T U^T with T upper quasi-triangular.
struct RealSchurForm {
  Eigen::MatrixXd schur_form;         ///< T
  Eigen::MatrixXd schur_vectors;      ///< U (orthogonal); empty with SchurVectors::Skip
  Eigen::VectorXcd eigenvalues;       ///< diagonal-block eigenvalues, in the order of T
  Eigen::Index leading_selected = 0;  ///< after reorder_stable_first: eigenvalues with Re < 0
  /// dtrsen's INFO = 1: the reordering failed, T is partly reordered (close eigenvalues).
  bool reordering_ill_conditioned = false;
};

/// Real Schur form by dgees, eigenvalues in the order the QR algorithm leaves them.
/// @throws beamlqr::NumericalError if the QR algorithm fails to converge.
RealSchurForm real_schur(const Eigen::Ref<const Eigen::MatrixXd>& A,
                         SchurVectors vectors = SchurVectors::Compute);

/// Reorders the form and its vectors so that the eigenvalues with Re < 0 lead (LAPACK
/// dtrsen, what dgees' own ordering does).
/// @throws beamlqr::NumericalError if dtrsen rejects its input.
void reorder_stable_first(RealSchurForm& form);

/// Right eigenvectors of the eigenvalues with Re < 0, in real form: A X = X L, with L block
/// diagonal (1 x 1 blocks lambda, 2 x 2 blocks [a, b; -b, a] for a +- i b, columns Re v and
/// Im v), the columns of each eigenvalue scaled to unit RMS 2-norm. From T by back
/// substitution (dtrevc3), then X = U Y: O(N^2 k) for k eigenvectors, cheaper than
/// reordering the form (dtrsen) at the beam's orders.
struct StableEigenvectors {
  Eigen::MatrixXd vectors;     ///< X, N x k
  Eigen::MatrixXd block_form;  ///< L, k x k, upper quasi-triangular (block diagonal)
};
/// @throws beamlqr::NumericalError if dtrevc3 fails.
StableEigenvectors stable_eigenvectors(const RealSchurForm& form);

}  // namespace beamlqr::control::detail
