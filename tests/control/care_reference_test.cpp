// Forward error of solve_care against a quad-precision reference on the 10-element beam.
//
// Provenance of the reference: computed in this test, not tabulated. The same finite
// element problem (studies::make_lqr_problem, distributed and point scenarios) is solved in
// IEEE binary128 (quad_care_reference: sign function and Newton-Kleinman steps) to a
// residual of 1e-28, so its forward error is ~ condition * 1e-28, far below the 1e-12 the
// double solution must meet.
#include <catch2/catch.hpp>

#include "beamlqr/control/care.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "quad_care_reference.hpp"

namespace {

using beamlqr::control::CareMethod;

// The accuracy target for the 10-element beam.
constexpr double kForwardErrorTarget = 1e-12;
}  // namespace

TEST_CASE("solve_care against a quad-precision reference on the 10-element beam",
          "[care][reference]") {
  const beamlqr::studies::ActuatorLayout scenario =
      GENERATE(beamlqr::studies::ActuatorLayout{beamlqr::studies::NodalLoads{}},
               beamlqr::studies::ActuatorLayout{beamlqr::studies::PointForces{}});
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = 10;
  const beamlqr::studies::LqrProblem problem =
      beamlqr::studies::make_lqr_problem(scenario, parameters);
  const auto reference =
      beamlqr::testing::quad_care_reference(problem.A, problem.B, problem.Q, problem.R);
  REQUIRE(reference);
  const double reference_norm = reference->X.norm();
  for (const CareMethod method :
       {CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling}) {
    beamlqr::control::CareOptions options;
    options.method = method;
    const beamlqr::control::CareResult result =
        beamlqr::control::solve_care(problem.A, problem.B, problem.Q, problem.R, options);
    // The reference rounded to double adds at most eps/2 relative, far below the target.
    const double error = (result.P - reference->X).norm() / reference_norm;
    CAPTURE(to_string(scenario), to_string(method), result.report(), error);
    CHECK(error <= kForwardErrorTarget);
    // The first-order estimate covers the true error (a factor 10 for its looseness).
    CHECK(error <= 10 * result.forward_error_estimate);
  }
}
