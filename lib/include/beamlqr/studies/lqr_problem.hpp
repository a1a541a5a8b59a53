#pragma once
/// @file
/// The modal LQR problem every control study builds (make_beam_study; make_lqr_problem gives
/// the paper's set-up of one actuator layout).

#include <Eigen/Dense>

namespace beamlqr::studies {

/// x' = A x + B u in modal coordinates x = (q_m, q_m'), all modes kept, with the study's
/// weights and the paper's initial condition.
struct LqrProblem {
  Eigen::MatrixXd A;   ///< 2m x 2m, fem::modal_state_space
  Eigen::MatrixXd B;   ///< 2m x inputs
  Eigen::MatrixXd Q;   ///< state weight on x
  Eigen::MatrixXd R;   ///< input weight
  Eigen::VectorXd x0;  ///< first min(15, m) modal displacements 1e-5, all else 0
};

}  // namespace beamlqr::studies
