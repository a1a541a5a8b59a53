#include "beamlqr/sim/control_law.hpp"

#include <cmath>
#include <string>

#include "input_checks.hpp"

namespace beamlqr::sim {

ControlLaw linear_feedback(const Eigen::Ref<const Eigen::MatrixXd>& gain) {
  require(gain.size() > 0, "linear_feedback: gain must be non-empty");
  detail::require_finite(gain, "linear_feedback: gain");
  const Eigen::MatrixXd F = gain;
  ControlLaw law;
  law.input = [F](double, const Eigen::Ref<const Eigen::VectorXd>& x,
                  Eigen::Ref<Eigen::VectorXd> u) { u.noalias() = -F * x; };
  law.input_jacobian = [F](double, const Eigen::Ref<const Eigen::VectorXd>&,
                           Eigen::Ref<Eigen::MatrixXd> jacobian) { jacobian = -F; };
  return law;
}

ControlLaw saturated_linear_feedback(const Eigen::Ref<const Eigen::MatrixXd>& gain,
                                     const Eigen::Ref<const Eigen::VectorXd>& limits) {
  require(gain.size() > 0, "saturated_linear_feedback: gain must be non-empty");
  detail::require_finite(gain, "saturated_linear_feedback: gain");
  require(limits.size() == gain.rows(),
          "saturated_linear_feedback: " + std::to_string(limits.size()) + " limits for " +
              std::to_string(gain.rows()) + " inputs");
  for (Eigen::Index i = 0; i < limits.size(); ++i) {
    require(limits(i) > 0.0, "saturated_linear_feedback: limit " + std::to_string(i) +
                                 " must be positive, got " + std::to_string(limits(i)));
  }
  const Eigen::MatrixXd F = gain;
  const Eigen::VectorXd L = limits;
  ControlLaw law;
  law.input = [F, L](double, const Eigen::Ref<const Eigen::VectorXd>& x,
                     Eigen::Ref<Eigen::VectorXd> u) {
    u.noalias() = -F * x;
    u = u.cwiseMax(-L).cwiseMin(L);
  };
  law.input_jacobian = [F, L](double, const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::MatrixXd> jacobian) {
    for (Eigen::Index i = 0; i < F.rows(); ++i) {
      const double unsaturated = -F.row(i).dot(x);
      if (std::abs(unsaturated) < L(i)) {
        jacobian.row(i) = -F.row(i);
      } else {
        jacobian.row(i).setZero();
      }
    }
  };
  return law;
}

}  // namespace beamlqr::sim
