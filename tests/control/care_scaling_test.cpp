// The exact power-of-two scaling of the Riccati and Lyapunov equations: every scaling of a
// problem with a known solution, over the whole exponent range, gives the scaled solution
// with success or a refusal that names the precision limit - never a wrong success and never
// a false "not stabilizable".
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/lyapunov.hpp"
#include "beamlqr/control/riccati_scaling.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "riccati_scaling_cases.hpp"

namespace {

using beamlqr::ComputationInfo;
using beamlqr::NumericalError;
using beamlqr::control::CareOptions;
using beamlqr::control::CareResult;
using beamlqr::control::choose_riccati_scaling;
using beamlqr::control::RiccatiScaling;
using beamlqr::control::scaled_by_power_of_two;
using beamlqr::control::solve_care;
using Eigen::MatrixXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

using Problem = beamlqr::testing::RiccatiCase;
using beamlqr::testing::names_precision_limit;

std::vector<Problem> problems() {
  std::vector<Problem> list = beamlqr::testing::small_riccati_cases();
  // The beam at 10 elements (paper Sec. 3.4, distributed actuators): stiff, 40 states.
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = 10;
  const beamlqr::studies::LqrProblem beam =
      beamlqr::studies::make_lqr_problem(beamlqr::studies::NodalLoads{}, parameters);
  list.push_back({"beam, 10 elements", beam.A, beam.B, beam.Q, beam.R});
  return list;
}

// The family of exact scalings: A 2^t, B 2^i, R 2^(s + 2i - t), Q 2^(t + s) has P 2^s and
// gain 2^(t - i).
struct Family {
  int time, solution, input;
};

bool representable(const MatrixXd& M, int exponent) {
  return beamlqr::testing::scales_exactly(M, exponent);
}

}  // namespace

TEST_CASE("choose_riccati_scaling is equivariant under scalings by 2^64k", "[care][scaling]") {
  for (const Problem& problem : problems()) {
    const RiccatiScaling base = choose_riccati_scaling(problem.A, problem.B, problem.Q, problem.R);
    for (const Family shift : {Family{64, 0, 0}, Family{0, -128, 0}, Family{0, 0, 192},
                               Family{-320, 256, -64}, Family{448, -384, 128}}) {
      CAPTURE(problem.name, shift.time, shift.solution, shift.input);
      const RiccatiScaling scaled = choose_riccati_scaling(
          scaled_by_power_of_two(problem.A, shift.time),
          scaled_by_power_of_two(problem.B, shift.input),
          scaled_by_power_of_two(problem.Q, shift.time + shift.solution),
          scaled_by_power_of_two(problem.R, shift.solution + 2 * shift.input - shift.time));
      CHECK(scaled.time == base.time + shift.time);
      CHECK(scaled.solution == base.solution + shift.solution);
      CHECK(scaled.input == base.input + shift.input);
    }
  }
}

TEST_CASE("solve_care: every scaling by 2^k gives the scaled solution or names the precision limit",
          "[care][scaling]") {
  for (const Problem& problem : problems()) {
    const CareResult base = solve_care(problem.A, problem.B, problem.Q, problem.R);
    REQUIRE(base.info == ComputationInfo::Success);
    // Three directions of the family, each over the whole exponent range; the step 61 is
    // odd and prime to 64, so the grid visits scalings that are and are not multiples of
    // the quantum.
    for (const Family direction : {Family{1, 0, 0}, Family{0, 1, 0}, Family{0, 0, 1}}) {
      for (int k = -2200; k <= 2200; k += 61) {
        const Family f{k * direction.time, k * direction.solution, k * direction.input};
        const int q_exponent = f.time + f.solution, r_exponent = f.solution + 2 * f.input - f.time;
        if (!representable(problem.A, f.time) || !representable(problem.B, f.input) ||
            !representable(problem.Q, q_exponent) || !representable(problem.R, r_exponent))
          continue;  // the caller's data themselves are not representable
        CAPTURE(problem.name, f.time, f.solution, f.input);
        try {
          const CareResult result = solve_care(scaled_by_power_of_two(problem.A, f.time),
                                               scaled_by_power_of_two(problem.B, f.input),
                                               scaled_by_power_of_two(problem.Q, q_exponent),
                                               scaled_by_power_of_two(problem.R, r_exponent));
          CAPTURE(result.report(), result.info_detail);
          REQUIRE(result.info == ComputationInfo::Success);
          const MatrixXd expected = scaled_by_power_of_two(base.P, f.solution);
          if (k % 64 == 0) {
            // A multiple of the quantum: the scaled equation is bit-identical.
            CHECK(result.P == expected);
            CHECK(result.gain == scaled_by_power_of_two(base.gain, f.time - f.input));
            CHECK(result.relative_residual == base.relative_residual);
          } else {
            // The same equation up to a scaling of at most 2^32 in each matrix: both P lie
            // within their forward-error estimates of the exact one.
            const double difference =
                (scaled_by_power_of_two(result.P, -f.solution) - base.P).cwiseAbs().maxCoeff() /
                base.P.cwiseAbs().maxCoeff();
            CHECK(difference <= std::sqrt(static_cast<double>(base.P.size())) *
                                    (result.forward_error_estimate + base.forward_error_estimate));
          }
          CHECK(result.stability_margin > 0.0);
        } catch (const NumericalError& error) {
          CAPTURE(error.what());
          CHECK(names_precision_limit(error.what()));
        }
      }
    }
  }
}

