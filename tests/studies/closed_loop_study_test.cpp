// Closed-loop evaluation of the Section 3.4 studies: J of the LQR gain by Lyapunov equals
// x0^T P x0, the open loop has the beam's modal damping, the energy matches the nodal
// M and K, the exact and GSL responses agree to a derived bound, saturation clamps the
// inputs, and the band trade-off recovers J_LQR at full width.
#include "beamlqr/studies/closed_loop_study.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "beamlqr/analysis/gain_locality.hpp"
#include "beamlqr/control/lqr.hpp"
#include "beamlqr/sim/response_metrics.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/nodal_gains.hpp"
#include "studies/small_beam_study.hpp"

namespace {

using beamlqr::fem::ModeNormalization;
using beamlqr::studies::ActuatorLayout;
using beamlqr::studies::BeamStudy;
using beamlqr::studies::BeamStudyOptions;
using beamlqr::studies::NodalLoads;
using beamlqr::studies::PointForces;
using beamlqr::test::cost_tolerance;
using beamlqr::test::lqr_of;
using beamlqr::test::small_study;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

}  // namespace

TEST_CASE("make_beam_study: the paper's defaults and its error paths", "[studies][setup]") {
  const BeamStudy point = small_study(PointForces{}, 6);
  CHECK(point.problem.B.cols() == 3);
  CHECK(point.problem.R(0, 0) == 0.1);
  CHECK(point.problem.Q(point.problem.Q.rows() - 1, point.problem.Q.rows() - 1) == 0.1);
  REQUIRE(point.actuator_positions_m.size() == 3);
  CHECK(point.actuator_positions_m[1] == 0.5);
  const BeamStudy distributed = small_study(NodalLoads{}, 6);
  CHECK(distributed.problem.B.cols() == distributed.model.free_dofs());
  CHECK(distributed.problem.R(0, 0) == 0.01);
  CHECK(distributed.actuator_positions_m.empty());
  // Agrees with the shared set-up of the `lqr` subcommand.
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = 6;
  const beamlqr::studies::LqrProblem shared =
      beamlqr::studies::make_lqr_problem(PointForces{}, parameters);
  CHECK(shared.A == point.problem.A);
  CHECK(shared.B == point.problem.B);
  CHECK(shared.x0 == point.problem.x0);
  BeamStudyOptions options = beamlqr::studies::paper_study_options(PointForces{});
  options.parameters.elements = 6;
  for (const double bad : {0.0, 1.0, -0.2, 1.5, std::nan("")}) {
    options.layout = beamlqr::studies::PointForces{{0.5, bad}};
    CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
  }
  options.layout = beamlqr::studies::PointForces{{}};
  CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
  options.layout = beamlqr::studies::PointForces{{0.5}};
  auto& paper = std::get<beamlqr::studies::ModalWeightCost>(options.cost);
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    paper.input_weight = bad;
    CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
    paper.input_weight.reset();
    paper.velocity_weight = bad;
    CHECK_THROWS_AS(beamlqr::studies::make_beam_study(options), std::invalid_argument);
    paper.velocity_weight.reset();
  }
  paper.input_weight = 2.0;
  paper.velocity_weight = 3.0;
  const BeamStudy custom = beamlqr::studies::make_beam_study(options);
  CHECK(custom.problem.R(0, 0) == 2.0);
  CHECK(custom.problem.Q(custom.problem.Q.rows() - 1, custom.problem.Q.rows() - 1) == 3.0);
}

