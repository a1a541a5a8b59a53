// lqg: the controller's realization, the separation principle (closed-loop poles = regulator
// poles + estimator poles) and the cost by Lyapunov against the Riccati formula, on the
// double integrator in closed form and on the 10-element beam.
#include "beamlqr/control/lqg.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/fem/modal_state_space.hpp"
#include "beamlqr/fem/sensors.hpp"

namespace {

using beamlqr::control::LqgResult;
using Eigen::MatrixXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// kappa_2 of the eigenvector matrix of M: Bauer & Fike (1960) bound every eigenvalue's
// change under a perturbation E by kappa ||E||_2.
double eigenvector_condition(const MatrixXd& M) {
  const Eigen::EigenSolver<MatrixXd> eigen(M);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(eigen.eigenvectors());
  // JacobiSVD sorts the singular values in decreasing order.
  return svd.singularValues()(0) / svd.singularValues()(M.rows() - 1);
}

// The bound on the distance of each computed closed-loop pole from the union of the
// regulator's and the estimator's: the closed loop's eigenvalues from a backward-stable Schur
// form (backward error ~ 4 (2n) eps ||Acl||_F, amplified by kappa), plus the error of each
// reported pole set (its Bauer-Fike bound where the Schur method reports one, else the same
// backward-error argument on A - B K or A - L C).
double separation_tolerance(const LqgResult& result, const MatrixXd& regulator_loop,
                            const MatrixXd& estimator_loop) {
  const double n = static_cast<double>(regulator_loop.rows());
  const auto pole_bound = [n](double reported_bound, const MatrixXd& loop) {
    return std::isnan(reported_bound) ? eigenvector_condition(loop) * 4 * n * kEpsilon * loop.norm()
                                      : reported_bound;
  };
  return eigenvector_condition(result.closed_loop) * 8 * n * kEpsilon * result.closed_loop.norm() +
         std::max(pole_bound(result.regulator.pole_error_bound, regulator_loop),
                  pole_bound(result.filter.dual.pole_error_bound, estimator_loop));
}

}  // namespace

TEST_CASE("LQG of the double integrator: closed-form poles and cost", "[lqg]") {
  // Regulator (Q = I, R = 1): K = [1, sqrt3], P_c = [sqrt3 1; 1 sqrt3], poles (-sqrt3 +- i)/2.
  // Filter (force noise w, position noise v): P_f = [p11 p12; p12 p22] with p12 = sqrt(w v),
  // p11 = sqrt(2 v p12), p22 = p11 p12 / v (kalman_filter_test). J = tr(P_c G W G^T) +
  // tr(P_f K^T R K) = sqrt3 w + p11 + 2 sqrt3 p12 + 3 p22.
  MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << 1, 0;
  const double w = 1.0, v = 0.25;
  const LqgResult result =
      beamlqr::control::lqg(A, B, B, C, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1),
                            MatrixXd::Constant(1, 1, w), MatrixXd::Constant(1, 1, v));
  const double sqrt3 = std::sqrt(3.0);
  const double p12 = std::sqrt(w * v), p11 = std::sqrt(2 * v * p12), p22 = p11 * p12 / v;
  const double J = sqrt3 * w + p11 + 2 * sqrt3 * p12 + 3 * p22;
  // The controller realization (A - B K - L C, L, -K).
  const MatrixXd& K = result.regulator.gain;
  const MatrixXd& L = result.filter.L;
  CHECK(result.controller_A == A - B * K - L * C);
  CHECK(result.controller_B == L);
  CHECK(result.controller_C == -K);
  const beamlqr::control::StateSpace controller = result.controller();
  CHECK(controller.states() == 2);
  CHECK(controller.inputs() == 1);
  CHECK(controller.outputs() == 1);
  // Separation: the closed loop's poles are the union.
  const double tolerance = separation_tolerance(result, A - B * K, A - L * C);
  CAPTURE(result.separation_defect, tolerance);
  CHECK(result.separation_defect <= tolerance);
  CHECK(result.closed_loop_poles.real().maxCoeff() < 0.0);
  // The cost: the Riccati form within the two forward-error estimates (each trace is linear in
  // its P) plus the closed form's roundings; the Lyapunov form within its first-order error
  // estimate and the closed form's 64 eps.
  const double riccati_tolerance = result.regulator.forward_error_estimate +
                                   result.filter.dual.forward_error_estimate + 64 * kEpsilon;
  CAPTURE(result.cost, result.cost_from_riccati, J, result.cost_lyapunov_residual);
  CHECK(std::abs(result.cost_from_riccati - J) <= riccati_tolerance * J);
  const double lyapunov_tolerance = result.cost_error_estimate;
  CHECK(std::abs(result.cost - J) <= (lyapunov_tolerance + 64 * kEpsilon) * J);
}

