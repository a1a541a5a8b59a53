#pragma once
/// @file
/// Private: the reciprocal condition numbers of selected eigenvalues of a real Schur form,
/// which bound how far rounding can have moved each computed eigenvalue. Never included by a
/// public header.

#include <Eigen/Dense>
#include <vector>

namespace beamlqr::control::detail {

/// s_k = |y^H x| for unit left and right eigenvectors y, x of the eigenvalue at diagonal
/// position k of the quasi-triangular T, for every k with selected[k] (both positions of a
/// 2 x 2 block when either is selected); NaN elsewhere (LAPACK dtrevc3 + dtrsna, JOB = 'E').
/// A computed eigenvalue of a matrix computed with backward error E lies within about
/// ||E||_F / s_k of the exact one (first order; LAPACK Users' Guide, 3rd ed., sec. 4.8.1).
/// Cost: O(n^2) flops per selected eigenvalue (one triangular back substitution per side).
/// @throws beamlqr::NumericalError if LAPACK reports a failure.
[[nodiscard]] Eigen::VectorXd eigenvalue_reciprocal_conditions(const Eigen::MatrixXd& T,
                                                               const std::vector<bool>& selected);

}  // namespace beamlqr::control::detail
