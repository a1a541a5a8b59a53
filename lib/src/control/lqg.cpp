#include "beamlqr/control/lqg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/control/lyapunov.hpp"

namespace beamlqr::control {
namespace {

using Matrix = Eigen::MatrixXd;

void require_success(const CareResult& result, const std::string& what) {
  if (result.info != ComputationInfo::Success) {
    throw NumericalError("lqg: the " + what + " is not proved stabilizing (" +
                         to_string(result.info) + "): " + result.info_detail);
  }
}

// Eigenvalues of M after a diagonal similarity of powers of two (exact) that balances it, as
// static_gain_cost balances its closed loop: the stiff beam's entries span 1 to omega_max^2.
Eigen::VectorXcd balanced_eigenvalues(const Matrix& M, const Matrix& weight) {
  const Eigen::VectorXd d = detail::balance_hamiltonian(M, Matrix(0, M.rows()), weight);
  const Matrix balanced = d.cwiseInverse().asDiagonal() * M * d.asDiagonal();
  return make_lyapunov_solver(balanced).eigenvalues();
}

}  // namespace

StateSpace LqgResult::controller() const {
  return StateSpace(controller_A, controller_B, controller_C,
                    Matrix::Zero(controller_C.rows(), controller_B.cols()));
}

LqgResult lqg(const Eigen::Ref<const Eigen::MatrixXd>& A,
              const Eigen::Ref<const Eigen::MatrixXd>& B,
              const Eigen::Ref<const Eigen::MatrixXd>& G,
              const Eigen::Ref<const Eigen::MatrixXd>& C,
              const Eigen::Ref<const Eigen::MatrixXd>& Q,
              const Eigen::Ref<const Eigen::MatrixXd>& R,
              const Eigen::Ref<const Eigen::MatrixXd>& W,
              const Eigen::Ref<const Eigen::MatrixXd>& V, const CareOptions& options) {
  LqgResult result;
  result.regulator = solve_care(A, B, Q, R, options);
  require_success(result.regulator, "regulator");
  result.filter = kalman_filter(A, G, C, W, V, options);
  require_success(result.filter.dual, "filter");
  const Eigen::Index n = A.rows();
  const Matrix& K = result.regulator.gain;
  const Matrix& L = result.filter.L;
  const Matrix BK = B * K, LC = L * C;
  result.controller_A = A - BK - LC;
  result.controller_B = L;
  result.controller_C = -K;
  result.closed_loop.resize(2 * n, 2 * n);
  result.closed_loop << A, -BK, LC, result.controller_A;

  // (x, e = x - x^): x' = (A - B K) x + B K e + G w, e' = (A - L C) e + G w - L v.
  Matrix triangular = Matrix::Zero(2 * n, 2 * n);
  triangular.topLeftCorner(n, n) = A - BK;
  triangular.topRightCorner(n, n) = BK;
  triangular.bottomRightCorner(n, n) = A - LC;
  const Eigen::Index q = G.cols(), p = C.rows();
  Matrix noise_input = Matrix::Zero(2 * n, q + p);
  noise_input.topLeftCorner(n, q) = G;
  noise_input.bottomLeftCorner(n, q) = G;
  noise_input.bottomRightCorner(n, p) = -L;
  Matrix intensity = Matrix::Zero(q + p, q + p);
  intensity.topLeftCorner(q, q) = (W + W.transpose()) / 2.0;
  intensity.bottomRightCorner(p, p) = (V + V.transpose()) / 2.0;
  Matrix noise = noise_input * intensity * noise_input.transpose();
  noise = (noise + noise.transpose().eval()) / 2.0;
  // u = -K x^ = -K (x - e): x^T Q x + u^T R u = [x; e]^T [Q + S, -S; -S, S] [x; e], S = K^T R K.
  Matrix S = K.transpose() * R * K;
  S = (S + S.transpose().eval()) / 2.0;
  Matrix weight(2 * n, 2 * n);
  weight << (Q + Q.transpose()) / 2.0 + S, -S, -S, S;

  result.closed_loop_poles = balanced_eigenvalues(result.closed_loop, weight);
  // The union of the two spectra, which the separation principle says the loop has.
  Eigen::VectorXcd separated(2 * n);
  separated << result.regulator.closed_loop_poles, result.filter.E;
  result.separation_defect = 0.0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    result.separation_defect =
        std::max(result.separation_defect,
                 (separated.array() - result.closed_loop_poles(i)).abs().minCoeff());
  }

  // The state covariance X of the closed loop, Acl X + X Acl^T + noise = 0, in coordinates
  // balanced by a diagonal similarity of powers of two (exact, as static_gain_cost): with
  // M = Acl^T the equation is M^T X + X M + noise = 0, and x = D x~ maps M to D^-1 M D,
  // noise to D noise D and X to D X D.
  const Matrix loop_transpose = triangular.transpose();
  const Eigen::VectorXd d = detail::balance_hamiltonian(loop_transpose, Matrix(0, 2 * n), noise);
  const Eigen::VectorXd d_inverse = d.cwiseInverse();
  const Matrix balanced_loop = d_inverse.asDiagonal() * loop_transpose * d.asDiagonal();
  const Matrix balanced_noise = d.asDiagonal() * noise * d.asDiagonal();
  const LyapunovSolver solver = make_lyapunov_solver(balanced_loop);
  Matrix balanced_x = solver.solve(balanced_noise);
  // One step of iterative refinement on the kept Schur form (as static_gain_cost).
  const Matrix product = balanced_loop.transpose() * balanced_x;
  const Matrix residual = product + product.transpose() + balanced_noise;
  balanced_x += solver.solve(residual);
  const Matrix X = d_inverse.asDiagonal() * balanced_x * d_inverse.asDiagonal();
  result.cost = (weight * X).trace();
  result.cost_lyapunov_residual = lyapunov_relative_residual<double>(loop_transpose, noise, X);
  // First order, balanced coordinates: ||dX~|| <= ||Omega^-1|| (||residual|| + its rounding
  // 2 (2n) eps ||M~|| ||X~||), ||Omega^-1|| estimated on the Schur form; the cost moves by
  // |tr(W~ dX~)| <= ||W~||_F ||dX~||_F, W~ = D^-1 weight D^-1.
  const Matrix final_product = balanced_loop.transpose() * balanced_x;
  const double residual_norm = (final_product + final_product.transpose() + balanced_noise).norm() +
                               4.0 * static_cast<double>(n) *
                                   std::numeric_limits<double>::epsilon() * balanced_loop.norm() *
                                   balanced_x.norm();
  const Matrix balanced_weight = d_inverse.asDiagonal() * weight * d_inverse.asDiagonal();
  result.cost_error_estimate = solver.inverse_operator_norm_estimate() * residual_norm *
                               balanced_weight.norm() / std::abs(result.cost);
  const Matrix process = G * intensity.topLeftCorner(q, q) * G.transpose();
  result.cost_from_riccati = (result.regulator.P * process).trace() + (result.filter.P * S).trace();
  return result;
}

}  // namespace beamlqr::control
