// Forward error of solve_care against a quad-precision reference on the 10-element beam.
//
// Provenance of the reference: computed in this test, not tabulated. The same finite
// element problem (studies::make_lqr_problem, distributed and point scenarios) is solved in
// IEEE binary128 (Boost.Multiprecision float128, unit roundoff 9.6e-35) by the generic
// sign-function kernel (care_sign_function) and two Newton-Kleinman steps with the generic
// Lyapunov solver (Eigen's RealSchur in float128). Its residual is checked at 1e-28, so its
// forward error is ~ condition * 1e-28, far below the 1e-12 the double solution must meet.
#include <boost/multiprecision/eigen.hpp>
#include <boost/multiprecision/float128.hpp>
#include <catch2/catch.hpp>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/care_residual.hpp"
#include "beamlqr/control/care_sign_function.hpp"
#include "beamlqr/control/lyapunov.hpp"
#include "beamlqr/studies/lqr_scenario.hpp"

namespace {

using Quad = boost::multiprecision::float128;
using QuadMatrix = Eigen::Matrix<Quad, Eigen::Dynamic, Eigen::Dynamic>;
using beamlqr::control::CareMethod;

// The accuracy target for the 10-element beam.
constexpr double kForwardErrorTarget = 1e-12;
// The reference must solve its equation to ~ 1e6 unit roundoffs of binary128.
constexpr double kReferenceResidual = 1e-28;

QuadMatrix reference_solution(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const QuadMatrix Aq = A.cast<Quad>();
  const QuadMatrix Bq = B.cast<Quad>();
  const QuadMatrix Qq = Q.cast<Quad>();
  const QuadMatrix Gq = Bq * R.cast<Quad>().inverse() * Bq.transpose();
  auto solution = beamlqr::control::care_sign_function<Quad>(Aq, Gq, Qq, 200);
  REQUIRE(solution.info == beamlqr::ComputationInfo::Success);
  QuadMatrix P = solution.P;
  for (int step = 0; step < 2; ++step) {
    const QuadMatrix closed_loop = Aq - Gq * P;
    const QuadMatrix residual = Aq.transpose() * P + P * Aq - P * Gq * P + Qq;
    const auto solver = beamlqr::control::LyapunovSolverT<Quad>::from_matrix(closed_loop);
    P += solver.solve(residual);
  }
  const Quad residual = beamlqr::control::care_relative_residual_generic<Quad>(Aq, Gq, Qq, P);
  CAPTURE(static_cast<double>(residual));
  REQUIRE(residual <= Quad(kReferenceResidual));
  return P;
}

}  // namespace

TEST_CASE("solve_care against a quad-precision reference on the 10-element beam",
          "[care][reference]") {
  const beamlqr::studies::LqrScenario scenario =
      GENERATE(beamlqr::studies::LqrScenario::Distributed, beamlqr::studies::LqrScenario::Point);
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = 10;
  const beamlqr::studies::LqrProblem problem =
      beamlqr::studies::make_lqr_problem(scenario, parameters);
  const QuadMatrix reference = reference_solution(problem.A, problem.B, problem.Q, problem.R);
  const double reference_norm = static_cast<double>(reference.norm());
  for (const CareMethod method :
       {CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling}) {
    beamlqr::control::CareOptions options;
    options.method = method;
    const beamlqr::control::CareResult result =
        beamlqr::control::solve_care(problem.A, problem.B, problem.Q, problem.R, options);
    const double error =
        static_cast<double>((result.P.cast<Quad>() - reference).norm()) / reference_norm;
    CAPTURE(to_string(scenario), to_string(method), result.report(), error);
    CHECK(error <= kForwardErrorTarget);
    // The first-order estimate covers the true error (a factor 10 for its looseness).
    CHECK(error <= 10 * result.forward_error_estimate);
  }
}
