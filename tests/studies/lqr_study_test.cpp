// The control study as a value: run_lqr_study returns the numbers of its parts (the LQR of
// make_beam_study, its Lyapunov cost, the band trade-off), the consistent field costs are the
// same optimal control problem whichever way the loads are parameterised, and every
// invalid spec is refused before anything is solved.
#include "beamlqr/studies/lqr_study.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <variant>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/control/structural_lqr.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/consistent_cost.hpp"
#include "studies/small_beam_study.hpp"

namespace {

using beamlqr::studies::ActuatorLayout;
using beamlqr::studies::BeamStudyOptions;
using beamlqr::studies::FieldCostSpec;
using beamlqr::studies::LqrStudyResult;
using beamlqr::studies::LqrStudySpec;
using beamlqr::studies::NodalLoads;
using beamlqr::studies::PointForces;
using Eigen::MatrixXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// A six-element study with a short response (the numbers do not depend on the horizon).
LqrStudySpec small_spec(BeamStudyOptions setup) {
  LqrStudySpec spec;
  spec.setup = std::move(setup);
  spec.setup.parameters.elements = 6;
  spec.response.horizon_s = 0.05;
  spec.response.samples = 51;
  spec.deflection_window_samples = 11;
  spec.cross_check_window_s = 0.005;
  return spec;
}

BeamStudyOptions field_setup(beamlqr::studies::ActuatorLayout layout,
                             beamlqr::fem::FieldCost kind = beamlqr::fem::FieldCost::L2) {
  BeamStudyOptions setup;
  setup.layout = layout;
  FieldCostSpec cost;
  cost.kind = kind;
  setup.cost = cost;
  return setup;
}

}  // namespace

TEST_CASE("run_lqr_study: the LQR, its cost and its bands are those of the parts",
          "[studies][lqr_study]") {
  const ActuatorLayout scenario =
      GENERATE(ActuatorLayout{NodalLoads{}}, ActuatorLayout{PointForces{}});
  const LqrStudyResult result =
      beamlqr::studies::run_lqr_study(small_spec(beamlqr::studies::paper_study_options(scenario)));
  const beamlqr::control::CareResult parts =
      beamlqr::test::lqr_of(beamlqr::test::small_study(scenario, 6));
  // The same problem through the same solver: identical to the last bit.
  CHECK(result.lqr.gain == parts.gain);
  CHECK(result.J == result.J_lqr);
  CHECK(result.J_lqr == result.study.problem.x0.dot(parts.P * result.study.problem.x0));
  const double tolerance = beamlqr::test::cost_tolerance(result.lqr, result.study.problem.A.rows());
  CHECK(std::abs(result.performance.J - result.J_lqr) <= tolerance * result.J_lqr);
  CHECK(result.performance.closed_loop_max_real < 0.0);
  CHECK(result.open_loop.closed_loop_max_real < 0.0);  // the beam is damped
  CHECK(result.cross_check.agrees);
  // Full width keeps every entry: the LQR itself.
  REQUIRE(!result.bands.empty());
  CHECK(result.bands.back().half_width == 6);
  CHECK(std::abs(result.bands.back().cost_ratio - 1.0) <= tolerance);
  CHECK(std::abs(result.bands.back().displacement_banded_cost_ratio - 1.0) <= tolerance);
  CHECK(std::abs(result.bands.back().velocity_banded_cost_ratio - 1.0) <= tolerance);
  CHECK(result.gain_maps.blocks.has_value() == std::holds_alternative<NodalLoads>(scenario));
  CHECK(result.gain_maps.profiles.has_value() == std::holds_alternative<PointForces>(scenario));
}

