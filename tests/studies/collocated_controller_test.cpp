// The collocated decentralized controller of Section 3.4.3: the inherited gain is the
// projection onto the sensor row, the loop is passive (stable by its eigenvalues), it costs
// no less than the LQR it inherits from, and the scale search finds a known optimum.
#include "beamlqr/studies/collocated_controller.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <utility>
#include <vector>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/closed_loop_study.hpp"
#include "beamlqr/studies/nodal_gains.hpp"
#include "studies/small_beam_study.hpp"

namespace {

using beamlqr::studies::ActuatorLayout;
using beamlqr::studies::BeamStudy;
using beamlqr::studies::NodalLoads;
using beamlqr::studies::PointForces;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Six elements, point actuators at the given fractions of the length.
BeamStudy point_study(std::vector<double> fractions) {
  return beamlqr::test::small_study(
      PointForces{}, 6, beamlqr::fem::ModeNormalization::MassNormalized, std::move(fractions));
}

}  // namespace

TEST_CASE("inherited collocated gain: the diagonal entry at a node, a projection between",
          "[studies][collocated]") {
  // x = 1/2 is node 3 of 6 (load vector = unit vector); x = 1/3 is node 2; x = 0.4 lies
  // inside element 2 (consistent Hermite load on four DOFs).
  const BeamStudy study = point_study({0.5, 0.4});
  const auto dofs = study.model.free_dofs();
  const MatrixXd velocity_gain = MatrixXd::Random(2, dofs);
  const VectorXd gains =
      beamlqr::studies::inherited_collocated_gains(velocity_gain, study.nodal_input);
  CHECK(gains(0) == velocity_gain(0, study.model.free_index(6)));
  const VectorXd load = study.nodal_input.col(1);
  CHECK(gains(1) == Approx(velocity_gain.row(1).dot(load) / load.squaredNorm()));
  CHECK_THROWS_AS(
      beamlqr::studies::inherited_collocated_gains(MatrixXd::Zero(3, dofs), study.nodal_input),
      std::invalid_argument);
  MatrixXd zero_load = study.nodal_input;
  zero_load.col(1).setZero();
  CHECK_THROWS_AS(beamlqr::studies::inherited_collocated_gains(velocity_gain, zero_load),
                  std::invalid_argument);
  CHECK_THROWS_AS(
      beamlqr::studies::collocated_modal_gain(VectorXd::Ones(3), study.nodal_input, study.modal),
      std::invalid_argument);
}

TEST_CASE("collocated controller inherited from the point LQR: stable, J >= J_LQR",
          "[studies][collocated]") {
  const BeamStudy study = point_study({1.0 / 3.0, 1.0 / 2.0, 2.0 / 3.0});
  const auto& problem = study.problem;
  const beamlqr::control::CareResult lqr = beamlqr::test::lqr_of(study);
  const beamlqr::studies::NodalGains nodal =
      beamlqr::studies::nodal_gains(lqr.gain, study.modal, study.model.mass());
  const VectorXd gains =
      beamlqr::studies::inherited_collocated_gains(nodal.velocity, study.nodal_input);
  CAPTURE(gains.transpose());
  // Velocity feedback that opposes the motion: the LQR's own collocated velocity gains are
  // positive (they add damping).
  CHECK(gains.minCoeff() > 0.0);
  const MatrixXd gain =
      beamlqr::studies::collocated_modal_gain(gains, study.nodal_input, study.modal);
  // Collocated: the displacement half is exactly zero, and u_i reads only w'(x_i).
  CHECK(gain.leftCols(study.modal.shapes.cols()).isZero(0.0));
  const beamlqr::studies::ControllerPerformance collocated =
      beamlqr::studies::controller_performance(problem, gain);
  REQUIRE(collocated.stabilizing);
  CHECK(collocated.closed_loop_max_real < 0.0);
  const double J_lqr = problem.x0.dot(lqr.P * problem.x0);
  // LQR is optimal: a ratio below 1 beyond the two costs' rounding (the Lyapunov
  // tolerance of lqr_test.cpp, ~1e-13 here) would be a bug.
  const double rounding = beamlqr::test::cost_tolerance(lqr, problem.A.rows());
  CAPTURE(collocated.J, J_lqr);
  CHECK(collocated.J / J_lqr >= 1.0 - rounding);
  // The best single scale is no worse than the inherited scale 1 and no better than LQR.
  const beamlqr::studies::GainScaleSearch search = beamlqr::studies::gain_scale_search(
      problem.A, problem.B, problem.Q, problem.R, gain, problem.x0, 0.01, 100.0, 21, 1e-4);
  CHECK(search.best_cost <= collocated.J);
  CHECK(search.best_cost / J_lqr >= 1.0 - rounding);
  CHECK(search.evaluations > 21);
}

TEST_CASE("gain scale search finds the scalar LQR gain", "[studies][collocated]") {
  // x' = a x + b u, u = -s x: J(s) = (q + r s^2) x0^2 / (2 (b s - a)), minimised at the LQR
  // gain s* = (a + sqrt(a^2 + b^2 q / r)) / b.
  const double a = 0.5, b = 2.0, q = 3.0, r = 0.25;
  const double optimum = (a + std::sqrt(a * a + b * b * q / r)) / b;
  const MatrixXd A = MatrixXd::Constant(1, 1, a), B = MatrixXd::Constant(1, 1, b);
  const MatrixXd Q = MatrixXd::Constant(1, 1, q), R = MatrixXd::Constant(1, 1, r);
  const double tolerance = 1e-6;
  const beamlqr::studies::GainScaleSearch search = beamlqr::studies::gain_scale_search(
      A, B, Q, R, MatrixXd::Ones(1, 1), VectorXd::Ones(1), 0.01, 100.0, 41, tolerance);
  // The final bracket is tolerance wide in log s, so s is found to that relative width; J
  // is flat there (its curvature makes the cost error ~ tolerance^2).
  CHECK(std::abs(search.best_scale - optimum) <= 2 * tolerance * optimum);
  const double best_cost = (q + r * optimum * optimum) / (2 * (b * optimum - a));
  CHECK(search.best_cost == Approx(best_cost).epsilon(1e-10));
  // Scales below a / b do not stabilize: infinite cost on the grid.
  CHECK(std::isinf(search.costs.front()));
  CHECK_THROWS_AS(beamlqr::studies::gain_scale_search(A, B, Q, R, MatrixXd::Ones(1, 1),
                                                      VectorXd::Ones(1), 1.0, 0.5),
                  std::invalid_argument);
  CHECK_THROWS_AS(beamlqr::studies::gain_scale_search(A, B, Q, R, MatrixXd::Ones(1, 1),
                                                      VectorXd::Ones(1), 0.1, 10.0, 2),
                  std::invalid_argument);
  CHECK_THROWS_AS(beamlqr::studies::gain_scale_search(A, B, Q, R, MatrixXd::Ones(1, 1),
                                                      VectorXd::Ones(1), 0.1, 10.0, 5, 0.0),
                  std::invalid_argument);
}
