#pragma once
/// @file
/// The eigenvalues of a real Schur form, read from its diagonal blocks.

#include <Eigen/Dense>
#include <cmath>
#include <complex>

namespace beamlqr::control {

/// Eigenvalues of an upper quasi-triangular T (a real Schur form), read from its 1 x 1 and
/// 2 x 2 diagonal blocks.
template <class Scalar>
[[nodiscard]] Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, 1> quasi_triangular_eigenvalues(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& schur_form) {
  using std::abs;
  using std::sqrt;
  const Eigen::Index n = schur_form.rows();
  Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, 1> values(n);
  for (Eigen::Index k = 0; k < n;) {
    if (k + 1 < n && schur_form(k + 1, k) != Scalar(0)) {
      const Scalar a = schur_form(k, k), b = schur_form(k, k + 1);
      const Scalar c = schur_form(k + 1, k), d = schur_form(k + 1, k + 1);
      const Scalar mean = (a + d) / Scalar(2);
      const Scalar imag = sqrt(abs((a - d) * (a - d) / Scalar(4) + b * c));
      values(k) = std::complex<Scalar>(mean, imag);
      values(k + 1) = std::complex<Scalar>(mean, -imag);
      k += 2;
    } else {
      values(k) = std::complex<Scalar>(schur_form(k, k), Scalar(0));
      k += 1;
    }
  }
  return values;
}
}  // namespace beamlqr::control
