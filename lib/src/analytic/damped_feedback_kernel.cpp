#include "beamlqr/analytic/damped_feedback_kernel.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamlqr/analytic/damped_mode_lqr.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {
namespace {

constexpr const char* kWhere = "damped_feedback_kernel_weights: ";

std::string exact(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

void require_weight(double value, const char* name) {
  require(std::isfinite(value) && value >= 0.0,
          std::string(kWhere) + name + " must be finite and >= 0, got " + exact(value));
}

// Whether gamma_n grows without bound with n (no delta part of K_v, Section 4): modal damping
// with zeta > 0, Kelvin-Voigt or Rayleigh with beta > 0. Every other model has gamma_n = alpha
// (0 without damping) for all n.
bool damping_grows(const DampingModel& damping) {
  switch (damping.kind) {
    case DampingKind::Modal:
      return damping.ratio > 0.0;
    case DampingKind::KelvinVoigt:
    case DampingKind::Rayleigh:
      return damping.beta > 0.0;
    case DampingKind::None:
    case DampingKind::External:
      break;
  }
  return false;
}

// The damped_mode_lqr input of mode n: omega^2 = k^4, gamma = gamma(k^2), q = a or a k^4.
DampedMode damped_mode(double k, CostWeighting cost, double a, double b, double c,
                       const DampingModel& damping) {
  const double k2 = k * k;
  const double stiffness = k2 * k2;
  DampedMode mode;
  mode.stiffness = stiffness;
  mode.damping = damping.modal_coefficient(k2);
  mode.displacement_weight = cost == CostWeighting::State ? a : a * stiffness;
  mode.velocity_weight = b;
  mode.control_weight = c;
  return mode;
}

// p12 - lim p12 of one mode, without cancellation: p12 itself for the State cost (limit 0);
// for the Energy cost p12 = a / (1 + s), s = sqrt(1 + e), e = a / (c k^4), so
// p12 - a/2 = a (1 - s) / (2 (1 + s)) = -a e / (2 (1 + s)^2), every factor to a few eps.
double position_entry_excess(CostWeighting cost, double a, double c, double stiffness, double p12) {
  if (cost == CostWeighting::State) return p12;
  const double e = a / (c * stiffness);
  const double one_plus_s = 1.0 + std::sqrt(1.0 + e);
  return -a * e / (2.0 * one_plus_s * one_plus_s);
}

}  // namespace

ModalKernelWeights damped_feedback_kernel_weights(FeedbackKernel kernel, CostWeighting cost,
                                                  double displacement_weight,
                                                  double velocity_weight, double control_weight,
                                                  const DampingModel& damping, int ntr) {
  require(kernel == FeedbackKernel::Velocity || kernel == FeedbackKernel::Position,
          std::string(kWhere) + "the kernel must be 'velocity' or 'position', got '" +
              to_string(kernel) + "'");
  require(ntr >= 1, std::string(kWhere) + "ntr must be >= 1, got " + std::to_string(ntr));
  require_weight(displacement_weight, "the displacement weight a");
  require_weight(velocity_weight, "the velocity weight b");
  require(std::isfinite(control_weight) && control_weight > 0.0,
          std::string(kWhere) + "the control weight c must be finite and > 0, got " +
              exact(control_weight));
  try {
    damping.validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string(kWhere) + "invalid damping model: " + error.what());
  }
  const double a = displacement_weight;
  const double b = velocity_weight;
  const double c = control_weight;
  const bool energy = cost == CostWeighting::Energy;
  const bool velocity = kernel == FeedbackKernel::Velocity;
  const bool grows = damping_grows(damping);
  // gamma_n for every n when the damping is bounded (alpha, or 0).
  const double alpha = grows ? 0.0 : damping.modal_coefficient(0.0);

  // The limits of locality-law.md Section 4 (header).
  const double r_inf = energy ? a + b : b;  // lim (b + 2 p12)
  const double r_inf_over_c = r_inf / c;
  const double s_inf = std::hypot(alpha, std::sqrt(r_inf_over_c));  // sqrt(alpha^2 + R_inf/c)
  // lim k^4 (p12 - lim p12): a / 2 (State), -a^2 / (8 c) (Energy).
  const double position_excess_coefficient = energy ? -a * a / (8.0 * c) : a / 2.0;
  ModalKernelWeights result;
  if (!velocity) {
    result.delta_weight = energy ? a / (2.0 * c) : 0.0;
    result.green_coefficient = position_excess_coefficient / c;
  } else if (grows) {
    result.delta_weight = 0.0;
    // Kelvin-Voigt, Rayleigh: w_n ~ R_inf / (2 c beta k^4). Modal: w_n ~ R_inf / (4 c zeta k^2),
    // no Green's-function coefficient (header).
    result.green_coefficient =
        damping.kind == DampingKind::Modal ? 0.0 : r_inf / (2.0 * c * damping.beta);
  } else {
    // sqrt(alpha^2 + R_inf/c) - alpha as a quotient: no cancellation for alpha^2 >> R_inf/c.
    result.delta_weight = s_inf == 0.0 ? 0.0 : r_inf_over_c / (alpha + s_inf);
    // r_n = (2 (p12 - lim p12) / c) / (S_n + S_inf) with S_n -> S_inf (below).
    result.green_coefficient = s_inf == 0.0 ? 0.0 : position_excess_coefficient / (c * s_inf);
  }

  result.weights.resize(ntr);
  result.regular_weights.resize(ntr);
  const std::vector<double> roots = clamped_clamped_roots(ntr);
  for (int i = 0; i < ntr; ++i) {
    const DampedMode mode = damped_mode(roots[i], cost, a, b, c, damping);
    const DampedModeRiccati p = damped_mode_lqr(mode);
    const double p12_excess = position_entry_excess(cost, a, c, mode.stiffness, p.p12);
    if (!velocity) {
      result.weights(i) = p.position_gain;
      result.regular_weights(i) = p12_excess / c;
    } else if (grows) {
      result.weights(i) = p.velocity_gain;
      result.regular_weights(i) = p.velocity_gain;  // delta_weight = 0: nothing is subtracted
    } else {
      // w_n = S_n - alpha with S_n = sqrt(alpha^2 + R_n / c), R_n = b + 2 p12, so
      // r_n = S_n - S_inf = ((R_n - R_inf) / c) / (S_n + S_inf), R_n - R_inf = 2 p12_excess.
      // Every factor carries a few eps of relative error, so r_n keeps a few eps relative to
      // itself (not merely relative to w_n) however small it is (~ 1e-26 at n = 10^6).
      const double s_n = std::hypot(alpha, std::sqrt((b + 2.0 * p.p12) / c));
      result.weights(i) = p.velocity_gain;
      result.regular_weights(i) = s_n + s_inf == 0.0 ? 0.0 : (2.0 * p12_excess / c) / (s_n + s_inf);
    }
  }
  return result;
}

}  // namespace beamlqr::analytic
