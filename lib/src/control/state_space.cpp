#include "beamlqr/control/state_space.hpp"

#include <string>
#include <utility>

#include "beamlqr/core/error.hpp"

namespace beamlqr::control {
namespace {

std::string size_text(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

}  // namespace

StateSpace::StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D)
    : a_(std::move(A)), b_(std::move(B)), c_(std::move(C)), d_(std::move(D)) {
  const Eigen::Index n = a_.rows();
  require(n > 0 && a_.cols() == n,
          "StateSpace: A must be square and non-empty, got " + size_text(a_));
  require(b_.rows() == n && b_.cols() > 0, "StateSpace: B must have " + std::to_string(n) +
                                               " rows and at least one column, got " +
                                               size_text(b_));
  require(c_.cols() == n && c_.rows() > 0, "StateSpace: C must have " + std::to_string(n) +
                                               " columns and at least one row, got " +
                                               size_text(c_));
  require(d_.rows() == c_.rows() && d_.cols() == b_.cols(),
          "StateSpace: D must be " + std::to_string(c_.rows()) + " x " + std::to_string(b_.cols()) +
              ", got " + size_text(d_));
  require(a_.allFinite() && b_.allFinite() && c_.allFinite() && d_.allFinite(),
          "StateSpace: A, B, C, D must have finite entries");
}

// By reference: the full constructor copies A and B once, and reads their sizes here.
StateSpace::StateSpace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B)
    : StateSpace(A, B, Eigen::MatrixXd::Identity(A.rows(), A.rows()),
                 Eigen::MatrixXd::Zero(A.rows(), B.cols())) {}

}  // namespace beamlqr::control
