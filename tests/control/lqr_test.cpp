// lqr and static_gain_cost: J = x0^T P x0 for the LQR gain, closed forms, optimality of the
// LQR gain against perturbed gains, the infinite cost of a destabilizing gain, error paths.
#include "beamlqr/control/lqr.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "beamlqr/studies/beam_study.hpp"

namespace {

using beamlqr::control::static_gain_cost;
using beamlqr::control::StaticGainCost;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

MatrixXd scalar(double value) { return MatrixXd::Constant(1, 1, value); }

}  // namespace

TEST_CASE("static gain cost of a scalar loop matches the closed form", "[lqr]") {
  // x' = a x - b f x: X = (q + f^2 r) / (2 (b f - a)); J = X x0^2.
  const double a = 0.3, b = 2.0, q = 1.5, r = 0.2, f = 1.1, x0 = 0.7;
  const StaticGainCost cost = static_gain_cost(scalar(a), scalar(b), scalar(q), scalar(r),
                                               scalar(f), VectorXd::Constant(1, x0));
  const double X = (q + f * f * r) / (2.0 * (b * f - a));
  CHECK(cost.stabilizing);
  CHECK(cost.X(0, 0) == Approx(X).epsilon(8 * kEpsilon));
  CHECK(cost.J == Approx(X * x0 * x0).epsilon(8 * kEpsilon));
  CHECK(cost.closed_loop_poles(0).real() == Approx(a - b * f).epsilon(8 * kEpsilon));
}

TEST_CASE("a destabilizing gain has infinite cost", "[lqr]") {
  const StaticGainCost cost = static_gain_cost(scalar(1.0), scalar(1.0), scalar(1.0), scalar(1.0),
                                               scalar(0.5), VectorXd::Ones(1));
  CHECK_FALSE(cost.stabilizing);
  CHECK(std::isinf(cost.J));
  CHECK(cost.X.size() == 0);
  CHECK(cost.closed_loop_poles(0).real() == Approx(0.5));
}

TEST_CASE("LQR on the beam: J = x0^T P x0 equals the Lyapunov cost of its gain", "[lqr][beam]") {
  const beamlqr::studies::ActuatorLayout scenario =
      GENERATE(beamlqr::studies::ActuatorLayout{beamlqr::studies::NodalLoads{}},
               beamlqr::studies::ActuatorLayout{beamlqr::studies::PointForces{}});
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = 6;
  const beamlqr::studies::LqrProblem problem =
      beamlqr::studies::make_lqr_problem(scenario, parameters);
  const beamlqr::control::CareResult lqr =
      beamlqr::control::lqr(problem.A, problem.B, problem.Q, problem.R);
  const double J_lqr = problem.x0.dot(lqr.P * problem.x0);
  const StaticGainCost cost =
      static_gain_cost(problem.A, problem.B, problem.Q, problem.R, lqr.gain, problem.x0);
  CAPTURE(to_string(scenario), lqr.report(), J_lqr, cost.J, cost.relative_residual);
  REQUIRE(cost.stabilizing);
  // X = P: both are the same quadratic form, computed by independent methods; the
  // difference is bounded by the CARE forward error and the Lyapunov solve's own error
  // (same conditioning: the Lyapunov operator of the LQR closed loop).
  const double tolerance =
      10 * lqr.forward_error_estimate + 64 * static_cast<double>(problem.A.rows()) * kEpsilon;
  CHECK((cost.X - lqr.P).norm() <= tolerance * lqr.P.norm());
  CHECK(std::abs(cost.J - J_lqr) <= tolerance * lqr.P.norm() * problem.x0.squaredNorm());
  CHECK(cost.relative_residual / kEpsilon <= 4 * static_cast<double>(problem.A.rows()));
  // Optimality: any other stabilizing gain costs more (here two perturbations).
  for (const double scale : {0.9, 1.1}) {
    const MatrixXd gain = scale * lqr.gain;
    const StaticGainCost other =
        static_gain_cost(problem.A, problem.B, problem.Q, problem.R, gain, problem.x0);
    REQUIRE(other.stabilizing);
    CHECK(other.J > cost.J);
  }
}

