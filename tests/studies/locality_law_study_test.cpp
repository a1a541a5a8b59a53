// The locality law (studies/locality_law_study.hpp) and matched performance
// (studies/decay_rate_calibration.hpp): the decoupled closed forms against the coupled nodal
// solves for every damping model, the calibration's decay rate, the sweep's convergence and
// its three predictions against each other, and bad input.
#include "beamlqr/studies/locality_law_study.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "beamlqr/control/lyapunov.hpp"
#include "beamlqr/control/structural_lqr.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "beamlqr/studies/decay_rate_calibration.hpp"
#include "beamlqr/studies/locality_law_coupled.hpp"

namespace {
using namespace beamlqr;
using studies::LocalityLawSpec;

struct NodalProblem {
  Eigen::MatrixXd M, K, C;
  double ratio = 0.0;  // modal damping ratio when C is empty
};

NodalProblem nodal_problem(const fem::BeamModel& model, const DampingModel& damping) {
  NodalProblem p{Eigen::MatrixXd(model.mass()), Eigen::MatrixXd(model.stiffness()), {}, 0.0};
  if (damping.kind == DampingKind::Modal) {
    p.ratio = damping.ratio;
  } else if (damping.kind != DampingKind::None) {
    p.C = damping.alpha * p.M + damping.beta * p.K;  // Rayleigh and its two limits
  }
  return p;
}

// The nodal damping matrix of every model, for the uniform law's coupled Lyapunov equation.
Eigen::MatrixXd nodal_damping(const NodalProblem& p, const fem::ModalModel& modal) {
  if (p.C.size() > 0) return p.C;
  const Eigen::MatrixXd MPhi = p.M * modal.shapes;  // C = M Phi diag(2 zeta omega) Phi^T M
  return MPhi * (2.0 * p.ratio * modal.frequencies).asDiagonal() * MPhi.transpose();
}

}  // namespace

TEST_CASE("the decoupled law matches the coupled nodal solves for every damping model",
          "[locality_law_study]") {
  LocalityLawSpec spec;
  fem::BeamParameters beam = spec.beam;
  beam.elements = 10;
  const fem::BeamModel model(beam);
  const fem::ModalModel modal = fem::compute_modal_model(model);
  const double c = spec.displacement_weight * std::pow(studies::normalised_time_unit(beam), 4.0) /
                   std::pow(4.0, 8.0);  // Lambda = 4
  Eigen::VectorXd eta0 = Eigen::VectorXd::Zero(modal.frequencies.size());
  eta0.head(spec.excited_modes).setConstant(1e-5);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * model.free_dofs());
  x0.head(model.free_dofs()) = modal.shapes * eta0;

  for (const fem::FieldCost cost : {fem::FieldCost::L2, fem::FieldCost::Energy}) {
    for (const DampingModel& damping : studies::default_law_damping_models(beam)) {
      CAPTURE(fem::to_string(cost), to_string(damping));
      const NodalProblem p = nodal_problem(model, damping);
      control::StructuralSystem system{p.M, p.K, p.C, p.ratio, p.M, {}};
      control::StructuralCost weights{
          (cost == fem::FieldCost::L2 ? p.M : p.K) * spec.displacement_weight,
          spec.velocity_weight * p.M,
          c * p.M,
          {}};
      control::StructuralLqrOptions coupled;
      coupled.use_closed_form = false;
      const control::StructuralLqrResult lqr = control::structural_lqr(system, weights, coupled);
      REQUIRE_FALSE(lqr.closed_form);
      const analytic::DecoupledModes modes = studies::fem_law_modes(
          spec, modal.frequencies, cost, damping, analytic::InitialStates::EqualAmplitude, c);
      // The coupled CARE's forward error estimate bounds the difference; at 10 elements it is
      // below 1e-10 (care.forward_error_estimate), so 1e-8 relative leaves two decades.
      REQUIRE(lqr.care.forward_error_estimate < 1e-10);
      CHECK(x0.dot(lqr.care.P * x0) == Approx(analytic::optimal_cost(modes)).epsilon(1e-8));

      // u = -d w_t: nodal load -d M q', cost c d^2 q'^T M q'.
      const double d = analytic::best_uniform_damping(modes).velocity_gain;
      const Eigen::Index n = model.free_dofs();
      const Eigen::MatrixXd C = nodal_damping(p, modal) + d * p.M;
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      A.topRightCorner(n, n).setIdentity();
      const Eigen::LLT<Eigen::MatrixXd> mass(p.M);
      A.bottomLeftCorner(n, n) = -mass.solve(p.K);
      A.bottomRightCorner(n, n) = -mass.solve(C);
      Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      Q.topLeftCorner(n, n) = weights.displacement;
      Q.bottomRightCorner(n, n) = weights.velocity + c * d * d * p.M;
      const Eigen::MatrixXd S = control::solve_lyapunov(A, Q);
      // The nodal Lyapunov equation at 10 elements has condition ~1e6 (M^-1 K spans
      // omega_1^2 .. omega_max^2): 1e-8 relative is still 1e2 above its error.
      CHECK(x0.dot(S * x0) == Approx(analytic::uniform_law_cost(modes, 0.0, d)).epsilon(1e-8));
    }
  }
}

