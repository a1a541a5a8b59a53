#pragma once
/// @file
/// Private: the real Schur form from LAPACK's dgees (Fortran interface), optionally ordered
/// with the open-left-half-plane eigenvalues first. Never included by a public header.

#include <Eigen/Dense>

namespace beamlqr::control::detail {

/// Which eigenvalues dgees moves to the leading block.
enum class SchurOrdering { None, StableFirst };

/// Whether dgees accumulates the Schur vectors U (about half its work) or returns T alone.
enum class SchurVectors { Compute, Skip };

/// A = U T U^T with T upper quasi-triangular.
struct RealSchurForm {
  Eigen::MatrixXd schur_form;         ///< T
  Eigen::MatrixXd schur_vectors;      ///< U (orthogonal); empty with SchurVectors::Skip
  Eigen::VectorXcd eigenvalues;       ///< diagonal-block eigenvalues, in the order of T
  Eigen::Index leading_selected = 0;  ///< number of eigenvalues in the leading block (SDIM)
  /// dgees' INFO = n + 2 for StableFirst: reordering changed eigenvalues near the boundary.
  bool reordering_ill_conditioned = false;
};

/// Real Schur form by dgees. With StableFirst, eigenvalues with Re < 0 lead (SDIM of them).
/// @throws beamlqr::NumericalError if the QR algorithm fails to converge.
RealSchurForm real_schur(const Eigen::Ref<const Eigen::MatrixXd>& A, SchurOrdering ordering,
                         SchurVectors vectors = SchurVectors::Compute);

}  // namespace beamlqr::control::detail
