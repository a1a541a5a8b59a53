#pragma once
// The problems with known, well-conditioned stabilizing solutions and the checks shared by
// the scaling tests (care_scaling_test.cpp) and the scaling fuzz target.
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace beamlqr::testing {

struct RiccatiCase {
  std::string name;
  Eigen::MatrixXd A, B, Q, R;
};

// Controllable and observable, condition ~ 1 to 40.
inline std::vector<RiccatiCase> small_riccati_cases() {
  using Eigen::MatrixXd;
  std::vector<RiccatiCase> list;
  // Scalar: a = 1, b = 1, q = 1, r = 1: p = 1 + sqrt 2.
  list.push_back({"scalar", MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1),
                  MatrixXd::Ones(1, 1)});
  // Double integrator: P = [[sqrt 3, 1], [1, sqrt 3]], gain [1, sqrt 3].
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  list.push_back({"double integrator", A, B, MatrixXd::Identity(2, 2), MatrixXd::Ones(1, 1)});
  // A lightly damped oscillator with an off-diagonal weight.
  MatrixXd A2(2, 2), Q2(2, 2);
  A2 << 0, 1, -2, -0.1;
  Q2 << 2, 0.5, 0.5, 1;
  list.push_back({"oscillator", A2, B, Q2, MatrixXd::Constant(1, 1, 0.25)});
  return list;
}

// Whether M 2^exponent is exact: every nonzero entry stays a normal number.
inline bool scales_exactly(const Eigen::MatrixXd& M, int exponent) {
  for (const double x : M.reshaped()) {
    if (x == 0.0) continue;
    const double y = std::ldexp(x, exponent);
    if (!std::isfinite(y) || std::abs(y) < std::numeric_limits<double>::min()) return false;
  }
  return true;
}

// A refusal must name the precision limit of double, not a property of the problem.
inline bool names_precision_limit(const std::string& message) {
  return message.find("working precision") != std::string::npos ||
         message.find("double range") != std::string::npos ||
         message.find("too far apart") != std::string::npos;
}

}  // namespace beamlqr::testing
