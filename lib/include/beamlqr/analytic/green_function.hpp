#pragma once
/// @file
/// Green's function of d^4/dx^4 on [0, 1] with clamped ends (the static deflection of the
/// normalised clamped-clamped beam under a unit point load).

namespace beamlqr::analytic {

/// G(x, xi) = (1 - xi)^2 x^2 [3 xi - x (1 + 2 xi)] / 6 for x <= xi, and G(xi, x) otherwise:
/// the solution of G'''' = delta(x - xi), G = G' = 0 at x = 0 and x = 1. It is the kernel of
/// A_0^{-1}, so sum_n h^_n(x) h^_n(xi) / k_n^4 = G(x, xi) for the unit-norm modes. G >= 0, with
/// maximum G(1/2, 1/2) = 1/192.
/// @throws std::invalid_argument unless 0 <= x, xi <= 1.
[[nodiscard]] double clamped_clamped_green_function(double x, double xi);

}  // namespace beamlqr::analytic
