#pragma once
// Damped oscillators in first-order form, x = [q; q'], and their closed-form responses:
// the reference every sim test compares with.
#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace beamlqr::sim::testing {

struct Oscillator {
  double omega;  // natural frequency [rad/s]
  double zeta;   // damping ratio, 0 <= zeta < 1
};

// A of q'' + 2 zeta omega q' + omega^2 q = 0 for n uncoupled oscillators, states ordered as
// the beam's modal state [q_1..q_n; q'_1..q'_n].
inline Eigen::MatrixXd modal_system(const std::vector<Oscillator>& modes) {
  const Eigen::Index n = static_cast<Eigen::Index>(modes.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Oscillator& m = modes[static_cast<std::size_t>(i)];
    A(i, n + i) = 1.0;
    A(n + i, i) = -m.omega * m.omega;
    A(n + i, n + i) = -2.0 * m.zeta * m.omega;
  }
  return A;
}

// Underdamped free response: with sigma = zeta omega and omega_d = omega sqrt(1 - zeta^2),
//   q(t)  = e^{-sigma t} (q0 cos omega_d t + (v0 + sigma q0) / omega_d sin omega_d t)
//   q'(t) = e^{-sigma t} (v0 cos omega_d t - (omega^2 q0 + sigma v0) / omega_d sin omega_d t)
inline Eigen::Vector2d oscillator_response(const Oscillator& m, double q0, double v0, double t) {
  const double sigma = m.zeta * m.omega;
  const double omega_d = m.omega * std::sqrt(1.0 - m.zeta * m.zeta);
  const double decay = std::exp(-sigma * t);
  const double c = std::cos(omega_d * t), s = std::sin(omega_d * t);
  return {decay * (q0 * c + (v0 + sigma * q0) / omega_d * s),
          decay * (v0 * c - (m.omega * m.omega * q0 + sigma * v0) / omega_d * s)};
}

inline Eigen::VectorXd modal_response(const std::vector<Oscillator>& modes,
                                      const Eigen::Ref<const Eigen::VectorXd>& x0, double t) {
  const Eigen::Index n = static_cast<Eigen::Index>(modes.size());
  Eigen::VectorXd x(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d qv =
        oscillator_response(modes[static_cast<std::size_t>(i)], x0(i), x0(n + i), t);
    x(i) = qv(0);
    x(n + i) = qv(1);
  }
  return x;
}

}  // namespace beamlqr::sim::testing
