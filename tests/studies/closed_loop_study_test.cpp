// Closed-loop evaluation of the Section 3.4 studies: J of the LQR gain by Lyapunov equals
// x0^T P x0, the open loop has the beam's modal damping, the energy matches the nodal
// M and K, the exact and GSL responses agree to a derived bound, saturation clamps the
// inputs, and the band trade-off recovers J_LQR at full width.
#include "beamlqr/studies/closed_loop_study.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/sim/response_metrics.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "studies/small_beam_study.hpp"

namespace {

using beamlqr::fem::ModeNormalization;
using beamlqr::studies::BeamStudy;
using beamlqr::studies::BeamStudyOptions;
using beamlqr::studies::LqrScenario;
using beamlqr::test::cost_tolerance;
using beamlqr::test::lqr_of;
using beamlqr::test::small_study;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

}  // namespace

TEST_CASE("make_beam_study: the paper's defaults and its error paths", "[studies][setup]") {
  const BeamStudy point = small_study(LqrScenario::Point, 6);
  CHECK(point.problem.B.cols() == 3);
  CHECK(point.problem.R(0, 0) == 0.1);
  CHECK(point.problem.Q(point.problem.Q.rows() - 1, point.problem.Q.rows() - 1) == 0.1);
  REQUIRE(point.actuator_positions_m.size() == 3);
  CHECK(point.actuator_positions_m[1] == 0.5);
  const BeamStudy distributed = small_study(LqrScenario::Distributed, 6);
  CHECK(distributed.problem.B.cols() == distributed.model.free_dofs());
  CHECK(distributed.problem.R(0, 0) == 0.01);
  CHECK(distributed.actuator_positions_m.empty());
  // Agrees with the shared set-up of the `lqr` subcommand.
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = 6;
  const beamlqr::studies::LqrProblem shared =
      beamlqr::studies::make_lqr_problem(LqrScenario::Point, parameters);
  CHECK(shared.A == point.problem.A);
  CHECK(shared.B == point.problem.B);
  CHECK(shared.x0 == point.problem.x0);
  BeamStudyOptions options;
  options.scenario = LqrScenario::Point;
  options.parameters.elements = 6;
  for (const double bad : {0.0, 1.0, -0.2, 1.5, std::nan("")}) {
    options.actuator_fractions = {0.5, bad};
    CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
  }
  options.actuator_fractions = {};
  CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
  options.actuator_fractions = {0.5};
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    options.input_weight = bad;
    CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
    options.input_weight.reset();
    options.velocity_weight = bad;
    CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
    options.velocity_weight.reset();
  }
  options.input_weight = 2.0;
  options.velocity_weight = 3.0;
  const BeamStudy custom = beamlqr::studies::make_beam_study(options);
  CHECK(custom.problem.R(0, 0) == 2.0);
  CHECK(custom.problem.Q(custom.problem.Q.rows() - 1, custom.problem.Q.rows() - 1) == 3.0);
}

TEST_CASE("LQR performance: J by Lyapunov equals x0^T P x0", "[studies][performance]") {
  const LqrScenario scenario = GENERATE(LqrScenario::Distributed, LqrScenario::Point);
  const BeamStudy study = small_study(scenario, 6);
  const auto& problem = study.problem;
  const beamlqr::control::CareResult lqr = lqr_of(study);
  const beamlqr::studies::ControllerPerformance performance =
      beamlqr::studies::controller_performance(problem, lqr.gain);
  const double J_lqr = problem.x0.dot(lqr.P * problem.x0);
  REQUIRE(performance.stabilizing);
  CHECK(std::abs(performance.J - J_lqr) <=
        cost_tolerance(lqr, problem.A.rows()) * lqr.P.norm() * problem.x0.squaredNorm());
  CHECK(performance.closed_loop_max_real == Approx(lqr.closed_loop_poles.real().maxCoeff()));
  CHECK(performance.slowest_mode_damping > 0.0);
  CHECK_THROWS_AS(beamlqr::studies::controller_performance(problem, MatrixXd::Zero(1, 2)),
                  std::invalid_argument);
}

