#pragma once
/// @file
/// Eigenfunctions of the normalised clamped-clamped beam, evaluated stably for every n.

#include "beamlqr/core/mode_normalization.hpp"

namespace beamlqr::analytic {

/// The scaling of h_n: MassNormalized (||h_n||_2 = 1 on [0, 1], the textbook form of eq. 7 as
/// it stands) or Paper (Appendix A.2); UnitMaximum is the finite element beam's only.
using beamlqr::ModeNormalization;

/// h and its first three x-derivatives at one point.
struct ModeDerivatives {
  double value = 0.0;
  double first = 0.0;
  double second = 0.0;
  double third = 0.0;
};

/// The n-th clamped-clamped mode h_n(x) = cos kx - cosh kx - sigma (sin kx - sinh kx)
/// (paper eq. 7), with k = k_n. The hyperbolic part is rewritten with the decaying
/// exponentials e^{-kx} and e^{-k(1-x)}:
///   h(x) = cos kx - sigma sin kx - a e^{-k(1-x)} - b e^{-kx},
///   a = (cos k - sin k - e^{-k}) / (1 - e^{-2k} - 2 e^{-k} sin k),  b = (1 + sigma) / 2,
/// an identity for every k, in which no term exceeds a few units: the textbook form loses
/// eps * e^k / 2 to cancellation and is meaningless from n ~ 12, this one is accurate to a
/// few k * eps (the unavoidable rounding of the argument kx) for n = 1 and n = 10^6 alike.
/// @code
///   const ClampedClampedMode mode(3);
///   const double slope = mode.derivatives(0.25).first;
/// @endcode
class ClampedClampedMode {
 public:
  /// @throws std::invalid_argument if n < 1 or `normalization` is UnitMaximum.
  explicit ClampedClampedMode(int n,
                              ModeNormalization normalization = ModeNormalization::MassNormalized);

  [[nodiscard]] int index() const noexcept { return index_; }
  [[nodiscard]] double wavenumber() const noexcept { return k_; }
  [[nodiscard]] double sigma() const noexcept { return sigma_; }
  [[nodiscard]] ModeNormalization normalization() const noexcept { return normalization_; }
  /// ||h_n||^2 of this normalisation: 1, or k^4 / (1 + k^4).
  [[nodiscard]] double norm_squared() const noexcept { return scale_ * scale_; }

  /// h_n(x). @throws std::invalid_argument unless 0 <= x <= 1.
  [[nodiscard]] double value(double x) const;
  /// h_n and its first three derivatives at x. @throws std::invalid_argument unless 0 <= x <= 1.
  [[nodiscard]] ModeDerivatives derivatives(double x) const;

 private:
  int index_;
  ModeNormalization normalization_;
  double k_;
  double sigma_;
  double a_;      // coefficient of e^{-k(1-x)}
  double b_;      // coefficient of e^{-kx}
  double scale_;  // 1, or k^2 / sqrt(1 + k^4) for the paper's normalisation
};

}  // namespace beamlqr::analytic
