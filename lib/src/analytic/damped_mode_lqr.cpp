#include "beamlqr/analytic/damped_mode_lqr.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {
namespace {

std::string describe(const DampedMode& mode) {
  std::ostringstream text;
  text.precision(17);
  text << "omega^2 = " << mode.stiffness << ", gamma = " << mode.damping
       << ", q = " << mode.displacement_weight << ", b = " << mode.velocity_weight
       << ", c = " << mode.control_weight;
  return text.str();
}

// The message is built only on failure: the law searches call this millions of times.
void validate(const DampedMode& mode, const char* function) {
  const bool finite = std::isfinite(mode.stiffness) && std::isfinite(mode.damping) &&
                      std::isfinite(mode.displacement_weight) &&
                      std::isfinite(mode.velocity_weight) && std::isfinite(mode.control_weight);
  if (finite && mode.stiffness > 0.0 && mode.damping >= 0.0 && mode.displacement_weight >= 0.0 &&
      mode.velocity_weight >= 0.0 && mode.control_weight > 0.0)
    return;
  throw std::invalid_argument(std::string(function) +
                              ": needs finite omega^2 > 0, gamma, q, b >= 0 and c > 0, got " +
                              describe(mode));
}

}  // namespace

DampedModeRiccati damped_mode_lqr(const DampedMode& mode) {
  validate(mode, "damped_mode_lqr");
  const double w = mode.stiffness;
  const double g = mode.damping;
  const double q = mode.displacement_weight;
  const double c = mode.control_weight;
  if (g == 0.0 && q == 0.0 && mode.velocity_weight == 0.0)
    throw NumericalError(
        "damped_mode_lqr: no stabilizing solution for an undamped mode with "
        "q = b = 0 (" +
        describe(mode) + ")");
  DampedModeRiccati p;
  // ARE entry (1,1): p12^2 / c + 2 omega^2 p12 - q = 0.
  p.p12 = q / (w + std::hypot(w, std::sqrt(q / c)));
  // Entry (2,2): p22^2 / c + 2 gamma p22 - (b + 2 p12) = 0.
  const double rhs = mode.velocity_weight + 2.0 * p.p12;
  p.p22 = rhs == 0.0 ? 0.0 : rhs / (g + std::hypot(g, std::sqrt(rhs / c)));
  // Entry (1,2): p11 - gamma p12 - omega^2 p22 - p12 p22 / c = 0.
  p.p11 = g * p.p12 + w * p.p22 + p.p12 * (p.p22 / c);
  p.position_gain = p.p12 / c;
  p.velocity_gain = p.p22 / c;
  return p;
}

ModeCostMatrix mode_feedback_cost(const DampedMode& mode, double position_gain,
                                  double velocity_gain) {
  validate(mode, "mode_feedback_cost");
  const double w = mode.stiffness + position_gain;
  const double g = mode.damping + velocity_gain;
  if (!(std::isfinite(position_gain) && std::isfinite(velocity_gain) && w > 0.0 && g > 0.0)) {
    std::ostringstream gains;
    gains.precision(17);
    gains << "k = " << position_gain << ", d = " << velocity_gain << " (" << describe(mode) << ")";
    throw std::invalid_argument(
        "mode_feedback_cost: the law v = -(k x + d x') must leave a stable mode "
        "(omega^2 + k > 0, gamma + d > 0), got " +
        gains.str());
  }
  const double c = mode.control_weight;
  const double q11 = mode.displacement_weight + c * position_gain * position_gain;
  const double q12 = c * position_gain * velocity_gain;
  const double q22 = mode.velocity_weight + c * velocity_gain * velocity_gain;
  ModeCostMatrix s;
  s.s12 = q11 / (2.0 * w);
  s.s22 = (2.0 * s.s12 + q22) / (2.0 * g);
  s.s11 = w * s.s22 + g * s.s12 - q12;
  return s;
}

double oscillator_decay_rate(double stiffness, double damping) noexcept {
  const double root = std::sqrt(stiffness);
  if (damping <= 2.0 * root) return 0.5 * damping;
  const double discriminant = (damping - 2.0 * root) * (damping + 2.0 * root);
  return 2.0 * stiffness / (damping + std::sqrt(discriminant));
}

}  // namespace beamlqr::analytic
