// One damped mode's LQR and uniform-law costs in closed form (analytic/damped_mode_lqr.hpp),
// against (1) the textbook roots c(-x + sqrt(x^2 + y)) in 100-digit arithmetic, (2) the ARE
// and Lyapunov residuals, and (3) the identity "the optimal gains' cost is P".
#include "beamlqr/analytic/damped_mode_lqr.hpp"

#include <Eigen/Dense>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "beamlqr/core/error.hpp"

namespace {
using beamlqr::analytic::damped_mode_lqr;
using beamlqr::analytic::DampedMode;
using beamlqr::analytic::mode_feedback_cost;
using beamlqr::analytic::oscillator_decay_rate;
using Big = boost::multiprecision::cpp_bin_float_100;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Modes over the range the locality sweep meets: omega^2 from 1 to 1e12, gamma from 0 to far
// above critical, c from 1e-16 to 1e2.
const DampedMode kModes[] = {{1.0, 0.0, 1.0, 0.01, 0.01}, {22.37 * 22.37, 0.05, 1.0, 0.01, 1e-8},
                             {1e6, 1e3, 1e6, 0.0, 1e-16}, {1e12, 2e2, 1.0, 0.01, 1e2},
                             {3.0, 40.0, 0.0, 1.0, 1e-3}, {5.0, 1e-7, 2.0, 0.0, 1e-12}};

Eigen::Matrix2d are_residual(const DampedMode& m, const Eigen::Matrix2d& P) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -m.stiffness, -m.damping;
  const Eigen::Vector2d b(0.0, 1.0);
  const Eigen::Matrix2d Q = Eigen::Vector2d(m.displacement_weight, m.velocity_weight).asDiagonal();
  return A.transpose() * P + P * A - P * b * b.transpose() * P / m.control_weight + Q;
}

}  // namespace

TEST_CASE("damped_mode_lqr matches the textbook roots in 100 digits", "[damped_mode_lqr]") {
  for (const DampedMode& m : kModes) {
    const auto p = damped_mode_lqr(m);
    const Big w = m.stiffness, g = m.damping, q = m.displacement_weight, b = m.velocity_weight,
              c = m.control_weight;
    const Big p12 = c * (-w + sqrt(w * w + q / c));
    const Big p22 = c * (-g + sqrt(g * g + (b + 2 * p12) / c));
    const Big p11 = g * p12 + w * p22 + p12 * p22 / c;
    // Each closed form is a few correctly rounded operations, no cancellation: a few eps.
    CHECK(std::abs(p.p12 - static_cast<double>(p12)) <= 8 * kEps * static_cast<double>(p12));
    CHECK(std::abs(p.p22 - static_cast<double>(p22)) <= 8 * kEps * static_cast<double>(p22));
    CHECK(std::abs(p.p11 - static_cast<double>(p11)) <= 16 * kEps * static_cast<double>(p11));
    CHECK(p.position_gain == p.p12 / m.control_weight);
    CHECK(p.velocity_gain == p.p22 / m.control_weight);
  }
}

TEST_CASE("damped_mode_lqr solves the ARE and stabilizes", "[damped_mode_lqr]") {
  for (const DampedMode& m : kModes) {
    const auto p = damped_mode_lqr(m);
    Eigen::Matrix2d P;
    P << p.p11, p.p12, p.p12, p.p22;
    // Relative to the terms' size: each entry is a sum of O(1) products of P, A, Q.
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -m.stiffness, -m.damping;
    const double scale = (A.transpose() * P).norm() + (P * P).norm() / m.control_weight +
                         m.displacement_weight + m.velocity_weight;
    CHECK(are_residual(m, P).norm() <= 64 * kEps * scale);
    CHECK(P.determinant() > 0.0);
    CHECK(oscillator_decay_rate(m.stiffness + p.position_gain, m.damping + p.velocity_gain) > 0.0);
  }
}