TEST_CASE("open loop: slowest mode has the modal damping of the beam", "[studies][performance]") {
  const BeamStudy study = small_study(LqrScenario::Point, 6);
  const MatrixXd zero = MatrixXd::Zero(study.problem.B.cols(), study.problem.A.rows());
  const beamlqr::studies::ControllerPerformance open =
      beamlqr::studies::controller_performance(study.problem, zero);
  // Poles -zeta omega_1 +- i omega_1 sqrt(1 - zeta^2): damping zeta, |lambda| = omega_1, to
  // the rounding of the 2x2 eigenvalue problem (a few eps relative to omega_1).
  const double zeta = study.model.parameters().damping_ratio;
  const double omega_1 = study.modal.frequencies(0);
  CHECK(open.slowest_mode_frequency == Approx(omega_1).epsilon(64 * kEpsilon));
  CHECK(open.slowest_mode_damping == Approx(zeta).epsilon(1e-6));
  CHECK(open.closed_loop_max_real == Approx(-zeta * omega_1).epsilon(1e-6));
}

TEST_CASE("response energy equals 1/2 (q'^T M q' + q^T K q) in nodal coordinates",
          "[studies][response]") {
  const ModeNormalization normalization =
      GENERATE(ModeNormalization::MassNormalized, ModeNormalization::UnitMaximum);
  const BeamStudy study = small_study(LqrScenario::Point, 6, normalization);
  const beamlqr::control::CareResult lqr = lqr_of(study);
  beamlqr::studies::ResponseOptions options;
  options.horizon_s = 0.05;
  options.samples = 11;
  const beamlqr::studies::ClosedLoopResponse response =
      beamlqr::studies::simulate_linear_response(study, lqr.gain, options);
  const Eigen::Index modes = study.modal.shapes.cols();
  MatrixXd nodal_states(2 * study.model.free_dofs(), options.samples);
  nodal_states.topRows(modes) = study.modal.shapes * response.trajectory.states.topRows(modes);
  nodal_states.bottomRows(modes) =
      study.modal.shapes * response.trajectory.states.bottomRows(modes);
  const VectorXd nodal_energy = beamlqr::sim::mechanical_energy(
      nodal_states, MatrixXd(study.model.mass()), MatrixXd(study.model.stiffness()));
  // Phi^T K Phi = M_m Omega^2 holds to the eigensolver's accuracy, relative ~ n eps times
  // omega_max^2 / omega_1^2 for the stiffness of the top modes (modal_model.hpp); the
  // energy sums positive terms, so the same bound holds relative to E.
  const double ratio = study.modal.frequencies(modes - 1) / study.modal.frequencies(0);
  const double tolerance = 16 * static_cast<double>(modes) * kEpsilon * ratio * ratio;
  for (int k = 0; k < options.samples; ++k)
    CHECK(std::abs(response.energy(k) - nodal_energy(k)) <= tolerance * nodal_energy(k));
  CHECK(response.deflection.rows() == 7);
  CHECK(response.deflection.row(0).isZero(0.0));  // clamped ends
  CHECK(response.deflection.row(6).isZero(0.0));
  CHECK(response.inputs.rows() == 3);
  CHECK(response.peak_control_effort == response.inputs.cwiseAbs().maxCoeff());
  options.samples = 1;
  CHECK_THROWS_AS(beamlqr::studies::simulate_linear_response(study, lqr.gain, options),
                  std::invalid_argument);
  options.samples = 11;
  options.horizon_s = -1.0;
  CHECK_THROWS_AS(beamlqr::studies::simulate_linear_response(study, lqr.gain, options),
                  std::invalid_argument);
}

TEST_CASE("GSL rk8pd agrees with the exact propagation on a 5-element beam",
          "[studies][response]") {
  const LqrScenario scenario = GENERATE(LqrScenario::Distributed, LqrScenario::Point);
  const BeamStudy study = small_study(scenario, 5);
  const beamlqr::control::CareResult lqr = lqr_of(study);
  beamlqr::studies::ResponseOptions options;
  options.horizon_s = 0.02;
  options.samples = 21;
  const beamlqr::studies::ClosedLoopResponse exact =
      beamlqr::studies::simulate_linear_response(study, lqr.gain, options);
  const double absolute = 1e-14, relative = 1e-11;
  const beamlqr::studies::ClosedLoopResponse ode = beamlqr::studies::simulate_ode_response(
      study, lqr.gain, options, std::numeric_limits<double>::infinity(), absolute, relative);
  // Global error <= (sum of local errors) * sup ||e^{A_cl t}||: each accepted step keeps its
  // local error below absolute + relative |x|_inf, and ||e^{A_cl t}|| <= cond(V) of the
  // (balanced) closed-loop eigenvectors, which the exact path measured.
  const double x_scale = exact.trajectory.states.cwiseAbs().maxCoeff();
  const double bound = static_cast<double>(ode.trajectory.steps) * (absolute + relative * x_scale) *
                       exact.trajectory.eigenvector_condition;
  CAPTURE(ode.trajectory.steps, exact.trajectory.eigenvector_condition, bound);
  CHECK((ode.trajectory.states - exact.trajectory.states).cwiseAbs().maxCoeff() <= bound);
}

