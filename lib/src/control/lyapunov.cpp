#include "beamlqr/control/lyapunov.hpp"

#include <string>

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/control/detail/input_checks.hpp"
#include "beamlqr/control/detail/text.hpp"
#include "beamlqr/control/riccati_scaling.hpp"
#include "real_schur.hpp"

namespace beamlqr::control {

LyapunovSolver make_lyapunov_solver(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  require(A.rows() == A.cols() && A.rows() > 0,
          "make_lyapunov_solver: A must be square and non-empty, got " + std::to_string(A.rows()) +
              " x " + std::to_string(A.cols()));
  require(A.allFinite(), "make_lyapunov_solver: A has non-finite entries");
  detail::RealSchurForm schur = detail::real_schur(A);
  return LyapunovSolver(std::move(schur.schur_form), std::move(schur.schur_vectors));
}

Eigen::MatrixXd solve_lyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  const Eigen::Index n = A.rows();
  require(A.cols() == n && n > 0, "solve_lyapunov: A must be square and non-empty, got " +
                                      std::to_string(A.rows()) + " x " + std::to_string(A.cols()));
  require(Q.rows() == n && Q.cols() == n,
          "solve_lyapunov: Q must be " + std::to_string(n) + " x " + std::to_string(n) + ", got " +
              std::to_string(Q.rows()) + " x " + std::to_string(Q.cols()));
  require(A.allFinite(), "solve_lyapunov: A has non-finite entries");
  require(Q.allFinite(), "solve_lyapunov: Q has non-finite entries");
  detail::require_symmetric("solve_lyapunov", "Q", Q);
  // The equation is homogeneous: A = 2^t A~, Q = 2^(t + s) Q~ give X = 2^s X~ exactly
  // (riccati_scaling.hpp without control), so data of any magnitude are solved near unit
  // scale. Then balanced coordinates x = D x~ (powers of two, exact): A~ = D^-1 A D,
  // Q~ = D Q D, X = D^-1 X~ D^-1, for the stiff models whose entries span many orders.
  const RiccatiScaling scaling =
      choose_riccati_scaling(A, Eigen::MatrixXd(n, 0), Q, Eigen::MatrixXd(0, 0));
  const Eigen::MatrixXd scaled_a = scaled_by_power_of_two(A, -scaling.time);
  const Eigen::MatrixXd scaled_q = scaled_by_power_of_two(Q, -scaling.state_weight());
  const Eigen::VectorXd d = detail::balance_hamiltonian(scaled_a, Eigen::MatrixXd(0, n), scaled_q);
  const Eigen::VectorXd d_inverse = d.cwiseInverse();
  const Eigen::MatrixXd balanced_q = d.asDiagonal() * scaled_q * d.asDiagonal();
  const Eigen::MatrixXd balanced_x =
      make_lyapunov_solver(d_inverse.asDiagonal() * scaled_a * d.asDiagonal()).solve(balanced_q);
  const Eigen::MatrixXd X = scaled_by_power_of_two(
      d_inverse.asDiagonal() * balanced_x * d_inverse.asDiagonal(), scaling.solution);
  if (!X.allFinite())
    throw NumericalError(
        "solve_lyapunov: the solution overflows the double range in the caller's units "
        "(rescale A or Q)");
  return X;
}

}  // namespace beamlqr::control