TEST_CASE("run_lqr_study: the collocated and banded controllers", "[studies][lqr_study]") {
  LqrStudySpec spec = small_spec(beamlqr::studies::paper_study_options(PointForces{}));
  spec.controller = beamlqr::studies::CollocatedController{};
  const LqrStudyResult collocated = beamlqr::studies::run_lqr_study(spec);
  REQUIRE(collocated.collocated.has_value());
  CHECK(collocated.bands.empty());
  // The LQR is optimal: no other static gain costs less (to the Lyapunov solve's rounding).
  const double tolerance =
      beamlqr::test::cost_tolerance(collocated.lqr, collocated.study.problem.A.rows());
  CHECK(collocated.J >= collocated.J_lqr * (1.0 - tolerance));
  CHECK(collocated.collocated->scale_search.best_cost <= collocated.J * (1.0 + tolerance));

  spec.controller = beamlqr::studies::BandedLqrController{6};  // the whole beam
  const LqrStudyResult banded = beamlqr::studies::run_lqr_study(spec);
  CHECK(std::abs(banded.J - banded.J_lqr) <= tolerance * banded.J_lqr);
  CHECK(std::string(beamlqr::studies::to_string(spec.controller)) == "banded");
}

TEST_CASE("make_beam_study: the L2 cost with a = 1, b = 0.01 is the paper's state weight",
          "[studies][cost]") {
  const beamlqr::studies::BeamStudy paper = beamlqr::test::small_study(NodalLoads{}, 6);
  BeamStudyOptions setup = field_setup(beamlqr::studies::NodalLoads{});
  setup.parameters.elements = 6;
  const beamlqr::studies::BeamStudy l2 = beamlqr::studies::make_beam_study(setup);
  // Phi^T M Phi = I to the eigensolver's orthogonality, a few n eps.
  const double tolerance = 64 * static_cast<double>(paper.problem.Q.rows()) * kEpsilon;
  CHECK((l2.problem.Q - paper.problem.Q).cwiseAbs().maxCoeff() <= tolerance);
  CHECK(l2.problem.A == paper.problem.A);
  CHECK(l2.problem.B == paper.problem.B);
}

TEST_CASE("Field costs: nodal loads and a control field are one optimal control problem",
          "[studies][cost]") {
  const beamlqr::fem::FieldCost kind =
      GENERATE(beamlqr::fem::FieldCost::L2, beamlqr::fem::FieldCost::Energy);
  const LqrStudyResult nodal = beamlqr::studies::run_lqr_study(
      small_spec(field_setup(beamlqr::studies::NodalLoads{}, kind)));
  const LqrStudyResult field = beamlqr::studies::run_lqr_study(
      small_spec(field_setup(beamlqr::studies::ControlField{}, kind)));
  // f = M u: the same J, and the nodal-load gain is M times the field gain.
  const double tolerance =
      10 * (nodal.lqr.forward_error_estimate + field.lqr.forward_error_estimate) +
      64 * static_cast<double>(nodal.study.problem.A.rows()) * kEpsilon;
  CHECK(std::abs(nodal.J_lqr - field.J_lqr) <= tolerance * field.J_lqr);
  const MatrixXd M(field.study.model.mass());
  for (const auto& [load, coefficient] :
       {std::pair{&nodal.lqr_nodal.displacement, &field.lqr_nodal.displacement},
        std::pair{&nodal.lqr_nodal.velocity, &field.lqr_nodal.velocity}}) {
    const MatrixXd mapped = M * *coefficient;
    CHECK((*load - mapped).norm() <= tolerance * load->norm());
  }
  // A consistent cost on nodal loads gives the symmetric gain of a self-adjoint problem,
  // F_1 = M Phi diag(p12) Phi^T M; the paper's R = r I does not.
  const MatrixXd& F1 = nodal.lqr_nodal.displacement;
  CHECK((F1 - F1.transpose()).norm() <= tolerance * F1.norm());
}