TEST_CASE("saturated actuators: inputs clamped, linear when the limit is not reached",
          "[studies][response]") {
  const BeamStudy study = small_study(LqrScenario::Point, 5);
  const beamlqr::control::CareResult lqr = lqr_of(study);
  beamlqr::studies::ResponseOptions options;
  options.horizon_s = 0.02;
  options.samples = 21;
  const beamlqr::studies::ClosedLoopResponse linear =
      beamlqr::studies::simulate_ode_response(study, lqr.gain, options);
  const double peak = linear.peak_control_effort;
  REQUIRE(peak > 0.0);
  // A limit above every input ever requested: the same computation, bit for bit.
  const beamlqr::studies::ClosedLoopResponse loose =
      beamlqr::studies::simulate_ode_response(study, lqr.gain, options, 2 * peak);
  CHECK(loose.trajectory.states == linear.trajectory.states);
  // A limit of a quarter of the peak: every recorded input within it, and the response
  // differs from the linear one (the constraint was active).
  const double limit = 0.25 * peak;
  const beamlqr::studies::ClosedLoopResponse clamped =
      beamlqr::studies::simulate_ode_response(study, lqr.gain, options, limit);
  CHECK(clamped.peak_control_effort <= limit);
  CHECK(clamped.peak_control_effort == Approx(limit));
  CHECK((clamped.trajectory.states - linear.trajectory.states).cwiseAbs().maxCoeff() > 0.0);
  CHECK_THROWS_AS(beamlqr::studies::simulate_ode_response(study, lqr.gain, options, 0.0),
                  std::invalid_argument);
}

TEST_CASE("band trade-off: full width recovers J_LQR, k = 0 is reported", "[studies][band]") {
  const ModeNormalization normalization =
      GENERATE(ModeNormalization::MassNormalized, ModeNormalization::UnitMaximum);
  const BeamStudy study = small_study(LqrScenario::Distributed, 6, normalization);
  const auto& problem = study.problem;
  const beamlqr::control::CareResult lqr = lqr_of(study);
  const double J_lqr = problem.x0.dot(lqr.P * problem.x0);
  const std::vector<beamlqr::studies::BandedGainResult> results =
      beamlqr::studies::band_tradeoff(study, lqr.gain, J_lqr, {0, 1, 6});
  REQUIRE(results.size() == 3);
  CHECK(results[2].kept_fraction == 1.0);
  REQUIRE(results[2].performance.stabilizing);
  // Full width: the gain is F Phi^-1 Phi, F to the round-trip accuracy (nodal_gains_test),
  // and J is stationary at the LQR gain, so J moves only by the cost tolerance.
  CHECK(std::abs(results[2].cost_ratio - 1.0) <=
        cost_tolerance(lqr, problem.A.rows()) * lqr.P.norm() * problem.x0.squaredNorm() / J_lqr);
  CHECK(results[0].kept_fraction < results[1].kept_fraction);
  CHECK(results[1].kept_fraction < 1.0);
  for (const auto& result : results) {
    if (result.performance.stabilizing) CHECK(result.cost_ratio >= 1.0 - 1e-12);
  }
  // At full width each split truncation is the LQR itself: the same poles (to the round
  // trip of the gain through nodal coordinates, tiny against |Re| of the slowest pole).
  const double lqr_max_real = results[2].performance.closed_loop_max_real;
  CHECK(results[2].displacement_banded_max_real == Approx(lqr_max_real).epsilon(1e-9));
  CHECK(results[2].velocity_banded_max_real == Approx(lqr_max_real).epsilon(1e-9));
  // At k = 0 the split truncations differ from the full one and from each other (the
  // gains have off-diagonal displacement and velocity parts that matter).
  CHECK(results[0].displacement_banded_max_real != results[0].velocity_banded_max_real);
  CHECK_THROWS_AS(beamlqr::studies::band_tradeoff(study, lqr.gain, J_lqr, {-1}),
                  std::invalid_argument);
}
