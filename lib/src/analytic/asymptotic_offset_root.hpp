#pragma once
// Private to the analytic module: the root of cos k cosh k = +-1 nearest an asymptote.

#include <string>

namespace beamlqr::analytic::detail {

/// Solves sin(d) = sign * sech(asymptote + d) for |d| <= pi/4 and returns asymptote + d.
/// Both beam frequency equations cos k cosh k = +-1 take this form with k = asymptote + d
/// (asymptote an odd multiple of pi/2); it neither overflows nor cancels, and its left side
/// dominates on the bracket (sech k <= sech(pi/2 + pi/4) < sin(pi/4)), so the bracket holds
/// exactly one root. Boost.Math's TOMS 748 solves it to full precision.
/// @throws beamlqr::NumericalError naming `caller` and `n` if the bracket shows no sign
///         change or TOMS 748 exhausts its iterations.
[[nodiscard]] double asymptotic_offset_root(double asymptote, double sign, const char* caller,
                                            int n);

}  // namespace beamlqr::analytic::detail
