#pragma once
// One test body for every backend of the Riccati driver (the dense solve_care and the
// ScaLAPACK solve_care_distributed) x every CareMethod x a set of problems (closed forms,
// CAREX cases with exact solutions, the finite element beam): each documented invariant of
// CareResult (care.hpp) is asserted on each combination.

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/fem/beam_parameters.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "carex.hpp"

namespace beamlqr::test {

struct ContractProblem {
  std::string name;
  Eigen::MatrixXd A, B, Q, R;
  std::optional<Eigen::MatrixXd> exact;  // the closed form or the collection's solution
};

// A backend: solves a problem with the given options, returning the result as CareResult.
struct ContractBackend {
  std::string name;
  std::function<control::CareResult(const ContractProblem&, const control::CareOptions&)> solve;
  // The methods it runs (the distributed input runs the sign function only).
  std::function<bool(control::CareMethod)> runs = [](control::CareMethod) { return true; };
};

inline Eigen::MatrixXd contract_scalar(double value) {
  return Eigen::MatrixXd::Constant(1, 1, value);
}

inline std::vector<ContractProblem> contract_problems() {
  std::vector<ContractProblem> problems;
  // a = b = q = r = 1: p^2 - 2 p - 1 = 0, p = 1 + sqrt(2).
  problems.push_back({"scalar", contract_scalar(1.0), contract_scalar(1.0), contract_scalar(1.0),
                      contract_scalar(1.0), contract_scalar(1.0 + std::sqrt(2.0))});
  // The double integrator with Q = I, R = 1: P = [sqrt(3), 1; 1, sqrt(3)].
  Eigen::MatrixXd A(2, 2), B(2, 1), P(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  P << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  problems.push_back(
      {"double integrator", A, B, Eigen::MatrixXd::Identity(2, 2), contract_scalar(1.0), P});
  for (const carex::CarexCase& example :
       {carex::CarexCase{1, 1, std::numeric_limits<double>::quiet_NaN(), 0},
        carex::CarexCase{2, 3, 1e-6, 0}, carex::CarexCase{2, 4, 1e-4, 0},
        carex::CarexCase{2, 6, 1e6, 0}}) {
    const carex::CarexProblem problem = carex::generate(example);
    problems.push_back({"CAREX " + carex::to_string(example), problem.A, problem.B, problem.Q,
                        problem.R, problem.X});
  }
  fem::BeamParameters parameters;
  parameters.elements = 10;
  const studies::LqrProblem beam = studies::make_lqr_problem(studies::NodalLoads{}, parameters);
  problems.push_back({"beam, 10 elements", beam.A, beam.B, beam.Q, beam.R, std::nullopt});
  return problems;
}

// Every invariant of CareResult for one solve (care.hpp's documentation, item by item).
inline void check_care_contract(const control::CareResult& result,
                                const control::CareOptions& options,
                                const ContractProblem& problem) {
  CAPTURE(result.report(), result.info_detail);
  // The method reported is the method that produced P; without fallback_to_schur, the one
  // requested (no silent fallback).
  CHECK(result.method == options.method);
  CHECK(result.fallback_reason.empty());
  const Eigen::Index n = problem.A.rows();
  REQUIRE(result.P.rows() == n);
  REQUIRE(result.P.cols() == n);
  CHECK(result.P == result.P.transpose());  // exactly symmetric
  CHECK(result.gain.rows() == problem.B.cols());
  CHECK(result.closed_loop_poles.size() == n);
  // estimate_status tells whether the estimates were computed.
  if (!options.estimate_condition) {
    CHECK(result.estimate_status == control::CareEstimateStatus::NotRequested);
    CHECK(std::isnan(result.condition_estimate));
    CHECK(std::isnan(result.forward_error_estimate));
  }
  if (result.estimate_status == control::CareEstimateStatus::Estimated) {
    CHECK(std::isfinite(result.condition_estimate));
    CHECK(std::isfinite(result.forward_error_estimate));
  }
  if (result.info == ComputationInfo::Success) {
    CHECK(result.info_detail.empty());
    // Success means proven: a finite positive margin, every pole in the open left half-plane.
    CHECK(std::isfinite(result.stability_margin));
    CHECK(result.stability_margin > 0.0);
    CHECK(result.closed_loop_poles.real().maxCoeff() < 0.0);
    CHECK(std::isfinite(result.relative_residual));
    if (options.estimate_condition) {
      CHECK(result.estimate_status != control::CareEstimateStatus::NotRequested);
      CHECK(result.forward_error_estimate <= options.max_forward_error);
    }
    // Against the exact solution: within the forward-error estimate, which must never
    // understate the true error (1% for the estimate's own rounding).
    if (problem.exact && options.estimate_condition) {
      const double error = (result.P - *problem.exact).norm() / problem.exact->norm();
      CHECK(error <= 1.01 * result.forward_error_estimate);
    }
  } else {
    // Not a success: the status says why.
    CHECK_FALSE(result.info_detail.empty());
  }
}

// The one body: every backend x method x problem x estimate option.
inline void run_care_contract(const std::vector<ContractBackend>& backends) {
  const std::vector<ContractProblem> problems = contract_problems();
  for (const ContractBackend& backend : backends) {
    for (const control::CareMethod method : control::kCareMethods) {
      if (!backend.runs(method)) continue;
      for (const ContractProblem& problem : problems) {
        for (const bool estimate : {true, false}) {
          control::CareOptions options;
          options.method = method;
          options.estimate_condition = estimate;
          CAPTURE(backend.name, control::to_string(method), problem.name, estimate);
          try {
            check_care_contract(backend.solve(problem, options), options, problem);
          } catch (const NumericalError& error) {
            // Every problem here has a stabilizing solution: only a method's own breakdown,
            // which says that it gives no verdict, may throw.
            CAPTURE(error.what());
            CHECK(method == control::CareMethod::Doubling);
            CHECK_THAT(error.what(), Catch::Matchers::Contains("broke down"));
          }
        }
      }
    }
  }
}

inline ContractBackend dense_backend() {
  return {"dense", [](const ContractProblem& problem, const control::CareOptions& options) {
            return control::solve_care(problem.A, problem.B, problem.Q, problem.R, options);
          }};
}

}  // namespace beamlqr::test