TEST_CASE("run_lqr_study: the cross-check window is capped at a number of periods",
          "[studies][lqr_study]") {
  LqrStudySpec spec = small_spec(beamlqr::studies::paper_study_options(PointForces{}));
  spec.cross_check_max_periods = 0.5;
  const LqrStudyResult result = beamlqr::studies::run_lqr_study(spec);
  const double period = 2.0 * std::acos(-1.0) / result.study.modal.frequencies.maxCoeff();
  // Half a period of the six-element beam's highest mode is shorter than 0.005 s.
  REQUIRE(0.5 * period < spec.cross_check_window_s);
  CHECK(result.cross_check.window_s == 0.5 * period);
  CHECK(result.cross_check.agrees);
  CHECK(result.cross_check.steps > 0);
  spec.cross_check_max_periods = 1e9;
  CHECK(beamlqr::studies::run_lqr_study(spec).cross_check.window_s == spec.cross_check_window_s);
  spec.cross_check_max_periods = 0.0;
  CHECK_THROWS_WITH(beamlqr::studies::run_lqr_study(spec), Catch::Contains("periods"));
}

TEST_CASE("run_lqr_study: every phase's time is recorded", "[studies][lqr_study]") {
  const LqrStudyResult result = beamlqr::studies::run_lqr_study(
      small_spec(beamlqr::studies::paper_study_options(NodalLoads{})));
  const beamlqr::studies::LqrStudyTimings& seconds = result.seconds;
  for (const double phase :
       {seconds.care, seconds.performance, seconds.responses, seconds.cross_check, seconds.bands}) {
    CHECK(phase > 0.0);
    CHECK(std::isfinite(phase));
  }
  CHECK(seconds.saturated == 0.0);  // not simulated (no limit)
}

TEST_CASE("run_lqr_study: other supports", "[studies][lqr_study]") {
  BeamStudyOptions setup = beamlqr::studies::paper_study_options(PointForces{});
  setup.boundary_condition = beamlqr::fem::BoundaryCondition::ClampedFree;
  const LqrStudyResult result = beamlqr::studies::run_lqr_study(small_spec(setup));
  CHECK(result.study.problem.A.rows() == 4 * 6);  // only the clamped end removes DOFs
  CHECK(result.performance.closed_loop_max_real < 0.0);
  CHECK(result.lqr.relative_residual <= 4 * kEpsilon * 16);
}

TEST_CASE("run_lqr_study and make_beam_study refuse invalid specs", "[studies][errors]") {
  using beamlqr::studies::run_lqr_study;
  // A field cost weighs int u^2 dx, which point forces do not have.
  LqrStudySpec spec = small_spec(field_setup(beamlqr::studies::PointForces{}));
  CHECK_THROWS_WITH(run_lqr_study(spec), Catch::Contains("point forces"));
  spec = small_spec(field_setup(beamlqr::studies::ControlField{}));
  for (const beamlqr::fem::FieldCostWeights bad :
       {beamlqr::fem::FieldCostWeights{-1.0, 0.01, 0.01},
        beamlqr::fem::FieldCostWeights{1.0, 0.01, 0.0},
        beamlqr::fem::FieldCostWeights{0.0, 0.0, 1.0},
        beamlqr::fem::FieldCostWeights{std::nan(""), 0.01, 0.01}}) {
    std::get<FieldCostSpec>(spec.setup.cost).weights = bad;
    CHECK_THROWS_AS(run_lqr_study(spec), std::invalid_argument);
  }
  // Point force fractions outside (0, 1) or not finite, as actuator_layout.hpp promises.
  for (const std::vector<double>& bad :
       {std::vector<double>{std::nan(""), 0.5}, std::vector<double>{0.5, 7.0},
        std::vector<double>{0.0}, std::vector<double>{}}) {
    spec = small_spec(beamlqr::studies::paper_study_options(PointForces{}));
    spec.setup.layout = beamlqr::studies::PointForces{bad};
    CHECK_THROWS_AS(run_lqr_study(spec), std::invalid_argument);
  }
  spec = small_spec(beamlqr::studies::paper_study_options(PointForces{}));
  spec.saturation_limit = 0.0;
  CHECK_THROWS_WITH(run_lqr_study(spec), Catch::Contains("saturation"));
  spec.saturation_limit = std::numeric_limits<double>::infinity();
  spec.band_half_widths = {1, -1};
  CHECK_THROWS_WITH(run_lqr_study(spec), Catch::Contains("half width"));
  spec.band_half_widths = {};
  spec.controller = beamlqr::studies::BandedLqrController{-2};
  CHECK_THROWS_WITH(run_lqr_study(spec), Catch::Contains("half width"));
  spec.controller = beamlqr::studies::LqrController{};
  spec.cross_check_samples = 1;
  CHECK_THROWS_WITH(run_lqr_study(spec), Catch::Contains("cross-check"));
  spec.cross_check_samples = 21;
  spec.deflection_window_s = -1.0;
  CHECK_THROWS_WITH(run_lqr_study(spec), Catch::Contains("deflection window"));
  CHECK_THROWS_AS(beamlqr::studies::parse_study_cost("l3"), std::invalid_argument);
  CHECK_THROWS_AS(beamlqr::studies::parse_actuator_layout("everywhere"), std::invalid_argument);
  CHECK(std::string(beamlqr::studies::to_string(beamlqr::studies::parse_study_cost("energy"))) ==
        "energy");
  CHECK(std::string(beamlqr::studies::to_string(
            beamlqr::studies::parse_actuator_layout("field"))) == "field");
}