TEST_CASE("the calibration reaches the target decay rate", "[locality_law_study]") {
  for (const DampingModel& damping : {DampingModel::none(), DampingModel::modal(5e-5)}) {
    studies::DecayRateCalibrationSpec spec;
    spec.damping = damping;
    const studies::DecayRateCalibration calibration = studies::calibrate_decay_rate(spec);
    CHECK(calibration.relative_error <= 1e-6);
    CHECK(calibration.decay_rate == Approx(10.0).epsilon(1e-6));
    // The least authority: a 1 % dearer control (Lambda 1 % lower... c higher) is slower.
    studies::DecayRateCalibrationSpec dearer = spec;
    dearer.max_locality_number = calibration.locality_number * 0.99;
    CHECK_THROWS_AS(studies::calibrate_decay_rate(dearer), NumericalError);
  }
  studies::DecayRateCalibrationSpec unreachable;
  unreachable.target_decay_rate = 1e4;
  CHECK_THROWS_WITH(studies::calibrate_decay_rate(unreachable),
                    Catch::Contains("unreachable") && Catch::Contains("best reachable"));
  studies::DecayRateCalibrationSpec bad;
  bad.target_decay_rate = -1.0;
  CHECK_THROWS_AS(studies::calibrate_decay_rate(bad), std::invalid_argument);
}

TEST_CASE("the sweep is mesh-converged and its predictions agree", "[locality_law_study]") {
  LocalityLawSpec spec;
  spec.locality_numbers = {1.0, 3.0, 10.0, 20.0, 40.0};
  spec.damping_models = {DampingModel::none(), DampingModel::modal(5e-5)};
  spec.initial_states = {analytic::InitialStates::EqualAmplitude};
  const studies::LocalityLawResult result = studies::run_locality_law(spec);
  REQUIRE(result.points.size() == 2 * 2 * 5);
  CHECK(result.max_refinement_change < 1e-3);  // the study's convergence criterion
  for (const studies::LocalityLawPoint& p : result.points) {
    CAPTURE(fem::to_string(p.cost), to_string(p.damping), p.locality_number);
    CHECK(p.elements == studies::locality_law_elements(spec, p.locality_number));
    // FEM and analytic modes share J's excited modes, to the FEM's frequency error.
    CHECK(p.fem.damping_excess() == Approx(p.analytic.damping_excess()).epsilon(1e-2).margin(1e-6));
    CHECK(p.fem.stiffness_damping_excess() <= p.fem.damping_excess() + 1e-12);
    CHECK(p.optimal_decay_rate > 0.0);
    CHECK(p.damping_decay_rate > 0.0);
  }
  for (const studies::LocalityThreshold& t : result.thresholds) {
    if (t.damping.kind != DampingKind::None || t.cost != fem::FieldCost::L2 ||
        t.law != studies::UniformLawKind::Damping || t.threshold != 0.01)
      continue;
    // Without damping the L2 law is near-optimal from Lambda = 1 up to Lambda* in (10, 20).
    CHECK(std::isnan(t.analytic_lower));
    CHECK(t.analytic_upper > 10.0);
    CHECK(t.analytic_upper < 20.0);
    CHECK(t.fem_upper == Approx(t.analytic_upper).epsilon(0.05));
  }
}

