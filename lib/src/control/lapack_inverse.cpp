#include "lapack_inverse.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetri_(const int* n, double* a, const int* lda, const int* ipiv, double* work,
             const int* lwork, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_length);
void dgecon_(const char* norm, const int* n, const double* a, const int* lda, const double* anorm,
             double* rcond, double* work, int* iwork, int* info, std::size_t norm_length);
}

namespace beamlqr::control::detail {

namespace {

// LU factors of `matrix` in place and log|det| from the pivots; false on a zero pivot.
bool factor_with_log_determinant(Eigen::MatrixXd& matrix, std::vector<int>& pivots,
                                 double& log_abs_determinant) {
  const int n = static_cast<int>(matrix.rows());
  pivots.resize(static_cast<std::size_t>(n));
  int info = 0;
  dgetrf_(&n, &n, matrix.data(), &n, pivots.data(), &info);
  if (info != 0) return false;
  log_abs_determinant = 0.0;
  for (int k = 0; k < n; ++k) log_abs_determinant += std::log(std::abs(matrix(k, k)));
  return true;
}

// Replaces the LU factors of a matrix (from dgetrf) by its inverse; false on failure.
bool invert_factored(Eigen::MatrixXd& factors, const std::vector<int>& pivots) {
  const int n = static_cast<int>(factors.rows());
  int info = 0, lwork = -1;
  double optimal = 0.0;
  dgetri_(&n, factors.data(), &n, pivots.data(), &optimal, &lwork, &info);
  lwork = static_cast<int>(optimal);
  std::vector<double> work(static_cast<std::size_t>(lwork > 1 ? lwork : 1));
  dgetri_(&n, factors.data(), &n, pivots.data(), work.data(), &lwork, &info);
  return info == 0 && factors.allFinite();
}

// Reciprocal 1-norm condition estimate from the LU factors and ||M||_1; 0 on failure.
double reciprocal_condition(const Eigen::MatrixXd& factors, double one_norm) {
  const int n = static_cast<int>(factors.rows());
  std::vector<double> work(4 * static_cast<std::size_t>(n));
  std::vector<int> iwork(static_cast<std::size_t>(n));
  double rcond = 0.0;
  int info = 0;
  dgecon_("1", &n, factors.data(), &n, &one_norm, &rcond, work.data(), iwork.data(), &info, 1);
  return info == 0 ? rcond : 0.0;
}

}  // namespace

bool LapackInverse::operator()(Eigen::MatrixXd& matrix, double& log_abs_determinant) const {
  std::vector<int> pivots;
  if (!factor_with_log_determinant(matrix, pivots, log_abs_determinant)) return false;
  return invert_factored(matrix, pivots);
}

std::optional<Eigen::MatrixXd> inverse_if_conditioned(const Eigen::MatrixXd& matrix,
                                                      double min_rcond, double* rcond) {
  const int n = static_cast<int>(matrix.rows());
  const double one_norm = matrix.cwiseAbs().colwise().sum().maxCoeff();
  Eigen::MatrixXd factors = matrix;
  std::vector<int> pivots(static_cast<std::size_t>(n));
  int info = 0;
  dgetrf_(&n, &n, factors.data(), &n, pivots.data(), &info);
  *rcond = info == 0 ? reciprocal_condition(factors, one_norm) : 0.0;
  if (!(*rcond > min_rcond) || !invert_factored(factors, pivots)) return std::nullopt;
  return factors;
}

bool LapackDoublingKernels::solve(Eigen::MatrixXd& matrix, Eigen::MatrixXd& rhs) const {
  const int n = static_cast<int>(matrix.rows());
  const int columns = static_cast<int>(rhs.cols());
  const double one_norm = matrix.cwiseAbs().colwise().sum().maxCoeff();
  std::vector<int> pivots(static_cast<std::size_t>(n));
  int info = 0;
  dgetrf_(&n, &n, matrix.data(), &n, pivots.data(), &info);
  if (info != 0) return false;
  const double rcond = reciprocal_condition(matrix, one_norm);
  if (!(rcond > std::numeric_limits<double>::epsilon())) return false;
  dgetrs_("N", &n, &columns, matrix.data(), &n, pivots.data(), rhs.data(), &n, &info, 1);
  return info == 0 && rhs.allFinite();
}

bool LapackDoublingKernels::log_abs_determinant(Eigen::MatrixXd& matrix, double& value) const {
  std::vector<int> pivots;
  return factor_with_log_determinant(matrix, pivots, value);
}

void LapackDoublingKernels::multiply(const Eigen::Ref<const Eigen::MatrixXd>& X, bool transpose_x,
                                     const Eigen::Ref<const Eigen::MatrixXd>& Y, double beta,
                                     Eigen::Ref<Eigen::MatrixXd> C) const {
  // Eigen hands the product to BLAS dgemm (EIGEN_USE_BLAS, lib/CMakeLists.txt). beta = 0
  // overwrites C without reading it (as dgemm does), so that stale NaNs cannot survive.
  if (beta == 0.0) {
    C.setZero();
  } else {
    C *= beta;
  }
  if (transpose_x) {
    C.noalias() += X.transpose() * Y;
  } else {
    C.noalias() += X * Y;
  }
}

}  // namespace beamlqr::control::detail
