#include "beamlqr/fem/modal_state_space.hpp"

#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::fem {

ModalStateSpace modal_state_space(const ModalModel& modal,
                                  const Eigen::Ref<const Eigen::MatrixXd>& nodal_input) {
  const Eigen::Index m = modal.frequencies.size();
  require(m >= 1 && modal.shapes.cols() == m && modal.modal_mass.size() == m &&
              modal.damping_ratios.size() == m,
          "modal_state_space: inconsistent modal model (" + std::to_string(m) + " frequencies, " +
              std::to_string(modal.shapes.cols()) + " shapes, " +
              std::to_string(modal.modal_mass.size()) + " modal masses, " +
              std::to_string(modal.damping_ratios.size()) + " damping ratios)");
  require(nodal_input.rows() == modal.shapes.rows(),
          "modal_state_space: nodal_input has " + std::to_string(nodal_input.rows()) +
              " rows, the shapes have " + std::to_string(modal.shapes.rows()) + " DOFs");
  require((modal.modal_mass.array() > 0.0).all(),
          "modal_state_space: every modal mass must be > 0");

  // M_m^{-1} K_m = Omega^2 and M_m^{-1} C_m = 2 zeta Omega (eq. 37) for either normalisation;
  // the (2,1) block is -M_m^{-1} K_m, not the -M_m^{-1} K of paper eq. 39 (a typo).
  const Eigen::VectorXd omega = modal.frequencies;
  ModalStateSpace system;
  system.A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  system.A.topRightCorner(m, m).setIdentity();
  system.A.bottomLeftCorner(m, m).diagonal() = -omega.array().square();
  system.A.bottomRightCorner(m, m).diagonal() = -2.0 * modal.damping_ratios.array() * omega.array();
  system.B = Eigen::MatrixXd::Zero(2 * m, nodal_input.cols());
  system.B.bottomRows(m) =
      modal.modal_mass.cwiseInverse().asDiagonal() * (modal.shapes.transpose() * nodal_input);
  return system;
}

}  // namespace beamlqr::fem