TEST_CASE("Field costs: the study's modal LQR and the structural LQR on M, C, K agree",
          "[studies][cost][structural]") {
  // The same optimal control problem posed twice: in modal coordinates by make_beam_study,
  // and on the nodal matrices by control::structural_lqr (its closed form for the control
  // field and for nodal loads with R = c M^-1). The nodal gains agree to the two solves' forward
  // errors.
  const auto layout = GENERATE(beamlqr::studies::ActuatorLayout{beamlqr::studies::NodalLoads{}},
                               beamlqr::studies::ActuatorLayout{beamlqr::studies::ControlField{}});
  const beamlqr::fem::FieldCost kind =
      GENERATE(beamlqr::fem::FieldCost::L2, beamlqr::fem::FieldCost::Energy);
  BeamStudyOptions setup = field_setup(layout, kind);
  setup.parameters.elements = 8;
  const beamlqr::studies::BeamStudy study = beamlqr::studies::make_beam_study(setup);
  const beamlqr::control::CareResult modal =
      beamlqr::control::lqr(study.problem.A, study.problem.B, study.problem.Q, study.problem.R);
  const beamlqr::studies::NodalGains nodal =
      beamlqr::studies::nodal_gains(modal.gain, study.modal, study.model.mass());

  const beamlqr::fem::NodalCost cost =
      beamlqr::fem::consistent_cost(study.model, kind, std::get<FieldCostSpec>(setup.cost).weights);
  beamlqr::control::StructuralSystem system;
  system.mass = MatrixXd(study.model.mass());
  system.stiffness = MatrixXd(study.model.stiffness());
  system.modal_damping_ratio = setup.parameters.damping_ratio;
  system.input = study.nodal_input;
  beamlqr::control::StructuralCost structural_cost{
      MatrixXd(cost.displacement), MatrixXd(cost.velocity), study.problem.R, MatrixXd()};
  const beamlqr::control::StructuralLqrResult structural =
      beamlqr::control::structural_lqr(system, structural_cost);
  CAPTURE(beamlqr::studies::to_string(layout), beamlqr::fem::to_string(kind));
  CHECK(structural.closed_form);  // Phi^T L R^-1 L^T Phi = I / c for both layouts
  const double tolerance =
      10 * (modal.forward_error_estimate + structural.care.forward_error_estimate) +
      64 * static_cast<double>(study.problem.A.rows()) * kEpsilon;
  CHECK((structural.displacement_gain - nodal.displacement).norm() <=
        tolerance * nodal.displacement.norm());
  CHECK((structural.velocity_gain - nodal.velocity).norm() <= tolerance * nodal.velocity.norm());
}
