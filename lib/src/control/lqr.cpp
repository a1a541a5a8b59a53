#include "beamlqr/control/lqr.hpp"

#include <string>

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/control/detail/input_checks.hpp"
#include "beamlqr/control/lyapunov.hpp"

namespace beamlqr::control {
namespace {

using detail::size_text;

void require_size(const char* name, const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index rows,
                  Eigen::Index cols) {
  require(M.rows() == rows && M.cols() == cols, std::string("static_gain_cost: ") + name +
                                                    " must be " + std::to_string(rows) + " x " +
                                                    std::to_string(cols) + ", got " + size_text(M));
  require(M.allFinite(), std::string("static_gain_cost: ") + name + " has non-finite entries");
}

}  // namespace

CareResult lqr(const Eigen::Ref<const Eigen::MatrixXd>& A,
               const Eigen::Ref<const Eigen::MatrixXd>& B,
               const Eigen::Ref<const Eigen::MatrixXd>& Q,
               const Eigen::Ref<const Eigen::MatrixXd>& R, const CareOptions& options) {
  return solve_care(A, B, Q, R, options);
}

CareResult lqr(const StateSpace& model, const Eigen::Ref<const Eigen::MatrixXd>& Q,
               const Eigen::Ref<const Eigen::MatrixXd>& R, const CareOptions& options) {
  return solve_care(model.a(), model.b(), Q, R, options);
}

StaticGainCost static_gain_cost(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::MatrixXd>& B,
                                const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                const Eigen::Ref<const Eigen::MatrixXd>& R,
                                const Eigen::Ref<const Eigen::MatrixXd>& F,
                                const Eigen::Ref<const Eigen::VectorXd>& x0) {
  const Eigen::Index n = A.rows(), m = B.cols();
  require(n > 0 && A.cols() == n,
          "static_gain_cost: A must be square and non-empty, got " + size_text(A));
  require_size("A", A, n, n);
  require(m > 0, "static_gain_cost: B must have at least one column");
  require_size("B", B, n, m);
  require_size("Q", Q, n, n);
  require_size("R", R, m, m);
  require_size("F", F, m, n);
  require(x0.size() == n && x0.allFinite(), "static_gain_cost: x0 must be a finite vector of " +
                                                std::to_string(n) + " entries, got " +
                                                std::to_string(x0.size()));
  const Eigen::MatrixXd closed_loop = A - B * F;
  Eigen::MatrixXd weight = Q + F.transpose() * R * F;
  weight = (weight + weight.transpose().eval()) / 2.0;
  detail::require_symmetric("static_gain_cost", "Q", Q);
  detail::require_symmetric("static_gain_cost", "R", R);
  // Balanced coordinates x = D x~ (as in solve_care): stiff modal models have entries from
  // 1 to omega_max^2 in A - B F, and the Lyapunov solve in the caller's coordinates would
  // lose those orders of magnitude in the small entries of X.
  const Eigen::VectorXd d = detail::balance_hamiltonian(closed_loop, Eigen::MatrixXd(0, n), weight);
  const Eigen::VectorXd d_inverse = d.cwiseInverse();
  const Eigen::MatrixXd balanced_loop = d_inverse.asDiagonal() * closed_loop * d.asDiagonal();
  const LyapunovSolver solver = make_lyapunov_solver(balanced_loop);
  StaticGainCost cost;
  cost.closed_loop_poles = solver.eigenvalues();
  if (!(cost.closed_loop_poles.real().maxCoeff() < 0.0)) return cost;
  cost.stabilizing = true;
  const Eigen::MatrixXd balanced_weight = d.asDiagonal() * weight * d.asDiagonal();
  Eigen::MatrixXd balanced_x = solver.solve(balanced_weight);
  // One step of iterative refinement on the kept Schur form (no new factorization): the
  // residual of the first solve is a few hundred eps on stiff models, the refined one O(n eps).
  const Eigen::MatrixXd product = balanced_loop.transpose() * balanced_x;
  const Eigen::MatrixXd residual = product + product.transpose() + balanced_weight;
  balanced_x += solver.solve(residual);
  cost.X = d_inverse.asDiagonal() * balanced_x * d_inverse.asDiagonal();
  cost.J = x0.dot(cost.X * x0);
  cost.relative_residual = lyapunov_relative_residual<double>(closed_loop, weight, cost.X);
  return cost;
}

}  // namespace beamlqr::control
