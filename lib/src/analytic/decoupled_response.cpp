#include "beamlqr/analytic/decoupled_response.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {
namespace {

constexpr double kSettlingFraction = 0.01;
constexpr double kStepsPerTimeScale = 20.0;
constexpr double kHorizonMargin = 1.5;
constexpr double kFineTimeScales = 200.0;

}  // namespace

ModalLaw optimal_modal_law(const DecoupledModes& modes) {
  modes.validate();
  const Eigen::Index n = modes.stiffness.size();
  ModalLaw law{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const DampedModeRiccati p = damped_mode_lqr(modes.mode(i));
    law.position_gains(i) = p.position_gain;
    law.velocity_gains(i) = p.velocity_gain;
  }
  return law;
}

ModalLaw uniform_modal_law(const DecoupledModes& modes, double position_gain,
                           double velocity_gain) {
  modes.validate();
  const Eigen::Index n = modes.stiffness.size();
  return {Eigen::VectorXd::Constant(n, position_gain), Eigen::VectorXd::Constant(n, velocity_gain)};
}

DecoupledResponseSummary decoupled_response(const DecoupledModes& modes, const ModalLaw& law,
                                            long max_samples) {
  modes.validate();
  const Eigen::Index n = modes.stiffness.size();
  require(law.position_gains.size() == n && law.velocity_gains.size() == n,
          "decoupled_response: the law needs one gain pair per mode (" + std::to_string(n) +
              "), got " + std::to_string(law.position_gains.size()) + " and " +
              std::to_string(law.velocity_gains.size()));
  require(max_samples >= 100,
          "decoupled_response: max_samples must be >= 100, got " + std::to_string(max_samples));
  std::vector<Eigen::Index> excited;
  double slowest = std::numeric_limits<double>::infinity();
  double fastest = 0.0;  // 1 / the shortest time scale
  for (Eigen::Index i = 0; i < n; ++i) {
    if (modes.initial_variance(i) == 0.0) continue;
    const double w = modes.stiffness(i) + law.position_gains(i);
    const double g = modes.damping(i) + law.velocity_gains(i);
    require(std::isfinite(w) && std::isfinite(g) && w > 0.0 && g > 0.0,
            "decoupled_response: the law leaves excited mode " + std::to_string(i + 1) +
                " unstable (omega^2 + k = " + std::to_string(w) +
                ", gamma + d = " + std::to_string(g) + ")");
    excited.push_back(i);
    slowest = std::min(slowest, oscillator_decay_rate(w, g));
    fastest = std::max({fastest, std::sqrt(w), g});  // |s| <= max(sqrt(w), g)
  }
  const double horizon = kHorizonMargin * std::log(1.0 / kSettlingFraction) / (2.0 * slowest);
  // Two grids: the fine step over the first kFineTimeScales fast time scales, where the peak
  // effort lies, then the coarsest step that keeps the total within max_samples.
  const double fine = (2.0 * 3.141592653589793 / fastest) / kStepsPerTimeScale;
  const long fine_count =
      static_cast<long>(std::min(std::ceil(horizon / fine), kFineTimeScales * kStepsPerTimeScale));
  const double rest = std::max(0.0, horizon - static_cast<double>(fine_count) * fine);
  const double coarse = std::max(fine, rest / static_cast<double>(max_samples));
  const long coarse_count = static_cast<long>(std::ceil(rest / coarse));

  std::vector<Eigen::Matrix2d> fine_step, coarse_step;
  std::vector<Eigen::Vector2d> state;
  for (const Eigen::Index i : excited) {
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -(modes.stiffness(i) + law.position_gains(i)),
        -(modes.damping(i) + law.velocity_gains(i));
    fine_step.push_back((A * fine).exp());
    coarse_step.push_back((A * coarse).exp());
    state.emplace_back(std::sqrt(modes.initial_variance(i)), 0.0);
  }
  const auto energy_and_effort = [&](double& energy, double& effort2) {
    energy = 0.0;
    effort2 = 0.0;
    for (std::size_t j = 0; j < excited.size(); ++j) {
      const Eigen::Index i = excited[j];
      const double x = state[j](0), v = state[j](1);
      energy += modes.stiffness(i) * x * x + v * v;
      const double u = law.position_gains(i) * x + law.velocity_gains(i) * v;
      effort2 += u * u;
    }
  };
  double energy0 = 0.0, effort2 = 0.0;
  energy_and_effort(energy0, effort2);
  DecoupledResponseSummary summary;
  summary.time_step = coarse;
  double peak2 = effort2;
  double t = 0.0;
  for (long j = 1; j <= fine_count + coarse_count; ++j) {
    const bool in_fine = j <= fine_count;
    const std::vector<Eigen::Matrix2d>& step = in_fine ? fine_step : coarse_step;
    for (std::size_t k = 0; k < excited.size(); ++k) state[k] = step[k] * state[k];
    t = in_fine
            ? static_cast<double>(j) * fine
            : static_cast<double>(fine_count) * fine + static_cast<double>(j - fine_count) * coarse;
    double energy = 0.0;
    energy_and_effort(energy, effort2);
    peak2 = std::max(peak2, effort2);
    if (energy > kSettlingFraction * energy0) summary.settling_time = t;
  }
  summary.horizon = t;
  summary.peak_effort = std::sqrt(peak2);
  return summary;
}

}  // namespace beamlqr::analytic
