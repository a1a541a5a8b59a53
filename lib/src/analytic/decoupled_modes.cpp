#include "beamlqr/analytic/decoupled_modes.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {
namespace {

constexpr int kGridPointsPerDecade = 4;
constexpr double kGridDecades = 6.0;  // each side of the reference gain
constexpr int kBrentBits = 40;        // of a double's 53: relative 1e-12 in the gain, far below
                                      // what J's flat minimum can resolve (J'' ~ J eps^(1/2))
constexpr std::uintmax_t kBrentIterations = 200;

bool all_finite(const Eigen::VectorXd& v) { return v.allFinite(); }

// uniform_law_cost without re-validating `modes` (the searches validate once).
double law_cost(const DecoupledModes& modes, double position_gain, double velocity_gain) {
  double J = 0.0;
  for (Eigen::Index i = 0; i < modes.stiffness.size(); ++i)
    if (modes.initial_variance(i) > 0.0)
      J += modes.initial_variance(i) *
           mode_feedback_cost(modes.mode(i), position_gain, velocity_gain).s11;
  return J;
}

// Minimises f over t = log(gain) on a grid around log(reference), then by Brent's method
// between the best grid point's neighbours. Returns (gain, f(gain)).
// At the grid's end: throws, or (at_edge != nullptr) sets *at_edge and returns that point.
std::pair<double, double> minimize_over_log_gain(const std::function<double(double)>& f,
                                                 double reference, const char* what,
                                                 bool* at_edge = nullptr) {
  const int points = static_cast<int>(2.0 * kGridDecades * kGridPointsPerDecade) + 1;
  const double step = std::log(10.0) / kGridPointsPerDecade;
  const double start = std::log(reference) - kGridDecades * std::log(10.0);
  int best = 0;
  double best_value = std::numeric_limits<double>::infinity();
  for (int j = 0; j < points; ++j) {
    const double value = f(std::exp(start + j * step));
    if (value < best_value) {
      best_value = value;
      best = j;
    }
  }
  if (at_edge != nullptr) *at_edge = best == 0 || best == points - 1;
  if (at_edge != nullptr && *at_edge) return {std::exp(start + best * step), best_value};
  if (best == 0 || best == points - 1)
    throw NumericalError(std::string("best_uniform_damping: the best ") + what +
                         " lies at the end of its search grid (" +
                         std::to_string(std::exp(start + best * step)) + ", reference " +
                         std::to_string(reference) + "): the cost is monotone there");
  std::uintmax_t iterations = kBrentIterations;
  const auto [t, value] = boost::math::tools::brent_find_minima(
      [&](double log_gain) { return f(std::exp(log_gain)); }, start + (best - 1) * step,
      start + (best + 1) * step, kBrentBits, iterations);
  return value <= best_value ? std::make_pair(std::exp(t), value)
                             : std::make_pair(std::exp(start + best * step), best_value);
}

// The mode that carries most of J*, and its optimal gains.
DampedModeRiccati dominant_mode_gains(const DecoupledModes& modes) {
  double largest = -1.0;
  DampedModeRiccati dominant;
  for (Eigen::Index i = 0; i < modes.stiffness.size(); ++i) {
    if (modes.initial_variance(i) == 0.0) continue;
    const DampedModeRiccati p = damped_mode_lqr(modes.mode(i));
    if (modes.initial_variance(i) * p.p11 > largest) {
      largest = modes.initial_variance(i) * p.p11;
      dominant = p;
    }
  }
  return dominant;
}

// The best k >= 0 at fixed d: k = 0 against the log grid's best. *at_edge: the grid's best
// is at its end and below k = 0 (the minimum may lie beyond the grid).
std::pair<double, double> best_position_gain(const DecoupledModes& modes, double d,
                                             double reference, bool& at_edge) {
  const auto f = [&](double k) { return law_cost(modes, k, d); };
  const double at_zero = f(0.0);
  auto [k, value] = minimize_over_log_gain(f, reference, "position gain", &at_edge);
  if (at_edge && k < reference) {
    // The lowest grid point is best: the minimum lies in [0, its right neighbour], searched
    // linearly in k (Brent, kBrentBits).
    at_edge = false;
    std::uintmax_t iterations = kBrentIterations;
    const auto [k_low, low] = boost::math::tools::brent_find_minima(
        f, 0.0, k * std::pow(10.0, 1.0 / kGridPointsPerDecade), kBrentBits, iterations);
    if (low < value) {
      k = k_low;
      value = low;
    }
  }
  if (value >= at_zero) {
    at_edge = false;
    return {0.0, at_zero};
  }
  return {k, value};
}

}  // namespace

