#pragma once
/// @file
/// The stiffness matrix in factored form, K = B^T B, for solvers that need the low
/// frequencies to relative accuracy (control::structural_lqr).

#include <Eigen/SparseCore>

#include "beamlqr/fem/beam_model.hpp"

namespace beamlqr::fem {

/// B (2 N_e x free DOFs) with B^T B = K: row 2e + g is sqrt(EI h / 2) N''(xi_g) on element e
/// at the two Gauss points xi_g = 1/2 -+ 1/(2 sqrt 3), which integrate the quadratic
/// (N'' . u_e)^2 exactly, so that q^T K q = |B q|^2 = int EI w''^2 (Przemieniecki 1968,
/// ch. 5). N''(xi) = (-6 + 12 xi, h (6 xi - 4), 6 - 12 xi, h (6 xi - 2)) / h^2; removed DOFs
/// are dropped. B q is the curvature of w, accurate to eps / (k h)^2 for a mode of
/// wavenumber k, where q^T K q computed from K loses eps omega_max^2 / omega^2.
[[nodiscard]] Eigen::SparseMatrix<double> stiffness_factor(const BeamModel& model);

}  // namespace beamlqr::fem
