#pragma once
/// @file
/// Spectrum of the normalised clamped-clamped Euler-Bernoulli beam (unit length,
/// EI = rho*A = 1): the roots k_n of 1 - cos k cosh k = 0 (paper eq. 8) and the mode
/// coefficients sigma_n of eq. 7.

#include <vector>

namespace beamlqr::analytic {

/// The n-th positive root k_n of cos k cosh k = 1 (paper eq. 8), n >= 1, to full double
/// precision. The natural frequency of the normalised beam is k_n^2; of a physical beam,
/// k_n^2 sqrt(EI/(rho A)) / L^2.
///
/// Solved as sin(d) = (-1)^(n+1) sech((n+1/2)pi + d) for the offset d from the asymptote,
/// a form that neither overflows nor cancels, with Boost.Math's bracketed TOMS 748 on
/// |d| <= pi/4 (the bracket holds exactly one root for every n).
/// @throws std::invalid_argument if n < 1; beamlqr::NumericalError if the root finder
///         exhausts its iterations.
[[nodiscard]] double clamped_clamped_root(int n);

/// The first `count` roots k_1 < ... < k_count.
/// @throws std::invalid_argument if count < 1.
/// @throws beamlqr::AllocationError if the count doubles exceed beamlqr::allocation_limit().
[[nodiscard]] std::vector<double> clamped_clamped_roots(int count);

/// sigma(k) = (cosh k - cos k) / (sinh k - sin k) (paper eq. 7), evaluated as
/// (1 + e^{-2k} - 2 e^{-k} cos k) / (1 - e^{-2k} - 2 e^{-k} sin k), which never overflows.
/// Both numerator and denominator are bounded away from zero for k >= 1, which covers every
/// root (k_1 = 4.73); below that sigma is not needed and the form would cancel.
/// @throws std::invalid_argument if k is not finite or k < 1.
[[nodiscard]] double clamped_clamped_sigma(double k);

}  // namespace beamlqr::analytic