TEST_CASE("LQR performance: J by Lyapunov equals x0^T P x0", "[studies][performance]") {
  const ActuatorLayout scenario =
      GENERATE(ActuatorLayout{NodalLoads{}}, ActuatorLayout{PointForces{}});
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
  const BeamStudy study = small_study(PointForces{}, 6);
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
  const BeamStudy study = small_study(PointForces{}, 6, normalization);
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
  const ActuatorLayout scenario =
      GENERATE(ActuatorLayout{NodalLoads{}}, ActuatorLayout{PointForces{}});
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
  const BeamStudy study = small_study(PointForces{}, 5);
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
  const BeamStudy study = small_study(NodalLoads{}, 6, normalization);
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

namespace {

// D^-1 A D for D = diag(I, s I) on the two halves of a first-order form x = (q, q'), s the
// power of two nearest the largest frequency: the blocks of [0, I; -K~, -C~] then scale like
// omega_max instead of omega_max^2, and the eigenvalues are unchanged (exactly: D is a
// power of two).
MatrixXd energy_scaled(const MatrixXd& A, double largest_frequency) {
  const Eigen::Index half = A.rows() / 2;
  const double s = std::exp2(std::round(std::log2(largest_frequency)));
  MatrixXd scaled = A;
  scaled.topRightCorner(half, half) *= s;
  scaled.bottomLeftCorner(half, half) /= s;
  return scaled;
}

// The rightmost eigenvalue of A and a first-order bound on its error from a backward-stable
// eigensolve (perturbation ||dA||_F <= 64 n eps ||A||_F, a generous multiple of Hessenberg
// QR's n eps): |d lambda| <= kappa(lambda) ||dA||, kappa = ||x|| ||y|| / |y^H x| for the right
// and left eigenvectors x, y (Wilkinson 1965, ch. 2); the global Bauer-Fike bound
// kappa_2(V) ||dA|| is orders of magnitude looser on these non-normal loops.
struct RightmostEigenvalue {
  std::complex<double> value;
  double error_bound = 0.0;
};

RightmostEigenvalue rightmost_eigenvalue(const MatrixXd& A) {
  const Eigen::EigenSolver<MatrixXd> right(A);
  const Eigen::EigenSolver<MatrixXd> left(A.transpose());  // A^T conj(y) = lambda conj(y)
  Eigen::Index k = 0, l = 0;
  right.eigenvalues().real().maxCoeff(&k);
  const std::complex<double> lambda = right.eigenvalues()(k);
  (left.eigenvalues().array() - lambda).abs().minCoeff(&l);
  const Eigen::VectorXcd x = right.eigenvectors().col(k);
  const Eigen::VectorXcd y = left.eigenvectors().col(l).conjugate();
  const double kappa = x.norm() * y.norm() / std::abs(y.dot(x));
  return {lambda, kappa * 64 * static_cast<double>(A.rows()) * kEpsilon * A.norm()};
}

}  // namespace

TEST_CASE("banded loops: the same poles from the nodal second-order model", "[studies][band]") {
  // An independent route to the poles band_tradeoff reports through modal coordinates (the
  // banded nodal gains mapped back by eq. 44): M q'' + (C + L F2) q' + (K + L F1) q = 0 on
  // the free DOFs, with the modal damping C = Phi^-T C_m Phi^-1, Phi^-1 = M_m^-1 Phi^T M,
  // C_m = 2 zeta Omega M_m (eq. 37). On the paper's 50-element beam this confirms the report's
  // finding that banding the distributed LQR destabilizes it (k = 1, 16, 32 of 49 nodes).
  const int elements = GENERATE(6, 50);
  const ModeNormalization normalization =
      GENERATE(ModeNormalization::MassNormalized, ModeNormalization::UnitMaximum);
  CAPTURE(elements, normalization == ModeNormalization::MassNormalized);
  const BeamStudy study = small_study(NodalLoads{}, elements, normalization);
  const beamlqr::control::CareResult lqr = lqr_of(study);
  const std::vector<int> half_widths = {0, 1, 2, 16, 32};
  const std::vector<beamlqr::studies::BandedGainResult> results = beamlqr::studies::band_tradeoff(
      study, lqr.gain, study.problem.x0.dot(lqr.P * study.problem.x0), half_widths);

  const MatrixXd M(study.model.mass()), K(study.model.stiffness());
  const MatrixXd& Phi = study.modal.shapes;
  const MatrixXd Phi_inverse =
      study.modal.modal_mass.cwiseInverse().asDiagonal() * Phi.transpose() * M;
  const VectorXd modal_damping =
      2.0 * study.modal.damping_ratios.cwiseProduct(
                study.modal.frequencies.cwiseProduct(study.modal.modal_mass));
  const MatrixXd C = Phi_inverse.transpose() * modal_damping.asDiagonal() * Phi_inverse;
  const Eigen::LLT<MatrixXd> mass_factor(M);
  const MatrixXd& L = study.nodal_input;
  const Eigen::Index dofs = M.rows();

  const beamlqr::studies::NodalGains nodal =
      beamlqr::studies::nodal_gains(lqr.gain, study.modal, study.model.mass());
  const VectorXd positions = beamlqr::studies::free_dof_node_positions(study.model);
  const beamlqr::analysis::GainLocality displacement(nodal.displacement, positions, positions);
  const beamlqr::analysis::GainLocality velocity(nodal.velocity, positions, positions);
  for (std::size_t i = 0; i < half_widths.size(); ++i) {
    const beamlqr::studies::NodalGains banded{displacement.banded(half_widths[i]),
                                              velocity.banded(half_widths[i])};
    MatrixXd nodal_loop = MatrixXd::Zero(2 * dofs, 2 * dofs);
    nodal_loop.topRightCorner(dofs, dofs).setIdentity();
    nodal_loop.bottomLeftCorner(dofs, dofs) = -mass_factor.solve(K + L * banded.displacement);
    nodal_loop.bottomRightCorner(dofs, dofs) = -mass_factor.solve(C + L * banded.velocity);
    const MatrixXd modal_loop =
        study.problem.A -
        study.problem.B * beamlqr::studies::modal_gain_from_nodal(banded, study.modal);
    // Both loops in energy scaling, where the eigensolvers' backward error is relative to
    // omega_max, not omega_max^2 (Eigen's EigenSolver does not balance; unscaled, its
    // rightmost pole of the 50-element loops was off by up to 3e-3 relative).
    const double omega_max = study.modal.frequencies.maxCoeff();
    const RightmostEigenvalue nodal_pole =
        rightmost_eigenvalue(energy_scaled(nodal_loop, omega_max));
    const RightmostEigenvalue modal_pole =
        rightmost_eigenvalue(energy_scaled(modal_loop, omega_max));
    const double nodal_max_real = nodal_pole.value.real();
    const double tolerance = nodal_pole.error_bound + modal_pole.error_bound;
    CAPTURE(half_widths[i], nodal_max_real, results[i].performance.closed_loop_max_real, tolerance);
    CHECK(std::abs(nodal_max_real - results[i].performance.closed_loop_max_real) <= tolerance);
    CHECK((nodal_max_real < 0.0) == results[i].performance.stabilizing);
    // For the mass-normalised modes of the report the bound proves each verdict: the
    // rightmost pole is off the imaginary axis. (With unit-maximum modes at 50 elements and
    // k = 32 the pole, Re = -1.8, lies inside its first-order bound of 7.8.)
    if (normalization == ModeNormalization::MassNormalized) {
      CHECK(std::abs(nodal_max_real) > tolerance);
    }
  }
  if (normalization == ModeNormalization::MassNormalized) {
    CHECK_FALSE(results[1].performance.stabilizing);  // k = 1
  }
  if (elements == 50 && normalization == ModeNormalization::MassNormalized) {
    CHECK_FALSE(results[3].performance.stabilizing);  // k = 16
    CHECK_FALSE(results[4].performance.stabilizing);  // k = 32
  }
}

TEST_CASE("simulate_linear_responses: one factorization, the responses of each grid",
          "[studies][response]") {
  const BeamStudy study = small_study(PointForces{}, 6);
  const MatrixXd gain = lqr_of(study).gain;
  beamlqr::studies::ResponseOptions horizon, window;
  horizon.horizon_s = 0.5;
  horizon.samples = 301;
  window.horizon_s = 0.01;
  window.samples = 21;
  const std::vector<beamlqr::studies::ClosedLoopResponse> both =
      beamlqr::studies::simulate_linear_responses(study, gain, {horizon, window});
  REQUIRE(both.size() == 2);
  // Each grid's response is the one simulate_linear_response computes alone, bit for bit.
  for (const auto& [response, options] :
       {std::pair{&both[0], horizon}, std::pair{&both[1], window}}) {
    const beamlqr::studies::ClosedLoopResponse alone =
        beamlqr::studies::simulate_linear_response(study, gain, options);
    CHECK(response->trajectory.states == alone.trajectory.states);
    CHECK(response->energy == alone.energy);
    CHECK(response->inputs == alone.inputs);
  }
  beamlqr::studies::ResponseOptions bad = window;
  bad.samples = 1;
  CHECK_THROWS_WITH(beamlqr::studies::simulate_linear_responses(study, gain, {horizon, bad}),
                    Catch::Contains("samples"));
}
