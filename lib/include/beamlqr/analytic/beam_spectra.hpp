#pragma once
/// @file
/// Spectra of the normalised Euler-Bernoulli beam (unit length, EI = rho A = 1) under the
/// other classical boundary conditions, used to validate the finite element model. The
/// natural frequency is k_n^2 here and k_n^2 sqrt(EI / (rho A)) / L^2 for a physical beam.
/// The clamped-clamped spectrum is in spectrum.hpp.

namespace beamlqr::analytic {

/// The n-th positive root k_n of cos k cosh k = -1 (the cantilever, clamped-free), n >= 1,
/// to full double precision: k_1 = 1.8751040687119611...
///
/// With k = (n - 1/2) pi + d the equation is sin(d) = (-1)^(n+1) sech k, the same
/// non-overflowing, non-cancelling offset form as clamped_clamped_root, solved with
/// Boost.Math's TOMS 748 on |d| <= pi/4 (one sign change, f' >= cos(pi/4) - sech(3pi/4) > 0).
/// @throws std::invalid_argument if n < 1; beamlqr::NumericalError if the root finder
///         exhausts its iterations.
[[nodiscard]] double clamped_free_root(int n);

/// k_n = n pi (the pinned-pinned beam, sin k = 0; modes sin(n pi x)), n >= 1.
/// @throws std::invalid_argument if n < 1.
[[nodiscard]] double pinned_pinned_root(int n);

}  // namespace beamlqr::analytic
