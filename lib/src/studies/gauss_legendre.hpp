#pragma once
// Gauss-Legendre rules on [-1, 1] for the studies' error norms.

#include <Eigen/Core>

namespace beamlqr::studies {

struct GaussLegendreRule {
  Eigen::VectorXd nodes;    ///< ascending
  Eigen::VectorXd weights;  ///< summing to 2
};

/// The n-point rule by Golub & Welsch (1969): the nodes are the eigenvalues of the Jacobi
/// matrix of the Legendre recurrence, the weights 2 v_0^2 from its unit eigenvectors.
/// @pre 1 <= n <= 20 (checked by the callers' specs).
GaussLegendreRule gauss_legendre_rule(int n);

}  // namespace beamlqr::studies
