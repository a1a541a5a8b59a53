#include "beamlqr/analytic/modes.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {
namespace {

// Hot path: build the message only on failure.
void require_unit_interval(double x) {
  if (!(x >= 0.0 && x <= 1.0))
    throw std::invalid_argument("ClampedClampedMode: x must lie in [0, 1], got " +
                                std::to_string(x));
}

// The analytic modes have no nodes to take a maximum over.
ModeNormalization analytic_normalization(ModeNormalization normalization) {
  require(normalization != ModeNormalization::UnitMaximum,
          std::string("ClampedClampedMode: the ") + to_string(normalization) +
              " normalization applies to the finite element beam only (expected 'mass' or "
              "'paper')");
  return normalization;
}

}  // namespace

ClampedClampedMode::ClampedClampedMode(int n, ModeNormalization normalization)
    : index_(n),
      normalization_(analytic_normalization(normalization)),
      k_(clamped_clamped_root(n)) {
  sigma_ = clamped_clamped_sigma(k_);
  const double e1 = std::exp(-k_);
  a_ = (std::cos(k_) - std::sin(k_) - e1) / (1.0 - e1 * e1 - 2.0 * e1 * std::sin(k_));
  b_ = 0.5 * (1.0 + sigma_);
  // k^2 / sqrt(1 + k^4) written so that k^4 never appears (Appendix A.2).
  const double k2 = k_ * k_;
  scale_ = normalization == ModeNormalization::Paper ? 1.0 / std::sqrt(1.0 + 1.0 / (k2 * k2)) : 1.0;
}

double ClampedClampedMode::value(double x) const {
  require_unit_interval(x);
  const double kx = k_ * x;
  return scale_ * (std::cos(kx) - sigma_ * std::sin(kx) - a_ * std::exp(-k_ * (1.0 - x)) -
                   b_ * std::exp(-kx));
}

ModeDerivatives ClampedClampedMode::derivatives(double x) const {
  require_unit_interval(x);
  const double kx = k_ * x;
  const double c = std::cos(kx);
  const double s = std::sin(kx);
  const double right = a_ * std::exp(-k_ * (1.0 - x));  // grows toward x = 1
  const double left = b_ * std::exp(-kx);               // decays from x = 0
  const double k = k_;
  ModeDerivatives d;
  d.value = scale_ * (c - sigma_ * s - right - left);
  d.first = scale_ * k * (-s - sigma_ * c - right + left);
  d.second = scale_ * k * k * (-c + sigma_ * s - right - left);
  d.third = scale_ * k * k * k * (s + sigma_ * c - right + left);
  return d;
}

}  // namespace beamlqr::analytic
