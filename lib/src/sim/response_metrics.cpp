#include "beamlqr/sim/response_metrics.hpp"

#include <cmath>
#include <string>

#include "input_checks.hpp"

namespace beamlqr::sim {

Eigen::VectorXd mechanical_energy(const Eigen::Ref<const Eigen::MatrixXd>& states,
                                  const Eigen::Ref<const Eigen::MatrixXd>& mass,
                                  const Eigen::Ref<const Eigen::MatrixXd>& stiffness) {
  const Eigen::Index n = mass.rows();
  require(mass.cols() == n && stiffness.rows() == n && stiffness.cols() == n && n > 0,
          "mechanical_energy: mass and stiffness must be n x n, got " + detail::shape(mass) +
              " and " + detail::shape(stiffness));
  require(states.rows() == 2 * n,
          "mechanical_energy: states must have 2n = " + std::to_string(2 * n) + " rows, got " +
              std::to_string(states.rows()));
  Eigen::VectorXd energy(states.cols());
  for (Eigen::Index k = 0; k < states.cols(); ++k) {
    const Eigen::Ref<const Eigen::VectorXd> q = states.col(k).head(n);
    const Eigen::Ref<const Eigen::VectorXd> q_dot = states.col(k).tail(n);
    energy(k) = 0.5 * (q_dot.dot(mass * q_dot) + q.dot(stiffness * q));
  }
  return energy;
}

Eigen::VectorXd modal_energy(const Eigen::Ref<const Eigen::MatrixXd>& states,
                             const Eigen::Ref<const Eigen::VectorXd>& natural_frequencies) {
  const Eigen::Index n = natural_frequencies.size();
  require(n > 0 && states.rows() == 2 * n, "modal_energy: states must have 2 * " +
                                               std::to_string(n) + " rows, got " +
                                               std::to_string(states.rows()));
  require(natural_frequencies.allFinite() && natural_frequencies.minCoeff() >= 0.0,
          "modal_energy: natural frequencies must be finite and >= 0");
  Eigen::VectorXd energy(states.cols());
  for (Eigen::Index k = 0; k < states.cols(); ++k) {
    energy(k) = 0.5 * (states.col(k).tail(n).squaredNorm() +
                       states.col(k).head(n).cwiseProduct(natural_frequencies).squaredNorm());
  }
  return energy;
}

std::optional<double> settling_time(const Eigen::Ref<const Eigen::VectorXd>& times,
                                    const Eigen::Ref<const Eigen::VectorXd>& history,
                                    double fraction) {
  require(times.size() == history.size() && times.size() >= 1,
          "settling_time: " + std::to_string(times.size()) + " times for " +
              std::to_string(history.size()) + " values");
  require(times.allFinite() && history.allFinite(), "settling_time: values must be finite");
  require(fraction > 0.0 && fraction < 1.0,
          "settling_time: fraction must lie in (0, 1), got " + std::to_string(fraction));
  require(history(0) > 0.0,
          "settling_time: history(0) must be positive, got " + std::to_string(history(0)));
  require(history.minCoeff() >= 0.0, "settling_time: history must be non-negative");
  const double threshold = fraction * history(0);
  Eigen::Index last_above = 0;  // history(0) > threshold always
  for (Eigen::Index k = history.size() - 1; k > 0; --k) {
    if (history(k) >= threshold) {
      last_above = k;
      break;
    }
  }
  if (last_above == history.size() - 1) return std::nullopt;
  const double h0 = history(last_above), h1 = history(last_above + 1);
  const double t0 = times(last_above), t1 = times(last_above + 1);
  const double share =
      h1 > 0.0 ? std::log(h0 / threshold) / std::log(h0 / h1) : (h0 - threshold) / (h0 - h1);
  return t0 + share * (t1 - t0);
}

Eigen::MatrixXd input_history(const ControlLaw& law, int input_count,
                              const Trajectory& trajectory) {
  require(static_cast<bool>(law.input), "input_history: the control law has no input function");
  require(input_count >= 1,
          "input_history: input_count must be >= 1, got " + std::to_string(input_count));
  require(trajectory.times.size() == trajectory.states.cols(),
          "input_history: " + std::to_string(trajectory.times.size()) + " times for " +
              std::to_string(trajectory.states.cols()) + " states");
  Eigen::MatrixXd inputs(input_count, trajectory.states.cols());
  Eigen::VectorXd u(input_count);
  for (Eigen::Index k = 0; k < trajectory.states.cols(); ++k) {
    law.input(trajectory.times(k), trajectory.states.col(k), u);
    inputs.col(k) = u;
  }
  return inputs;
}

Eigen::VectorXd peak_control_effort(const Eigen::Ref<const Eigen::MatrixXd>& inputs) {
  require(inputs.size() > 0, "peak_control_effort: inputs must be non-empty");
  detail::require_finite(inputs, "peak_control_effort: inputs");
  return inputs.cwiseAbs().rowwise().maxCoeff();
}

}  // namespace beamlqr::sim
