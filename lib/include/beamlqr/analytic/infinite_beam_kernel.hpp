#pragma once
/// @file
/// The optimal position feedback of the infinite normalised beam w_tt = -w_xxxx + u with the
/// cost J = int int (w^2 + w_t^2 + c u^2) dx dt, from its spatial symbol (the spatially
/// invariant theory of Bamieh, Paganini & Dahleh 2002, IEEE TAC 47(7)): the length scale,
/// width and exponential tails that the clamped beam's kernel approaches away from the ends.
/// Derivation: papers/lqr-decentralization/derivations/kernel-width.md.

namespace beamlqr::analytic {

/// Predicted shape of K_p(x, x + s) for the control weight c. With lambda = c^(-1/8), the
/// symbol of the position gain is f(k) = sqrt(k^8 + lambda^8) - k^4 (the modal gain p12 of
/// modal_riccati_gains with gamma = k^4), so K_p(s) = lambda^5 kappa(lambda s) with the
/// universal kernel kappa(sigma) = (1/pi) int_0^inf (sqrt(t^8 + 1) - t^4) cos(t sigma) dt.
/// The branch points of f nearest the real axis, k = lambda exp(+-i pi/8), set the tails:
/// K_p ~ s^(-3/2) exp(-lambda sin(pi/8) s) cos(lambda cos(pi/8) s + phase).
struct InfiniteBeamKernelScales {
  double control_weight = 0.0;  ///< c
  double lambda = 0.0;          ///< c^(-1/8), an inverse length; lambda L is the locality number
  double decay_rate = 0.0;      ///< lambda sin(pi/8)
  double wavenumber = 0.0;      ///< lambda cos(pi/8), the tails' oscillation
  double peak = 0.0;            ///< K_p(0) = lambda^5 Gamma(1/8) Gamma(3/8) / (10 pi^(3/2))
  double fwhm = 0.0;            ///< full width at half maximum: W / lambda, kappa(W/2) = kappa(0)/2
};

/// The scales for control weight c.
/// @throws std::invalid_argument unless c is finite and positive.
[[nodiscard]] InfiniteBeamKernelScales infinite_beam_kernel_scales(double control_weight);

/// kappa(sigma), by GSL's QAWF Fourier quadrature (absolute error below 1e-14; kappa(0) =
/// 0.1 Gamma(1/8) Gamma(3/8) / pi^(3/2) in closed form).
/// @throws std::invalid_argument unless sigma is finite.
/// @throws beamlqr::NumericalError if the quadrature fails.
[[nodiscard]] double universal_position_kernel(double sigma);

/// K_p(s) = lambda^5 kappa(lambda s) for control weight c.
/// @throws as infinite_beam_kernel_scales and universal_position_kernel.
[[nodiscard]] double infinite_beam_position_kernel(double s, double control_weight);

}  // namespace beamlqr::analytic
