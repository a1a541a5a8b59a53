#include "beamlqr/control/riccati_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace beamlqr::control {
namespace {

// floor(x / d) for either sign (d > 0), so that floor_divide(x + d k, d) = floor_divide(x, d) + k.
int floor_divide(int x, int d) { return x >= 0 ? x / d : -((d - 1 - x) / d); }
int floor_half(int x) { return floor_divide(x, 2); }
// The nearest multiple of kRiccatiScalingQuantum.
int quantized(int x) {
  return kRiccatiScalingQuantum *
         floor_divide(x + kRiccatiScalingQuantum / 2, kRiccatiScalingQuantum);
}

}  // namespace

namespace {

// The time and solution exponents before rounding to the quantum (choose_riccati_scaling).
RiccatiScaling unrounded_time_and_solution(std::optional<int> a, std::optional<int> g,
                                           std::optional<int> q) {
  RiccatiScaling scaling;
  if (q && g) {
    const int s = floor_half(*q + *g);
    scaling.time = a ? std::max(*a, s) : s;
    scaling.solution = floor_half(*q - *g);
  } else if (g) {  // Q = 0: P vanishes for a stable A and is ~ ||A|| / ||G|| otherwise
    scaling.time = a ? *a : 0;
    scaling.solution = a ? *a - *g : -*g;
  } else if (q) {  // no control: the Lyapunov scale ||Q|| / ||A||
    scaling.time = a ? *a : 0;
    scaling.solution = *q - scaling.time;
  } else if (a) {
    scaling.time = *a;
  }
  return scaling;
}

}  // namespace

std::optional<int> max_exponent(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  const double largest = M.size() == 0 ? 0.0 : M.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return std::nullopt;
  return std::ilogb(largest);
}

RiccatiScaling choose_riccati_scaling(std::optional<int> a, std::optional<int> g,
                                      std::optional<int> q) {
  RiccatiScaling scaling = unrounded_time_and_solution(a, g, q);
  scaling.time = quantized(scaling.time);
  scaling.solution = quantized(scaling.solution);
  return scaling;
}

RiccatiScaling choose_riccati_scaling(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                      const Eigen::Ref<const Eigen::MatrixXd>& R) {
  const std::optional<int> a = max_exponent(A), b = max_exponent(B), q = max_exponent(Q),
                           r = max_exponent(R);
  // g: ||B R^-1 B^T|| ~ ||B||^2 / ||R||, empty when B = 0 (R is positive definite: r exists).
  std::optional<int> g;
  if (b && r) g = 2 * *b - *r;
  RiccatiScaling scaling = unrounded_time_and_solution(a, g, q);
  if (q && g) {
    // ||G~|| = 2^(s - time) <= 1 is shared between B~ ~ sqrt(G~) and R~ ~ 1, so that neither
    // leaves the double range before G~ itself would.
    scaling.input = *b + floor_half(scaling.time - floor_half(*q + *g));
  } else if (g) {
    scaling.input = *b;
  } else if (q && r) {  // no control: R~ ~ 1
    scaling.input = floor_half(*r - scaling.solution + scaling.time);
  }
  scaling.time = quantized(scaling.time);
  scaling.solution = quantized(scaling.solution);
  scaling.input = quantized(scaling.input);
  return scaling;
}

Eigen::MatrixXd scaled_by_power_of_two(const Eigen::Ref<const Eigen::MatrixXd>& M, int exponent) {
  return M.unaryExpr([exponent](double entry) { return std::ldexp(entry, exponent); });
}

}  // namespace beamlqr::control
