#pragma once
/// @file
/// The sampled time response every `sim` propagator returns.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::sim {

/// States x(t_k) at the requested output times, with how they were obtained.
/// The record starts as a failure and only the propagator sets `info` to Success; on an
/// integrator failure it holds the outputs reached before the failure (times.size() ==
/// states.cols() always) and `message` says what stopped it.
struct Trajectory {
  Eigen::VectorXd times;   ///< output times t_k [s], strictly increasing, times(0) = t_0
  Eigen::MatrixXd states;  ///< column k is x(t_k); states.col(0) is the initial state
  ComputationInfo info = ComputationInfo::NumericalIssue;
  std::string method;  ///< "eigendecomposition", "matrix-exponential", "gsl-rk8pd", ...
  long steps = 0;      ///< integrator steps, or matrix exponentials formed (exact path)
  /// 2-norm condition number of the unit-column eigenvector matrix of the balanced
  /// closed-loop matrix (exact path only; NaN elsewhere, +inf if defective).
  double eigenvector_condition = std::numeric_limits<double>::quiet_NaN();
  std::string message;  ///< one line, empty on success
};

}  // namespace beamlqr::sim
