#pragma once
/// @file
/// A set of decoupled damped modes (damped_mode_lqr.hpp) sharing b and c, the cost of the
/// optimal law on them, and the best *uniform* laws: u = -d w_t (each point of a control field
/// feeds back its own velocity) and u = -(k w + d w_t). On a control field a uniform law acts
/// on every mode alike, so both stay decoupled, and J / J* is a sum of closed forms.
/// Derivation: papers/lqr-decentralization/derivations/locality-law.md, Sections 2-3.

#include <Eigen/Core>

#include "beamlqr/analytic/damped_mode_lqr.hpp"

namespace beamlqr::analytic {

/// Modes i = 1..n: x_i'' + gamma_i x_i' + omega_i^2 x_i = v_i, J = sum_i int (q_i x_i^2 + b x_i'^2
/// + c v_i^2) dt, from displacement initial states with E[x_i(0)^2] = X_i, x_i'(0) = 0, so
/// J = sum_i X_i s11_i: one initial state (X_i = x_i(0)^2) or trace(P X0) for a diagonal
/// covariance X0.
struct DecoupledModes {
  Eigen::VectorXd stiffness;            ///< omega_i^2 > 0
  Eigen::VectorXd damping;              ///< gamma_i >= 0
  Eigen::VectorXd displacement_weight;  ///< q_i >= 0
  double velocity_weight = 0.0;         ///< b
  double control_weight = 1.0;          ///< c
  Eigen::VectorXd initial_variance;     ///< X_i >= 0, not all 0

  /// Mode i as one DampedMode.
  [[nodiscard]] DampedMode mode(Eigen::Index i) const;
  /// Checks sizes (all n >= 1), signs and finiteness.
  /// @throws std::invalid_argument naming the field and the index.
  void validate() const;
};

/// J* = sum_i X_i p11_i. O(n).
/// @throws as DecoupledModes::validate and damped_mode_lqr.
[[nodiscard]] double optimal_cost(const DecoupledModes& modes);

/// J of v_i = -(k x_i + d x_i') on every mode. O(n).
/// @throws as DecoupledModes::validate and mode_feedback_cost (a law that leaves a mode
///   unstable).
[[nodiscard]] double uniform_law_cost(const DecoupledModes& modes, double position_gain,
                                      double velocity_gain);

/// The slowest decay rate over the modes, -max Re s of the closed loop: of the optimal law,
/// and of a uniform law. O(n).
[[nodiscard]] double optimal_decay_rate(const DecoupledModes& modes);
[[nodiscard]] double uniform_law_decay_rate(const DecoupledModes& modes, double position_gain,
                                            double velocity_gain);

/// A uniform law and its cost.
struct UniformLaw {
  double position_gain = 0.0;  ///< k (0 for u = -d w_t)
  double velocity_gain = 0.0;  ///< d
  double cost = 0.0;           ///< J
};

/// The best u = -d w_t: a grid of 4 points per decade over 12 decades about the optimal
/// velocity gain of the mode that carries most of J*, then Brent's method on log d
/// (boost::math::tools::brent_find_minima, 40 bits) between the best grid point's neighbours.
/// @throws beamlqr::NumericalError if the best grid point is at the end of the grid.
[[nodiscard]] UniformLaw best_uniform_damping(const DecoupledModes& modes);

/// The best u = -(k w + d w_t) with k >= 0: Brent on log d over the minimum in k at each d,
/// the inner minimum by the same grid-then-Brent search on k about the larger of the lowest
/// excited omega_i^2 and the dominant mode's optimal position gain, against k = 0.
/// @throws as best_uniform_damping.
[[nodiscard]] UniformLaw best_uniform_law(const DecoupledModes& modes);

}  // namespace beamlqr::analytic
