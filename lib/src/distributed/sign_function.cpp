#include "sign_function.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "dense_operations.hpp"

namespace beamlqr::distributed::detail {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// The relative step below which determinantal scaling stops helping and the unscaled,
// quadratically convergent tail takes over (as in care_sign_function.hpp).
constexpr double kScalingOffStep = 1e-2;

// The relative step d_k estimates the error of W_k, so that of W_{k+1} is ~ d_k^2: stop once
// d_k^2 <= order eps (Higham 2008, sec. 5.8).
double stopping_step(int order) { return std::sqrt(static_cast<double>(order) * kEpsilon); }

// ||next - previous||_1 / ||next||_1, through `work`; the absolute step for a zero iterate
// (a Lyapunov right-hand side that is exactly zero stays zero).
double relative_step(const DistributedMatrix& next, const DistributedMatrix& previous,
                     DistributedMatrix& work) {
  add(1.0, next, whole(next), false, 0.0, work, whole(work));
  add(-1.0, previous, whole(previous), false, 1.0, work, whole(work));
  const double next_norm = norm(next, whole(next), '1');
  const double step = norm(work, whole(work), '1');
  return next_norm > 0.0 ? step / next_norm : step;
}

}  // namespace

SignIteration riccati_sign_function(DistributedMatrix& W, int max_iterations) {
  const int order = W.rows(), n = order / 2;
  const ProcessGrid& grid = W.grid();
  DistributedMatrix V(grid, order, order), next(grid, order, order);
  SignIteration result;
  bool scaling = true;
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    result.iterations = iteration;
    add(1.0, W, whole(W), false, 0.0, V, whole(V));
    double log_abs_determinant = 0.0;
    if (!invert(V, log_abs_determinant)) {
      result.info = ComputationInfo::NumericalIssue;
      return result;
    }
    const double g = scaling ? std::exp(log_abs_determinant / order) : 1.0;
    // next = (W / g + g J V J) / 2, J V J = [-V22, V21; V12, -V11].
    const Block b11{0, 0, n, n}, b12{0, n, n, n}, b21{n, 0, n, n}, b22{n, n, n, n};
    add(-0.5 * g, V, b22, false, 0.0, next, b11);
    add(0.5 * g, V, b21, false, 0.0, next, b12);
    add(0.5 * g, V, b12, false, 0.0, next, b21);
    add(-0.5 * g, V, b11, false, 0.0, next, b22);
    add(0.5 / g, W, whole(W), false, 1.0, next, whole(next));
    symmetrize(next, V);
    const double step = relative_step(next, W, V);
    std::swap(W, next);
    if (!all_finite(W)) {
      result.info = ComputationInfo::NumericalIssue;
      return result;
    }
    if (step < kScalingOffStep) scaling = false;
    if (!scaling && step <= stopping_step(order)) {
      result.info = ComputationInfo::Success;
      return result;
    }
  }
  result.info = ComputationInfo::NoConvergence;
  return result;
}

SignIteration lyapunov_sign_function(DistributedMatrix& F, DistributedMatrix& C,
                                     int max_iterations) {
  const int n = F.rows();
  const ProcessGrid& grid = F.grid();
  DistributedMatrix V(grid, n, n), T(grid, n, n), U(grid, n, n);
  SignIteration result;
  bool scaling = true;
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    result.iterations = iteration;
    add(1.0, F, whole(F), false, 0.0, V, whole(V));
    double log_abs_determinant = 0.0;
    if (!invert(V, log_abs_determinant)) {
      result.info = ComputationInfo::NumericalIssue;
      return result;
    }
    const double c = scaling ? std::exp(log_abs_determinant / n) : 1.0;
    // C_{k+1} = (C / c + c V^T C V) / 2, symmetrized (the exact iterates are symmetric).
    multiply(1.0, C, false, V, false, 0.0, T);
    multiply(0.5 * c, V, true, T, false, 0.0, U);
    add(0.5 / c, C, whole(C), false, 1.0, U, whole(U));
    symmetrize(U, T);
    const double c_step = relative_step(U, C, T);
    std::swap(C, U);
    // F_{k+1} = (F / c + c V) / 2.
    add(0.5 * c, V, whole(V), false, 0.0, T, whole(T));
    add(0.5 / c, F, whole(F), false, 1.0, T, whole(T));
    const double f_step = relative_step(T, F, U);
    std::swap(F, T);
    if (!all_finite(F) || !all_finite(C)) {
      result.info = ComputationInfo::NumericalIssue;
      return result;
    }
    const double step = std::max(f_step, c_step);
    if (step < kScalingOffStep) scaling = false;
    if (!scaling && step <= stopping_step(n)) {
      result.info = ComputationInfo::Success;
      break;
    }
  }
  if (result.info != ComputationInfo::Success) result.info = ComputationInfo::NoConvergence;
  // C tends to -2 X for F^T X + X F = C_0.
  C.local() *= -0.5;
  return result;
}

}  // namespace beamlqr::distributed::detail
