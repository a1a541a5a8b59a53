#include "beamlqr/control/detail/care_equation.hpp"

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/control/detail/input_checks.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::control::detail {
namespace {

using Matrix = Eigen::MatrixXd;

void require_size(const std::string& function, const char* name, const Eigen::Ref<const Matrix>& M,
                  Eigen::Index rows, Eigen::Index cols) {
  require(M.rows() == rows && M.cols() == cols, function + ": " + name + " must be " +
                                                    std::to_string(rows) + " x " +
                                                    std::to_string(cols) + ", got " + size_text(M));
}

}  // namespace

void check_care_inputs(const std::string& function, const Eigen::Ref<const Matrix>& A,
                       const Eigen::Ref<const Matrix>& B, const Eigen::Ref<const Matrix>& Q,
                       const Eigen::Ref<const Matrix>& R, const Matrix* N) {
  const Eigen::Index n = A.rows(), m = B.cols();
  require(n > 0 && A.cols() == n,
          function + ": A must be square and non-empty, got " + size_text(A));
  require(B.rows() == n && m > 0, function + ": B must have " + std::to_string(n) +
                                      " rows and at least one column, got " + size_text(B));
  require_size(function, "Q", Q, n, n);
  require_size(function, "R", R, m, m);
  if (N != nullptr) require_size(function, "N", *N, n, m);
  require(A.allFinite(), function + ": A has non-finite entries");
  require(B.allFinite(), function + ": B has non-finite entries");
  require(Q.allFinite(), function + ": Q has non-finite entries");
  require(R.allFinite(), function + ": R has non-finite entries");
  require(N == nullptr || N->allFinite(), function + ": N has non-finite entries");
  require_symmetric(function, "Q", Q);
  require_symmetric(function, "R", R);
}

RiccatiData prepare_care_equation(const std::string& function, const Eigen::Ref<const Matrix>& A,
                                  const Eigen::Ref<const Matrix>& B,
                                  const Eigen::Ref<const Matrix>& Q,
                                  const Eigen::Ref<const Matrix>& R, const Matrix* N) {
  RiccatiData data;
  const Matrix R_symmetric = (R + R.transpose()) / 2.0;
  data.cholesky.compute(R_symmetric);
  // A numerically singular R would make G unbounded.
  require(positive_definite(data.cholesky, R_symmetric), function + ": R is not positive definite");
  data.A = A;
  data.Q = (Q + Q.transpose()) / 2.0;
  data.Bt = data.cholesky.matrixL().solve(B.transpose());
  if (N != nullptr) {
    data.Nt = data.cholesky.matrixL().solve(N->transpose());
    data.A.noalias() -= data.Bt.transpose() * data.Nt;
    data.Q.noalias() -= data.Nt.transpose() * data.Nt;
    data.Q = (data.Q + data.Q.transpose().eval()) / 2.0;
  }
  return data;
}

BalancedEquation balanced_equation(const RiccatiData& data, bool balance) {
  BalancedEquation eq;
  eq.d =
      balance ? balance_hamiltonian(data.A, data.Bt, data.Q) : Eigen::VectorXd::Ones(data.A.rows());
  eq.A = eq.d.cwiseInverse().asDiagonal() * data.A * eq.d.asDiagonal();
  eq.Bt = data.Bt * eq.d.cwiseInverse().asDiagonal();
  eq.Q = eq.d.asDiagonal() * data.Q * eq.d.asDiagonal();
  eq.G = eq.Bt.transpose() * eq.Bt;
  return eq;
}

void throw_no_stabilizing_solution(const std::string& function, const std::string& detail_text) {
  throw NumericalError(
      function + ": no stabilizing solution: " + detail_text +
      " (the Hamiltonian has eigenvalues on or numerically at the imaginary axis: a mode "
      "there is not stabilizable by B or not detectable through Q)");
}

}  // namespace beamlqr::control::detail