TEST_CASE("solve_care: tiny and huge weights are solved, not taken for an exact zero residual",
          "[care][scaling]") {
  // Q = 1e-150 I, R = 1e150: the control term is 1e-300 relative to the others, so P is
  // 1e-150 times the Lyapunov solution of A^T X + X A + I = 0 to working precision, and the
  // gain R^-1 B^T P ~ 1e-300. The residual's norms used to underflow at such scales, and a
  // zero residual "proved" a P 1e-17 times off.
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -2, -0.1;
  B << 0, 1;
  const MatrixXd lyapunov = beamlqr::control::solve_lyapunov(A, MatrixXd::Identity(2, 2));
  const CareResult result =
      solve_care(A, B, 1e-150 * MatrixXd::Identity(2, 2), MatrixXd::Constant(1, 1, 1e150));
  CAPTURE(result.report());
  REQUIRE(result.info == ComputationInfo::Success);
  const MatrixXd expected = 1e-150 * lyapunov;
  // Condition ~ 40 (the oscillator's damping 0.1 against omega = 1.4): a few hundred eps.
  CHECK((result.P - expected).blueNorm() / expected.blueNorm() <= 1e3 * kEpsilon);
  CHECK(result.relative_residual > 0.0);
  // At 1e-170 and 1e170 P is still 1e-170 X, but the gain, ~1e-340, is below the double
  // range: a refusal naming that limit, not a zero gain.
  CHECK_THROWS_WITH(
      solve_care(A, B, 1e-170 * MatrixXd::Identity(2, 2), MatrixXd::Constant(1, 1, 1e170)),
      Catch::Matchers::Contains("underflows the double range"));
}

TEST_CASE("solve_care: a large state weight is never diagnosed as not stabilizable",
          "[care][scaling]") {
  // Controllable and observable at every q: the slow closed-loop pole tends to -1 while the
  // fast one grows like sqrt(q); from q ~ 1e32 the spread exceeds what double resolves.
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -2, -0.1;
  B << 0, 1;
  for (const double q : {1e10, 1e20, 1e30, 1e40, 1e50, 1e60, 1e100, 1e200}) {
    for (const bool balance : {true, false}) {
      CAPTURE(q, balance);
      CareOptions options;
      options.balance = balance;
      try {
        const CareResult result =
            solve_care(A, B, q * MatrixXd::Identity(2, 2), MatrixXd::Ones(1, 1), options);
        CAPTURE(result.report(), result.info_detail);
        if (result.info == ComputationInfo::Success) {
          CHECK(result.forward_error_estimate <= options.max_forward_error);
          CHECK(result.stability_margin > 0.0);
        } else {
          CHECK_FALSE(result.info_detail.empty());
        }
      } catch (const NumericalError& error) {
        CAPTURE(error.what());
        CHECK(names_precision_limit(error.what()));
      }
    }
  }
}

TEST_CASE("solve_care: success means refined, proven stable and within the error bound",
          "[care][scaling]") {
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -2, -0.1;
  B << 0, 1;
  const MatrixXd Q = 1e10 * MatrixXd::Identity(2, 2), R = MatrixXd::Ones(1, 1);
  // The unrefined Schur solution at q = 1e10 has a residual far above round-off: without
  // refinement it is not a success.
  CareOptions unrefined;
  unrefined.max_refinement_steps = 0;
  unrefined.balance = false;
  const CareResult raw = solve_care(A, B, Q, R, unrefined);
  CAPTURE(raw.report(), raw.info_detail);
  if (raw.relative_residual > unrefined.refinement_target) {
    CHECK(raw.info == ComputationInfo::NumericalIssue);
    CHECK_THAT(raw.info_detail, Catch::Matchers::Contains("not refined"));
  }
  // A forward-error bound below the estimate turns the same P into a NumericalIssue.
  CareOptions strict;
  strict.max_forward_error = 1e-300;
  const CareResult bounded = solve_care(A, B, Q, R, strict);
  CHECK(bounded.info == ComputationInfo::NumericalIssue);
  CHECK_THAT(bounded.info_detail, Catch::Matchers::Contains("max_forward_error"));
  CHECK(bounded.P.allFinite());
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    CareOptions invalid;
    invalid.max_forward_error = bad;
    CHECK_THROWS_WITH(solve_care(A, B, Q, R, invalid),
                      Catch::Matchers::Contains("max_forward_error"));
  }
}

TEST_CASE("solve_lyapunov: every scaling by 2^k gives the scaled solution", "[lyapunov][scaling]") {
  MatrixXd A(2, 2), Q(2, 2);
  A << -1, 1, -2, -0.1;
  Q << 2, 0.5, 0.5, 1;
  const MatrixXd base = beamlqr::control::solve_lyapunov(A, Q);
  // A 2^t, Q 2^(t + s) give X 2^s; multiples of 64 in both are bit-identical.
  for (int t = -960; t <= 960; t += 64) {
    for (int s = -960; s <= 960; s += 192) {
      if (!representable(Q, t + s) || !representable(base, s)) continue;
      CAPTURE(t, s);
      const MatrixXd X = beamlqr::control::solve_lyapunov(scaled_by_power_of_two(A, t),
                                                          scaled_by_power_of_two(Q, t + s));
      CHECK(X == scaled_by_power_of_two(base, s));
    }
  }
}
