// Modal state space (paper eqs. 36-39): block structure, poles, and independence of the
// input-output map from the normalisation of the shapes.
#include "beamlqr/fem/modal_state_space.hpp"

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "beamlqr/fem/loads.hpp"

namespace {
using namespace beamlqr::fem;
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

TEST_CASE("Modal state space blocks and poles", "[fem]") {
  const BeamModel model(BeamParameters{}, BoundaryCondition::ClampedClamped);
  const ModalModel modal = compute_modal_model(model, {6});
  const Eigen::MatrixXd input = distributed_actuator_matrix(model);
  const ModalStateSpace system = modal_state_space(modal, input);
  REQUIRE(system.A.rows() == 12);
  REQUIRE(system.B.rows() == 12);
  REQUIRE(system.B.cols() == 98);
  CHECK(system.A.topLeftCorner(6, 6).isZero(0.0));
  CHECK(system.A.topRightCorner(6, 6) == Eigen::MatrixXd::Identity(6, 6));
  CHECK(system.B.topRows(6).isZero(0.0));
  CHECK(system.B.bottomRows(6) == modal.shapes.transpose() * input);
  // Poles -zeta omega +- i omega sqrt(1 - zeta^2) of each damped mode (2x2 blocks).
  Eigen::EigenSolver<Eigen::MatrixXd> poles(system.A);
  for (int i = 0; i < 6; ++i) {
    const double omega = modal.frequencies(i), zeta = modal.damping_ratios(i);
    const std::complex<double> expected(-zeta * omega, omega * std::sqrt(1 - zeta * zeta));
    double nearest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 12; ++j)
      nearest = std::min(nearest, std::abs(poles.eigenvalues()(j) - expected));
    // Backward error ~eps ||A|| = eps omega_max^2, times the condition number
    // (1 + omega^2) / (2 omega) of the eigenvalue of the 2x2 block [[0, 1], [-omega^2, .]].
    const double omega_max = modal.frequencies(5);
    CHECK(nearest <= 16 * kEps * omega_max * omega_max * (1 + omega * omega) / (2 * omega));
  }
}

TEST_CASE("The input-output map does not depend on the normalisation", "[fem]") {
  const BeamModel model(BeamParameters{}, BoundaryCondition::ClampedFree);
  const Eigen::MatrixXd actuators = point_force_matrix(model, {1.0 / 3.0, 1.0});
  const ModalModel mass = compute_modal_model(model, {8});
  const ModalModel unit = compute_modal_model(model, {8, ModeNormalization::UnitMaximum});
  const ModalStateSpace a = modal_state_space(mass, actuators);
  const ModalStateSpace b = modal_state_space(unit, actuators);
  CHECK(a.A == b.A);  // Omega^2 and 2 zeta Omega only
  // Collocated static-like gain Phi M_m^{-1} Phi^T L_u, the same for any scaling of Phi.
  const Eigen::MatrixXd ga = actuators.transpose() * mass.shapes * a.B.bottomRows(8);
  const Eigen::MatrixXd gb = actuators.transpose() * unit.shapes * b.B.bottomRows(8);
  CHECK((ga - gb).cwiseAbs().maxCoeff() <= 1e3 * kEps * ga.cwiseAbs().maxCoeff());
}

TEST_CASE("modal_state_space rejects inconsistent input", "[fem]") {
  const BeamModel model(BeamParameters{}, BoundaryCondition::ClampedClamped);
  const ModalModel modal = compute_modal_model(model, {4});
  CHECK_THROWS_AS(modal_state_space(modal, Eigen::MatrixXd::Zero(97, 2)), std::invalid_argument);
  ModalModel empty;
  CHECK_THROWS_AS(modal_state_space(empty, Eigen::MatrixXd::Zero(0, 1)), std::invalid_argument);
  ModalModel short_mass = modal;
  short_mass.modal_mass.resize(3);
  CHECK_THROWS_AS(modal_state_space(short_mass, Eigen::MatrixXd::Zero(98, 1)),
                  std::invalid_argument);
  ModalModel massless = modal;
  massless.modal_mass(2) = 0.0;
  CHECK_THROWS_WITH(modal_state_space(massless, Eigen::MatrixXd::Zero(98, 1)),
                    Catch::Matchers::Contains("modal mass"));
}