TEST_CASE("LQG of the 10-element beam: separation and the cost two ways", "[lqg][beam]") {
  // Point forces at L/3, L/2, 2L/3 as actuators and as force noise (1e-6 N^2 s), a
  // displacement and a velocity sensor at each (kalman_filter_test's beam), the paper's modal
  // weights Q = diag(I, 0.01 I) and R = 0.01 I.
  namespace fem = beamlqr::fem;
  fem::BeamParameters parameters;
  parameters.elements = 10;
  const fem::BeamModel model(parameters);
  const fem::ModalModel modal = fem::compute_modal_model(model);
  const std::vector<double> positions = {1.0 / 3, 0.5, 2.0 / 3};
  const fem::ModalStateSpace plant =
      fem::modal_state_space(modal, fem::point_force_matrix(model, positions));
  const fem::ProcessNoise noise =
      fem::point_disturbances(model, modal, positions, {1e-6, 1e-6, 1e-6});
  fem::SensorLayout layout;
  for (const double x : positions) {
    layout.points.push_back({fem::SensorQuantity::Displacement, x, 1e-12});
    layout.points.push_back({fem::SensorQuantity::Velocity, x, 1e-8});
  }
  const fem::SensorOutput sensors = fem::sensor_output(model, modal, layout);
  const Eigen::Index n = plant.A.rows(), m = n / 2;
  MatrixXd Q = MatrixXd::Identity(n, n);
  Q.bottomRightCorner(m, m) *= 0.01;
  const MatrixXd R = 0.01 * MatrixXd::Identity(3, 3);
  const LqgResult result =
      beamlqr::control::lqg(plant.A, plant.B, noise.G, sensors.C, Q, R, noise.W, sensors.V);
  const MatrixXd& K = result.regulator.gain;
  const MatrixXd& L = result.filter.L;
  const double tolerance =
      separation_tolerance(result, plant.A - plant.B * K, plant.A - L * sensors.C);
  CAPTURE(result.regulator.report(), result.filter.report(), result.separation_defect, tolerance);
  CHECK(result.separation_defect <= tolerance);
  CHECK(result.closed_loop_poles.real().maxCoeff() < 0.0);
  // The two costs agree to the Riccati solutions' forward-error estimates (each trace is
  // linear in its P: a relative error of P moves its term by at most that much, and each term
  // is positive) plus the Lyapunov solve's first-order error estimate.
  const double lyapunov_error = result.cost_error_estimate;
  const double agreement = result.regulator.forward_error_estimate +
                           result.filter.dual.forward_error_estimate + lyapunov_error;
  CAPTURE(result.cost, result.cost_from_riccati, result.cost_lyapunov_residual, agreement,
          std::abs(result.cost - result.cost_from_riccati) / result.cost,
          result.regulator.forward_error_estimate, result.filter.dual.forward_error_estimate);
  CHECK(std::abs(result.cost - result.cost_from_riccati) <= agreement * result.cost);
  // Not vacuous: the Lyapunov estimate (~5e-7) and the filter's (~2e-8, condition ~ 4e9).
  CHECK(agreement < 1e-6);
  CHECK(result.cost > 0.0);
}

TEST_CASE("lqg refuses bad input through its two solvers", "[lqg]") {
  MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << 1, 0;
  const MatrixXd I = MatrixXd::Identity(2, 2), one = MatrixXd::Identity(1, 1);
  CHECK_THROWS_WITH(beamlqr::control::lqg(A, B, B, C, I, one, one, MatrixXd::Zero(1, 1)),
                    Catch::Matchers::Contains("kalman_filter: V"));
  CHECK_THROWS_WITH(beamlqr::control::lqg(A, MatrixXd(3, 1), B, C, I, one, one, one),
                    Catch::Matchers::Contains("solve_care: B"));
  // Undetectable: x1' = x1 unseen by C = [0 1].
  MatrixXd unstable(2, 2), blind(1, 2);
  unstable << 1, 0, 0, -1;
  blind << 0, 1;
  CHECK_THROWS_AS(beamlqr::control::lqg(unstable, I, I, blind, I, I, I, one),
                  beamlqr::NumericalError);
}