TEST_CASE("mode_feedback_cost of the optimal gains is P", "[damped_mode_lqr]") {
  for (const DampedMode& m : kModes) {
    const auto p = damped_mode_lqr(m);
    const auto s = mode_feedback_cost(m, p.position_gain, p.velocity_gain);
    CHECK(s.s11 == Approx(p.p11).epsilon(1e3 * kEps));
    CHECK(s.s12 == Approx(p.p12).epsilon(1e3 * kEps));
    CHECK(s.s22 == Approx(p.p22).epsilon(1e3 * kEps));
    // Any other law costs more from every initial state: S - P >= 0.
    const auto other = mode_feedback_cost(m, 0.0, 2.0 * p.velocity_gain + 1.0);
    Eigen::Matrix2d D;
    D << other.s11 - p.p11, other.s12 - p.p12, other.s12 - p.p12, other.s22 - p.p22;
    CHECK(D.trace() >= 0.0);
    CHECK(D.determinant() >= -1e3 * kEps * (D.cwiseAbs().maxCoeff() * D.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("mode_feedback_cost solves the closed loop's Lyapunov equation", "[damped_mode_lqr]") {
  const DampedMode m{9.0, 0.3, 2.0, 0.5, 0.1};
  const double k = 1.5, d = 0.7;
  const auto s = mode_feedback_cost(m, k, d);
  Eigen::Matrix2d A, Q, S;
  A << 0.0, 1.0, -(m.stiffness + k), -(m.damping + d);
  Q << m.displacement_weight + m.control_weight * k * k, m.control_weight * k * d,
      m.control_weight * k * d, m.velocity_weight + m.control_weight * d * d;
  S << s.s11, s.s12, s.s12, s.s22;
  CHECK((A.transpose() * S + S * A + Q).norm() <=
        64 * kEps * (Q.norm() + (A.transpose() * S).norm()));
}

TEST_CASE("oscillator_decay_rate in both regimes", "[damped_mode_lqr]") {
  CHECK(oscillator_decay_rate(4.0, 1.0) == 0.5);  // underdamped: g / 2
  // Overdamped s^2 + 10 s + 1: slow root (10 - sqrt(96)) / 2, without the cancellation.
  CHECK(oscillator_decay_rate(1.0, 10.0) == Approx((10.0 - std::sqrt(96.0)) / 2.0).epsilon(1e-12));
  // Far overdamped: w / g to first order, where the naive form has lost every digit.
  CHECK(oscillator_decay_rate(1.0, 1e12) == Approx(1e-12).epsilon(4 * kEps));
  CHECK(oscillator_decay_rate(1.0, 0.0) == 0.0);
}

TEST_CASE("damped_mode_lqr refuses bad data", "[damped_mode_lqr]") {
  CHECK_THROWS_AS(damped_mode_lqr({0.0, 0.0, 1.0, 1.0, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(damped_mode_lqr({1.0, -1.0, 1.0, 1.0, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(damped_mode_lqr({1.0, 0.0, 1.0, 1.0, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(damped_mode_lqr({1.0, 0.0, std::nan(""), 1.0, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(damped_mode_lqr({1.0, 0.0, 0.0, 0.0, 1.0}), beamlqr::NumericalError);
  CHECK_NOTHROW(damped_mode_lqr({1.0, 0.5, 0.0, 0.0, 1.0}));  // damped: P = 0 stabilizes
  CHECK_THROWS_AS(mode_feedback_cost({1.0, 0.0, 1.0, 1.0, 1.0}, 0.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(mode_feedback_cost({1.0, 0.0, 1.0, 1.0, 1.0}, -2.0, 1.0), std::invalid_argument);
}

TEST_CASE("the optimal velocity gain's high-mode limit: a delta part or none",
          "[damped_mode_lqr]") {
  // derivations/locality-law.md, Section 4: K_v = sum (p22_n / c) phi_n phi_n has a delta part
  // of weight lim p22_n / c when that limit is a nonzero constant. L2 cost (q = a), b, c fixed.
  const double a = 1.0, b = 0.01, c = 1e-4;
  const auto gain = [&](double omega, double gamma) {
    return damped_mode_lqr({omega * omega, gamma, a, b, c}).velocity_gain;
  };
  const double delta = std::sqrt(b / c);  // no damping: sqrt(b / c)
  const double alpha = 3.0;               // external: sqrt(alpha^2 + b / c) - alpha
  for (const double omega : {1e3, 1e5, 1e7}) {
    // The remainder is the position gain's share 2 p12 / c ~ a / (c omega^2) of b / c.
    CHECK(gain(omega, 0.0) == Approx(delta).epsilon(10.0 * a / (b * omega * omega) + 1e-15));
    CHECK(gain(omega, alpha) ==
          Approx(std::hypot(alpha, delta) - alpha).epsilon(10.0 * a / (b * omega * omega) + 1e-15));
  }
  // Constant modal ratio: gamma = 2 zeta omega, the gain falls like b / (2 c gamma) ~ 1/omega;
  // Kelvin-Voigt gamma = beta omega^2: like 1/omega^2. No delta part.
  const double zeta = 5e-5, beta = 1e-6;
  for (const double omega : {1e7, 1e9}) {
    const double modal = gain(omega, 2.0 * zeta * omega);
    CHECK(modal == Approx(b / (2.0 * c * 2.0 * zeta * omega)).epsilon(1e-3));
    const double kv = gain(omega, beta * omega * omega);
    CHECK(kv == Approx(b / (2.0 * c * beta * omega * omega)).epsilon(1e-3));
  }
}
