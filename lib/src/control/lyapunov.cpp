#include "beamlqr/control/lyapunov.hpp"

#include <string>

#include "hamiltonian_balancing.hpp"
#include "real_schur.hpp"
#include "text.hpp"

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
  // Symmetric to working precision: a defect above a few ulps of ||Q|| is a user error.
  const double asymmetry = (Q - Q.transpose()).cwiseAbs().maxCoeff();
  const double tolerance = 16.0 * Eigen::NumTraits<double>::epsilon() * Q.cwiseAbs().maxCoeff();
  require(asymmetry <= tolerance, "solve_lyapunov: Q is not symmetric (max |Q - Q^T| = " +
                                      detail::to_text(asymmetry) + ")");
  // Balanced coordinates x = D x~ (powers of two, exact): A~ = D^-1 A D, Q~ = D Q D,
  // X = D^-1 X~ D^-1, for the stiff models whose entries span many orders of magnitude.
  const Eigen::VectorXd d = detail::balance_hamiltonian(A, Eigen::MatrixXd(0, n), Q);
  const Eigen::VectorXd d_inverse = d.cwiseInverse();
  const Eigen::MatrixXd balanced_q = d.asDiagonal() * Q * d.asDiagonal();
  const Eigen::MatrixXd balanced_x =
      make_lyapunov_solver(d_inverse.asDiagonal() * A * d.asDiagonal()).solve(balanced_q);
  return d_inverse.asDiagonal() * balanced_x * d_inverse.asDiagonal();
}

}  // namespace beamlqr::control
