#pragma once
/// @file
/// Continuous-time linear state-space model x' = A x + B u, y = C x + D u.

#include <Eigen/Dense>

namespace beamlqr::control {

/// A continuous-time linear time-invariant model x' = A x + B u, y = C x + D u with n
/// states, m inputs and p outputs. The sizes are checked once, on construction.
class StateSpace {
 public:
  /// Full model. @throws std::invalid_argument if A is not square and non-empty, if B, C,
  /// D do not conform (n x m, p x n, p x m, m >= 1, p >= 1), or on non-finite entries.
  StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D);

  /// Full-state output: C = I (n x n), D = 0. @throws as the full constructor.
  StateSpace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

  [[nodiscard]] const Eigen::MatrixXd& a() const { return a_; }
  [[nodiscard]] const Eigen::MatrixXd& b() const { return b_; }
  [[nodiscard]] const Eigen::MatrixXd& c() const { return c_; }
  [[nodiscard]] const Eigen::MatrixXd& d() const { return d_; }
  [[nodiscard]] Eigen::Index states() const { return a_.rows(); }
  [[nodiscard]] Eigen::Index inputs() const { return b_.cols(); }
  [[nodiscard]] Eigen::Index outputs() const { return c_.rows(); }

 private:
  Eigen::MatrixXd a_, b_, c_, d_;
};

}  // namespace beamlqr::control