DampedMode DecoupledModes::mode(Eigen::Index i) const {
  return {stiffness(i), damping(i), displacement_weight(i), velocity_weight, control_weight};
}

void DecoupledModes::validate() const {
  const Eigen::Index n = stiffness.size();
  require(n >= 1 && damping.size() == n && displacement_weight.size() == n &&
              initial_variance.size() == n,
          "DecoupledModes: stiffness, damping, displacement_weight and initial_variance need "
          "the same size >= 1, got " +
              std::to_string(n) + ", " + std::to_string(damping.size()) + ", " +
              std::to_string(displacement_weight.size()) + ", " +
              std::to_string(initial_variance.size()));
  require(all_finite(stiffness) && all_finite(damping) && all_finite(displacement_weight) &&
              all_finite(initial_variance) && std::isfinite(velocity_weight) &&
              std::isfinite(control_weight),
          "DecoupledModes: an entry is not finite");
  require((stiffness.array() > 0.0).all(), "DecoupledModes: every omega_i^2 must be > 0");
  require((damping.array() >= 0.0).all() && (displacement_weight.array() >= 0.0).all() &&
              (initial_variance.array() >= 0.0).all(),
          "DecoupledModes: gamma_i, q_i and X_i must be >= 0");
  require(velocity_weight >= 0.0 && control_weight > 0.0,
          "DecoupledModes: needs b >= 0 and c > 0, got b = " + std::to_string(velocity_weight) +
              ", c = " + std::to_string(control_weight));
  require((initial_variance.array() > 0.0).any(),
          "DecoupledModes: every initial variance X_i is 0 (J = 0 for every law)");
}

double optimal_cost(const DecoupledModes& modes) {
  modes.validate();
  double J = 0.0;
  for (Eigen::Index i = 0; i < modes.stiffness.size(); ++i)
    if (modes.initial_variance(i) > 0.0)
      J += modes.initial_variance(i) * damped_mode_lqr(modes.mode(i)).p11;
  return J;
}

double uniform_law_cost(const DecoupledModes& modes, double position_gain, double velocity_gain) {
  modes.validate();
  return law_cost(modes, position_gain, velocity_gain);
}

double optimal_decay_rate(const DecoupledModes& modes) {
  modes.validate();
  double rate = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < modes.stiffness.size(); ++i) {
    const DampedModeRiccati p = damped_mode_lqr(modes.mode(i));
    rate = std::min(rate, oscillator_decay_rate(modes.stiffness(i) + p.position_gain,
                                                modes.damping(i) + p.velocity_gain));
  }
  return rate;
}

double uniform_law_decay_rate(const DecoupledModes& modes, double position_gain,
                              double velocity_gain) {
  modes.validate();
  double rate = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < modes.stiffness.size(); ++i)
    rate = std::min(rate, oscillator_decay_rate(modes.stiffness(i) + position_gain,
                                                modes.damping(i) + velocity_gain));
  return rate;
}

UniformLaw best_uniform_damping(const DecoupledModes& modes) {
  modes.validate();
  const double reference = dominant_mode_gains(modes).velocity_gain;
  const auto [d, J] = minimize_over_log_gain(
      [&](double gain) { return law_cost(modes, 0.0, gain); }, reference, "velocity gain");
  return {0.0, d, J};
}

UniformLaw best_uniform_law(const DecoupledModes& modes) {
  modes.validate();
  const DampedModeRiccati dominant = dominant_mode_gains(modes);
  // A stiffness k matters against the excited modes' omega_i^2: the grid is centred on the
  // larger of the lowest excited omega_i^2 and the dominant mode's optimal position gain.
  double lowest_stiffness = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < modes.stiffness.size(); ++i)
    if (modes.initial_variance(i) > 0.0)
      lowest_stiffness = std::min(lowest_stiffness, modes.stiffness(i));
  const double k_reference = std::max(dominant.position_gain, lowest_stiffness);
  // Extreme d on the outer grid may push the inner minimum past its grid: the grid's end is
  // then an upper bound there, enough for the outer search; the answer's k must be interior.
  bool ignored = false;
  const double d =
      minimize_over_log_gain(
          [&](double gain) { return best_position_gain(modes, gain, k_reference, ignored).second; },
          dominant.velocity_gain, "velocity gain")
          .first;
  bool at_edge = false;
  const auto [k, J] = best_position_gain(modes, d, k_reference, at_edge);
  if (at_edge)
    throw NumericalError("best_uniform_law: the best position gain at d = " + std::to_string(d) +
                         " lies at the end of its search grid (" + std::to_string(k) +
                         ", reference " + std::to_string(k_reference) + ")");
  return {k, d, J};
}

}  // namespace beamlqr::analytic
