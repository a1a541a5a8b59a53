#include "gauss_legendre.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace beamlqr::studies {

GaussLegendreRule gauss_legendre_rule(int n) {
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    jacobi(k, k - 1) = jacobi(k - 1, k) = beta;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jacobi);
  GaussLegendreRule rule;
  rule.nodes = eig.eigenvalues();
  rule.weights = 2.0 * eig.eigenvectors().row(0).transpose().cwiseAbs2();
  return rule;
}

}  // namespace beamlqr::studies