TEST_CASE("the sweep refuses bad specs, naming the problem", "[locality_law_study]") {
  LocalityLawSpec spec;
  spec.locality_numbers = {3.0, 1.0};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("strictly ascending"));
  spec.locality_numbers = {std::nan("")};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("finite"));
  spec.locality_numbers = {};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("empty"));
  spec.locality_numbers = {1.0, 1000.0};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("largest Lambda this limit resolves"));
  spec.locality_numbers = {1.0};
  spec.beam.damping_ratio = 5e-5;
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("damping_ratio must be 0"));
  spec.beam.damping_ratio = 0.0;
  spec.thresholds = {0.0};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("threshold"));
  // Weights at the ends of the double range: refused with the weight named, never a result.
  spec.thresholds = {0.01};
  spec.locality_numbers = {1.0, 10.0};
  spec.displacement_weight = 1e-300;
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("control weight c = a T^4 / Lambda^8"));
  spec.displacement_weight = 1e300;
  spec.costs = {fem::FieldCost::Energy};
  spec.damping_models = {DampingModel::none()};
  CHECK_THROWS_WITH(studies::run_locality_law(spec), Catch::Contains("overflows"));
}

TEST_CASE("a study's damping model sets each mode's damping", "[locality_law_study]") {
  studies::BeamStudyOptions ratio;
  ratio.parameters.elements = 8;
  studies::BeamStudyOptions model = ratio;
  model.parameters.damping_ratio = 0.0;
  model.damping = DampingModel::modal(ratio.parameters.damping_ratio);
  // The constant modal ratio as a model is the parameters' ratio, bit for bit.
  CHECK(studies::make_beam_study(model).problem.A == studies::make_beam_study(ratio).problem.A);

  model.damping = DampingModel::rayleigh(0.3, 2e-6);
  const studies::BeamStudy study = studies::make_beam_study(model);
  const Eigen::Index m = study.modal.frequencies.size();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double omega = study.modal.frequencies(i);
    // A = [[0, Omega], [-Omega, -Gamma]] or [[0, I], [-Omega^2, -Gamma]]: the damping block
    // is -gamma_i = -(alpha + beta omega_i^2) either way, to the rounding of zeta_i.
    CHECK(-study.problem.A(m + i, m + i) ==
          Approx(0.3 + 2e-6 * omega * omega).epsilon(8 * std::numeric_limits<double>::epsilon()));
  }
  model.parameters.damping_ratio = 5e-5;
  CHECK_THROWS_WITH(studies::make_beam_study(model), Catch::Contains("damping given both"));
}

TEST_CASE("the coupled checks agree with the decoupled law", "[locality_law_study]") {
  studies::CoupledLawSpec spec;
  spec.locality_numbers = {2.0, 12.0};
  spec.costs = {fem::FieldCost::L2};
  const std::vector<studies::CoupledLawPoint> points = studies::run_coupled_law(spec);
  REQUIRE(points.size() == 2 * 2);
  for (const studies::CoupledLawPoint& p : points) {
    CAPTURE(to_string(p.damping), p.locality_number);
    // The coupled CARE against the closed forms on the same mesh: its residual is ~1e-15,
    // and its condition on these meshes keeps P to ~1e-9 (the CARE's forward error estimate).
    CHECK(p.J_lqr == Approx(p.J_decoupled).epsilon(1e-7));
    CHECK(p.node_local_cost_ratio >= 1.0 - 1e-9);
    // The LQR is optimal for every initial state, so also over the covariance; the decoupled
    // closed forms give trace(P X0) independently.
    CHECK(p.node_local_cost_ratio_equal_energy >= 1.0 - 1e-9);
    fem::BeamParameters beam = spec.law.beam;
    beam.elements = p.elements;
    const double c = spec.law.displacement_weight *
                     std::pow(studies::normalised_time_unit(beam), 4.0) /
                     std::pow(p.locality_number, 8.0);
    const analytic::DecoupledModes modes =
        studies::fem_law_modes(spec.law, fem::compute_modal_model(fem::BeamModel(beam)).frequencies,
                               p.cost, p.damping, analytic::InitialStates::EqualEnergy, c);
    CHECK(p.J_lqr_equal_energy == Approx(analytic::optimal_cost(modes)).epsilon(1e-7));
    for (const studies::CoupledBand& band : p.bands) {
      CHECK(band.half_width_m == Approx(band.half_width_nodes * 1.0 / p.elements));
      if (band.stabilizing) CHECK(band.cost_ratio >= 1.0 - 1e-9);
      if (band.stabilizing) CHECK(band.cost_ratio_equal_energy >= 1.0 - 1e-9);
    }
  }
  spec.band_widths = {-1.0};
  CHECK_THROWS_WITH(studies::run_coupled_law(spec), Catch::Contains("band width"));
}