TEST_CASE("lqr on a StateSpace model gives the double-integrator gain", "[lqr]") {
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const beamlqr::control::StateSpace model(A, B);
  CHECK(model.states() == 2);
  CHECK(model.inputs() == 1);
  CHECK(model.outputs() == 2);
  CHECK(model.c() == MatrixXd::Identity(2, 2));
  CHECK(model.d() == MatrixXd::Zero(2, 1));
  const beamlqr::control::CareResult result =
      beamlqr::control::lqr(model, MatrixXd::Identity(2, 2), scalar(1.0));
  CHECK(result.gain(0, 0) == Approx(1.0).epsilon(64 * kEpsilon));
  CHECK(result.gain(0, 1) == Approx(std::sqrt(3.0)).epsilon(64 * kEpsilon));
}

TEST_CASE("StateSpace and static_gain_cost reject bad input", "[lqr][errors]") {
  using beamlqr::control::StateSpace;
  using Catch::Matchers::Contains;
  const MatrixXd A = -MatrixXd::Identity(2, 2);
  const MatrixXd B = MatrixXd::Ones(2, 1);
  CHECK_THROWS_WITH(StateSpace(MatrixXd::Ones(2, 3), B), Contains("A must be square"));
  CHECK_THROWS_WITH(StateSpace(A, MatrixXd::Ones(3, 1)), Contains("B must have 2 rows"));
  CHECK_THROWS_WITH(StateSpace(A, B, MatrixXd::Ones(1, 3), MatrixXd::Zero(1, 1)),
                    Contains("C must have 2 columns"));
  CHECK_THROWS_WITH(StateSpace(A, B, MatrixXd::Ones(1, 2), MatrixXd::Zero(2, 1)),
                    Contains("D must be 1 x 1"));
  CHECK_THROWS_WITH(StateSpace(A, MatrixXd::Constant(2, 1, NAN)), Contains("finite"));
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = scalar(1.0), F = MatrixXd::Ones(1, 2);
  const VectorXd x0 = VectorXd::Ones(2);
  CHECK_THROWS_WITH(static_gain_cost(MatrixXd::Ones(2, 3), B, Q, R, F, x0),
                    Contains("A must be square"));
  CHECK_THROWS_WITH(static_gain_cost(A, MatrixXd::Ones(3, 1), Q, R, F, x0),
                    Contains("B must be 2 x 1"));
  CHECK_THROWS_WITH(static_gain_cost(A, MatrixXd(2, 0), Q, MatrixXd(0, 0), MatrixXd(0, 2), x0),
                    Contains("at least one column"));
  CHECK_THROWS_WITH(static_gain_cost(A, B, MatrixXd::Identity(3, 3), R, F, x0),
                    Contains("Q must be 2 x 2"));
  CHECK_THROWS_WITH(static_gain_cost(A, B, Q, MatrixXd::Identity(2, 2), F, x0),
                    Contains("R must be 1 x 1"));
  CHECK_THROWS_WITH(static_gain_cost(A, B, Q, R, MatrixXd::Ones(2, 2), x0),
                    Contains("F must be 1 x 2"));
  CHECK_THROWS_WITH(static_gain_cost(A, B, Q, R, MatrixXd::Constant(1, 2, NAN), x0),
                    Contains("F has non-finite"));
  CHECK_THROWS_WITH(static_gain_cost(A, B, Q, R, F, VectorXd::Ones(3)), Contains("x0 must be"));
  MatrixXd asymmetric = Q;
  asymmetric(0, 1) = 1.0;
  CHECK_THROWS_WITH(static_gain_cost(A, B, asymmetric, R, F, x0), Contains("Q is not symmetric"));
  MatrixXd R2(2, 2);
  R2 << 1, 1, 0, 1;
  CHECK_THROWS_WITH(static_gain_cost(A, MatrixXd::Ones(2, 2), Q, R2, MatrixXd::Ones(2, 2), x0),
                    Contains("R is not symmetric"));
}
