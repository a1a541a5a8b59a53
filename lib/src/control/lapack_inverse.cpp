#include "lapack_inverse.hpp"

#include <cmath>
#include <vector>

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetri_(const int* n, double* a, const int* lda, const int* ipiv, double* work,
             const int* lwork, int* info);
}

namespace beamlqr::control::detail {

bool LapackInverse::operator()(Eigen::MatrixXd& matrix, double& log_abs_determinant) const {
  const int n = static_cast<int>(matrix.rows());
  std::vector<int> pivots(static_cast<std::size_t>(n));
  int info = 0;
  dgetrf_(&n, &n, matrix.data(), &n, pivots.data(), &info);
  if (info != 0) return false;
  log_abs_determinant = 0.0;
  for (int k = 0; k < n; ++k) log_abs_determinant += std::log(std::abs(matrix(k, k)));
  int lwork = -1;
  double optimal = 0.0;
  dgetri_(&n, matrix.data(), &n, pivots.data(), &optimal, &lwork, &info);
  lwork = static_cast<int>(optimal);
  std::vector<double> work(static_cast<std::size_t>(lwork > 1 ? lwork : 1));
  dgetri_(&n, matrix.data(), &n, pivots.data(), work.data(), &lwork, &info);
  return info == 0 && matrix.allFinite();
}

}  // namespace beamlqr::control::detail
