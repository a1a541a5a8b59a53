#include "beamlqr/control/kalman_filter.hpp"

#include <algorithm>
#include <string>

#include "beamlqr/control/detail/input_checks.hpp"

namespace beamlqr::control {
namespace {

using detail::size_text;
using Matrix = Eigen::MatrixXd;
constexpr const char* kFunction = "kalman_filter";

void require_size(const char* name, const Eigen::Ref<const Matrix>& M, Eigen::Index rows,
                  Eigen::Index cols) {
  require(M.rows() == rows && M.cols() == cols, std::string(kFunction) + ": " + name + " must be " +
                                                    std::to_string(rows) + " x " +
                                                    std::to_string(cols) + ", got " + size_text(M));
  require(M.allFinite(), std::string(kFunction) + ": " + name + " has non-finite entries");
}

// Every check of solve_care, made first in the filter's own names, so that no message of the
// dual's (B, Q, R) reaches the caller.
void check_inputs(const Eigen::Ref<const Matrix>& A, const Eigen::Ref<const Matrix>& G,
                  const Eigen::Ref<const Matrix>& C, const Eigen::Ref<const Matrix>& W,
                  const Eigen::Ref<const Matrix>& V, const Matrix* N, const CareOptions& options) {
  const Eigen::Index n = A.rows(), q = G.cols(), p = C.rows();
  require(n > 0 && A.cols() == n,
          std::string(kFunction) + ": A must be square and non-empty, got " + size_text(A));
  require(A.allFinite(), std::string(kFunction) + ": A has non-finite entries");
  require(G.rows() == n && q > 0, std::string(kFunction) + ": G must have " + std::to_string(n) +
                                      " rows and at least one column, got " + size_text(G));
  require(C.cols() == n && p > 0, std::string(kFunction) + ": C must have " + std::to_string(n) +
                                      " columns and at least one row, got " + size_text(C));
  require_size("G", G, n, q);
  require_size("C", C, p, n);
  require_size("W", W, q, q);
  require_size("V", V, p, p);
  if (N != nullptr) require_size("N", *N, q, p);
  detail::require_symmetric(kFunction, "W", W);
  detail::require_symmetric(kFunction, "V", V);
  const Matrix V_symmetric = (V + V.transpose()) / 2.0;
  const Eigen::LLT<Matrix> cholesky(V_symmetric);
  require(detail::positive_definite(cholesky, V_symmetric),
          std::string(kFunction) + ": V (the sensor noise intensity) is not positive definite");
  require(std::find(kCareMethods.begin(), kCareMethods.end(), options.method) != kCareMethods.end(),
          std::string(kFunction) + ": options.method is not a CareMethod");
  detail::require_iteration_options(kFunction, options.max_iterations, options.max_refinement_steps,
                                    options.refinement_target);
  require(options.max_forward_error > 0.0, std::string(kFunction) +
                                               ": options.max_forward_error must be > 0, got " +
                                               detail::to_text(options.max_forward_error));
}

// Q_d = G W G^T of the dual regulator, exactly symmetric (solve_care symmetrizes its Q the
// same way, so symmetric data pass through unchanged: G = I gives Q_d = W bit for bit).
Matrix process_noise_intensity(const Eigen::Ref<const Matrix>& G,
                               const Eigen::Ref<const Matrix>& W) {
  const Matrix W_symmetric = (W + W.transpose()) / 2.0;
  const Matrix GW = G * W_symmetric;
  Matrix Q = GW * G.transpose();
  return (Q + Q.transpose().eval()) / 2.0;
}

KalmanResult from_dual(CareResult&& dual) {
  KalmanResult result;
  result.L = dual.gain.transpose();
  result.P = dual.P;
  result.E = dual.closed_loop_poles;
  result.dual = std::move(dual);
  return result;
}

}  // namespace

std::string KalmanResult::report() const { return "kalman filter: " + dual.report(); }

KalmanResult kalman_filter(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::MatrixXd>& G,
                           const Eigen::Ref<const Eigen::MatrixXd>& C,
                           const Eigen::Ref<const Eigen::MatrixXd>& W,
                           const Eigen::Ref<const Eigen::MatrixXd>& V, const CareOptions& options) {
  check_inputs(A, G, C, W, V, nullptr, options);
  // The regulator of the dual data (Kalman 1960): A_d = A^T, B_d = C^T, Q_d = G W G^T, R_d = V.
  const Matrix A_dual = A.transpose();
  const Matrix B_dual = C.transpose();
  return from_dual(solve_care(A_dual, B_dual, process_noise_intensity(G, W), V, options));
}

KalmanResult kalman_filter(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::MatrixXd>& G,
                           const Eigen::Ref<const Eigen::MatrixXd>& C,
                           const Eigen::Ref<const Eigen::MatrixXd>& W,
                           const Eigen::Ref<const Eigen::MatrixXd>& V,
                           const Eigen::Ref<const Eigen::MatrixXd>& N, const CareOptions& options) {
  const Matrix N_copy = N;
  check_inputs(A, G, C, W, V, &N_copy, options);
  // As above with the dual cross term N_d = G N (n x p): the dual gain
  // V^-1 (C P + N^T G^T) is L^T.
  const Matrix A_dual = A.transpose();
  const Matrix B_dual = C.transpose();
  const Matrix N_dual = G * N_copy;
  return from_dual(solve_care(A_dual, B_dual, process_noise_intensity(G, W), V, N_dual, options));
}

}  // namespace beamlqr::control
