#pragma once
/// @file
/// Control laws u(t, x) for the ODE path, with the linear and saturated linear feedbacks.

#include <Eigen/Core>
#include <functional>

namespace beamlqr::sim {

/// A control law u = input(t, x) and, for the implicit integrators, its Jacobian du/dx.
/// Both write into a pre-sized output (m inputs, m x n Jacobian): no allocation per call.
/// An exception thrown by either is carried out of the integrator and rethrown.
struct ControlLaw {
  using Input = std::function<void(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                                   Eigen::Ref<Eigen::VectorXd> input)>;
  using InputJacobian =
      std::function<void(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                         Eigen::Ref<Eigen::MatrixXd> jacobian)>;
  Input input;                   ///< required
  InputJacobian input_jacobian;  ///< optional; needed by OdeMethod::ImplicitGauss4 and Bdf
};

/// u = -F x, with Jacobian -F (F is m x n, the state-feedback gain).
/// @throws std::invalid_argument if F is empty or not finite.
[[nodiscard]] ControlLaw linear_feedback(const Eigen::Ref<const Eigen::MatrixXd>& gain);

/// u_i = sat(-(F x)_i, limit_i) = clamp(-(F x)_i, -limit_i, limit_i): linear feedback through
/// actuators of symmetric authority limit_i. The Jacobian has row i equal to -F_i while
/// |(F x)_i| < limit_i and 0 while input i saturates (either one-sided derivative at the kink).
/// @throws std::invalid_argument if F is empty or not finite, limits.size() != F.rows(), or
///   a limit is not positive (+inf is allowed: that input never saturates).
[[nodiscard]] ControlLaw saturated_linear_feedback(const Eigen::Ref<const Eigen::MatrixXd>& gain,
                                                   const Eigen::Ref<const Eigen::VectorXd>& limits);

}  // namespace beamlqr::sim
