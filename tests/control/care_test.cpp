// solve_care: closed forms (scalar, double integrator, the decoupled modal 2x2 problem),
// invariants on the finite element beam, the iteration-limit status and every error path.
#include "beamlqr/control/care.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>

#include "beamlqr/control/care_doubling.hpp"
#include "beamlqr/studies/beam_study.hpp"

namespace {

using beamlqr::NumericalError;
using beamlqr::control::CareMethod;
using beamlqr::control::CareOptions;
using beamlqr::control::CareResult;
using beamlqr::control::solve_care;
using Eigen::MatrixXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Well-conditioned closed forms (condition ~ 1): a few dozen roundings in the
// factorizations, the refinement and the closed form itself.
constexpr double kClosedFormTolerance = 64 * kEpsilon;

MatrixXd scalar(double value) { return MatrixXd::Constant(1, 1, value); }

CareOptions with_method(CareMethod method) {
  CareOptions options;
  options.method = method;
  return options;
}

// The Sec. 3.4 problem of the finite element beam (Table 1 parameters) at a given size.
beamlqr::studies::LqrProblem beam_problem(const beamlqr::studies::ActuatorLayout& scenario,
                                          int elements) {
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = elements;
  return beamlqr::studies::make_lqr_problem(scenario, parameters);
}

double relative_difference(const MatrixXd& computed, const MatrixXd& exact) {
  return (computed - exact).norm() / exact.norm();
}

}  // namespace

TEST_CASE("scalar CARE matches the closed form", "[care]") {
  // 2 a p - (b^2/r) p^2 + q = 0: p = q / (sqrt(a^2 + g q) - a) for a < 0 and
  // p = (a + sqrt(a^2 + g q)) / g for a >= 0 (g = b^2/r), the forms that do not cancel.
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  const double a = GENERATE(-3.0, -1e-3, 0.0, 0.5, 40.0);
  const double b = 2.0, q = 3.0, r = 0.7;
  const double g = b * b / r;
  const double root = std::sqrt(a * a + g * q);
  const double p = a < 0.0 ? q / (root - a) : (a + root) / g;
  const CareResult result =
      solve_care(scalar(a), scalar(b), scalar(q), scalar(r), with_method(method));
  CAPTURE(a, to_string(method), result.report());
  CHECK(result.info == beamlqr::ComputationInfo::Success);
  CHECK(std::abs(result.P(0, 0) - p) <= kClosedFormTolerance * p);
  CHECK(std::abs(result.gain(0, 0) - b * p / r) <= kClosedFormTolerance * b * p / r);
  // Closed loop a - g p = -sqrt(a^2 + g q).
  CHECK(std::abs(result.closed_loop_poles(0).real() + root) <= kClosedFormTolerance * root);
  CHECK(result.relative_residual <= kClosedFormTolerance);
}

TEST_CASE("double integrator: gain [1, sqrt 3]", "[care]") {
  // x'' = u, Q = I, R = 1: P = [sqrt3, 1; 1, sqrt3], F = [1, sqrt3] (Drake's test case).
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const CareResult result =
      solve_care(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1), with_method(method));
  const double sqrt3 = std::sqrt(3.0);
  MatrixXd P(2, 2), F(1, 2);
  P << sqrt3, 1, 1, sqrt3;
  F << 1, sqrt3;
  CAPTURE(to_string(method), result.report());
  CHECK(relative_difference(result.P, P) <= kClosedFormTolerance);
  CHECK(relative_difference(result.gain, F) <= kClosedFormTolerance);
  CHECK(result.closed_loop_poles.real().maxCoeff() < 0.0);
  // s^2 + sqrt3 s + 1 = 0: s = (-sqrt3 +- i) / 2. The Schur method reports them with a
  // Bauer-Fike bound (a few roundings here), the others from the closed loop's Schur form.
  const std::complex<double> pole(-sqrt3 / 2, 0.5);
  for (Eigen::Index k = 0; k < 2; ++k) {
    const std::complex<double> exact =
        result.closed_loop_poles(k).imag() > 0 ? pole : std::conj(pole);
    CHECK(std::abs(result.closed_loop_poles(k) - exact) <= kClosedFormTolerance);
  }
  if (method == CareMethod::Schur) {
    // The bound is its rounding term here, 2 gamma_4 kappa_F(X1) (||Ac||_F + ||T||_F) ~
    // 29 kappa_F(X1) eps (130 eps measured, kappa_F ~ 4.5): 1024 eps allows kappa_F <= 35.
    CAPTURE(result.pole_error_bound / kEpsilon);
    CHECK(result.pole_error_bound <= 1024 * kEpsilon);
  } else {
    CHECK(std::isnan(result.pole_error_bound));
  }
}

TEST_CASE("condition estimate: a close lower bound of the exact first-order condition", "[care]") {
  // Double integrator (P, Ac = A - B F known in closed form), unbalanced so that the
  // estimate's coordinates are the caller's. ||Omega^-1|| on symmetric 2 x 2 matrices is the
  // largest singular value of the inverse of Omega's 3 x 3 matrix in the orthonormal basis
  // E11, E22, (E12 + E21)/sqrt2. The Schur method estimates it through the eigenvector basis,
  // the sign method through the closed loop's Schur form.
  const CareMethod method = GENERATE(CareMethod::Schur, CareMethod::SignFunction);
  MatrixXd A(2, 2), B(2, 1), P(2, 2), Ac(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double sqrt3 = std::sqrt(3.0);
  P << sqrt3, 1, 1, sqrt3;
  Ac << 0, 1, -1, -sqrt3;
  MatrixXd basis[3] = {MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 2)};
  basis[0](0, 0) = 1;
  basis[1](1, 1) = 1;
  basis[2](0, 1) = basis[2](1, 0) = 1 / std::sqrt(2.0);
  MatrixXd omega(3, 3);
  for (int j = 0; j < 3; ++j) {
    const MatrixXd image = Ac.transpose() * basis[j] + basis[j] * Ac;
    for (int i = 0; i < 3; ++i) omega(i, j) = (basis[i].array() * image.array()).sum();
  }
  const double sep_inverse = Eigen::JacobiSVD<MatrixXd>(omega.inverse()).singularValues()(0);
  const MatrixXd G = B * B.transpose();
  const double exact = sep_inverse *
                       (2 * A.norm() * P.norm() + G.norm() * P.squaredNorm() + std::sqrt(2.0)) /
                       P.norm();
  CareOptions options = with_method(method);
  options.balance = false;
  const CareResult result = solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1.0), options);
  CAPTURE(to_string(method), result.condition_estimate, exact);
  // A power-method value: never above the norm (up to the roundings of P and the solves,
  // a few eps relative), and within a factor 2 of it after its two steps.
  CHECK(result.condition_estimate <= exact * (1 + kClosedFormTolerance));
  CHECK(result.condition_estimate >= 0.5 * exact);
}

TEST_CASE("decoupled modal 2x2 problem matches the kernel closed form", "[care]") {
  // A = [0, 1; -gamma, 0], B = [0; 1], Q = I, R = 1 (one normalised mode, omega^2 = gamma):
  // p12 = sqrt(gamma^2 + 1) - gamma = 1 / (sqrt(gamma^2 + 1) + gamma), p22 = sqrt(1 + 2 p12),
  // p11 = p22 (gamma + p12), from the (1,1), (2,2) and (1,2) entries of the equation.
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  const double gamma = GENERATE(1e-3, 1.0, 22.4, 1e3, 1e6);
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -gamma, 0;
  B << 0, 1;
  const double p12 = 1.0 / (std::hypot(gamma, 1.0) + gamma);
  const double p22 = std::sqrt(1.0 + 2.0 * p12);
  const double p11 = p22 * (gamma + p12);
  const CareResult result =
      solve_care(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1), with_method(method));
  CAPTURE(gamma, to_string(method), result.report());
  // Entry-wise, against sqrt(p_ii p_jj) >= |p_ij| (P >= 0): the scale that the diagonal
  // balancing leaves invariant, so the bound holds for every gamma (p12 itself is
  // O(1/gamma) below it and is not resolved to full relative precision for large gamma).
  CHECK(std::abs(result.P(0, 0) - p11) <= kClosedFormTolerance * p11);
  CHECK(std::abs(result.P(1, 1) - p22) <= kClosedFormTolerance * p22);
  CHECK(std::abs(result.P(0, 1) - p12) <= kClosedFormTolerance * std::sqrt(p11 * p22));
  CHECK(result.relative_residual <= kClosedFormTolerance);
}

TEST_CASE("CARE on the beam: invariants and agreement of the methods", "[care][beam]") {
  const beamlqr::studies::ActuatorLayout scenario =
      GENERATE(beamlqr::studies::ActuatorLayout{beamlqr::studies::NodalLoads{}},
               beamlqr::studies::ActuatorLayout{beamlqr::studies::PointForces{}});
  const int elements = GENERATE(3, 5, 10);
  const beamlqr::studies::LqrProblem problem = beam_problem(scenario, elements);
  const Eigen::Index n = problem.A.rows();
  CareResult results[3];
  int k = 0;
  for (const CareMethod method :
       {CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling}) {
    CareResult& result = results[k++];
    result = solve_care(problem.A, problem.B, problem.Q, problem.R, with_method(method));
    CAPTURE(to_string(scenario), elements, to_string(method), result.report());
    CHECK(result.info == beamlqr::ComputationInfo::Success);
    CHECK(result.method == method);
    CHECK(result.P == result.P.transpose());
    // Backward error at round-off: the residual of a backward stable solution is a modest
    // multiple of n eps (Newton-Kleinman refines until it stops decreasing).
    CHECK(result.relative_residual / kEpsilon <= static_cast<double>(n));
    // P >= 0: its smallest eigenvalue is non-negative up to the forward error.
    const double p_min = Eigen::SelfAdjointEigenSolver<MatrixXd>(result.P).eigenvalues()(0);
    CHECK(p_min >= -result.forward_error_estimate * result.P.norm());
    CHECK(result.closed_loop_poles.size() == n);
    CHECK(result.closed_loop_poles.real().maxCoeff() < 0.0);
    // The gain is R^-1 B^T P.
    const MatrixXd gain = problem.R.llt().solve(problem.B.transpose() * result.P);
    CHECK((result.gain - gain).norm() <= 8 * static_cast<double>(n) * kEpsilon * gain.norm());
    CHECK(std::isfinite(result.condition_estimate));
    CHECK(result.condition_estimate >= 1.0);
    CHECK(result.forward_error_estimate > 0.0);
  }
  // The beam's stable eigenvalues are distinct: the Schur method keeps its eigenvector basis,
  // and its poles are the stable Hamiltonian eigenvalues with a bound that proves them stable.
  CHECK_FALSE(results[0].reordered_schur_form);
  const CareResult& schur = results[0];
  REQUIRE(std::isfinite(schur.pole_error_bound));
  CHECK(schur.closed_loop_poles.real().maxCoeff() + schur.pole_error_bound < 0.0);
  // The sign method's poles are the eigenvalues of its own closed loop (dgees), an
  // independent computation: both closed loops agree to the forward errors of P (<= 1e-9
  // relative, checked below), which moves a pole by that times its condition number. 1e-6
  // relative allows condition numbers up to 1e3 (4e-14 is measured) and still catches a
  // missing or misplaced pole.
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> sign_pole = results[1].closed_loop_poles(i);
    double nearest = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j)
      nearest = std::min(nearest, std::abs(schur.closed_loop_poles(j) - sign_pole));
    CAPTURE(i, sign_pole, nearest, schur.pole_error_bound);
    CHECK(nearest <= 1e-6 * std::abs(sign_pole));
  }
  CHECK(std::isnan(results[1].pole_error_bound));
  // Independent methods agree with the Schur result within their combined forward-error
  // estimates (the estimates are first order; a factor 10 covers their looseness).
  for (int other = 1; other < 3; ++other) {
    CAPTURE(to_string(scenario), elements, to_string(results[other].method));
    const double difference = (results[0].P - results[other].P).norm() / results[0].P.norm();
    CHECK(difference <=
          10 * (results[0].forward_error_estimate + results[other].forward_error_estimate));
  }
}

TEST_CASE("CARE without balancing still solves a well-scaled problem", "[care]") {
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -2, -0.5;
  B << 0, 1;
  CareOptions options;
  options.balance = false;
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  options.method = method;
  const CareResult result =
      solve_care(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1), options);
  CHECK(result.relative_residual <= kClosedFormTolerance);
}

TEST_CASE("CARE with a cross term equals the completed-square problem", "[care]") {
  // x^T Q x + 2 x^T N u + u^T R u with u = v - R^-1 N^T x: A - B R^-1 N^T, Q - N R^-1 N^T.
  MatrixXd A(2, 2), B(2, 1), N(2, 1), Q(2, 2);
  A << 0, 1, -3, -0.2;
  B << 0, 1;
  N << 0.3, 0.1;
  Q << 2, 0.2, 0.2, 1;
  const MatrixXd R = scalar(0.5);
  const CareResult with_cross = solve_care(A, B, Q, R, N, CareOptions{});
  const MatrixXd A_completed = A - B * R.inverse() * N.transpose();
  const MatrixXd Q_completed = Q - N * R.inverse() * N.transpose();
  const CareResult completed = solve_care(A_completed, B, Q_completed, R);
  CHECK(relative_difference(with_cross.P, completed.P) <= kClosedFormTolerance);
  const MatrixXd gain = R.inverse() * (B.transpose() * with_cross.P + N.transpose());
  CHECK(relative_difference(with_cross.gain, gain) <= kClosedFormTolerance);
}

TEST_CASE("an iteration limit is a status, not an exception", "[care]") {
  const CareMethod method = GENERATE(CareMethod::SignFunction, CareMethod::Doubling);
  CAPTURE(to_string(method));
  const beamlqr::studies::LqrProblem problem = beam_problem(beamlqr::studies::PointForces{}, 5);
  CareOptions options;
  options.method = method;
  const CareResult converged = solve_care(problem.A, problem.B, problem.Q, problem.R, options);
  REQUIRE(converged.info == beamlqr::ComputationInfo::Success);
  REQUIRE(converged.iterations >= 2);
  // One step short of convergence: the iterate is returned unrefined, with its status.
  options.max_iterations = converged.iterations - 1;
  const CareResult result = solve_care(problem.A, problem.B, problem.Q, problem.R, options);
  CHECK(result.info == beamlqr::ComputationInfo::NoConvergence);
  CHECK(result.iterations == options.max_iterations);
  CHECK(result.refinement_steps == 0);
  CHECK(result.report().find("no-convergence") != std::string::npos);
}

TEST_CASE("doubling with the Cayley parameter at an eigenvalue of A reports no solution",
          "[care][errors]") {
  // A = diag(2, -1) is stabilizable (b reaches the unstable mode); gamma = 2 makes A - gamma I
  // singular, which care_doubling reports as NumericalIssue rather than a wrong P.
  Eigen::MatrixXd A(2, 2);
  A << 2, 0, 0, -1;
  const Eigen::MatrixXd G = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const auto singular = beamlqr::control::care_doubling<double>(A, G, Q, 2.0, 50);
  CHECK(singular.info == beamlqr::ComputationInfo::NumericalIssue);
  // Any other gamma works: P = diag(2 + sqrt 5, sqrt 2 - 1).
  const auto solved = beamlqr::control::care_doubling<double>(A, G, Q, 1.0, 50);
  REQUIRE(solved.info == beamlqr::ComputationInfo::Success);
  CHECK(std::abs(solved.P(0, 0) - (2 + std::sqrt(5.0))) <= kClosedFormTolerance * solved.P(0, 0));
  CHECK(std::abs(solved.P(1, 1) - (std::sqrt(2.0) - 1)) <= kClosedFormTolerance * solved.P(1, 1));
  CHECK(std::abs(solved.P(0, 1)) <= kClosedFormTolerance);
  CHECK_THROWS_AS(
      beamlqr::control::care_doubling<double>(A, G, Eigen::MatrixXd::Identity(3, 3), 1.0, 50),
      std::invalid_argument);
  CHECK_THROWS_AS(beamlqr::control::care_doubling<double>(A, G, Q, 1.0, 0), std::invalid_argument);
}

TEST_CASE("Schur method: a defective stable eigenvalue takes the reordered Schur form", "[care]") {
  // A = -I + N (a Jordan block at -1), B = 0: the Hamiltonian's stable eigenvalue -1 is
  // defective, its eigenvectors cannot span the stable subspace, and P is the Lyapunov
  // solution of A^T P + P A + I = 0: P = [1/2, 1/4; 1/4, 3/4] (by hand, entrywise).
  MatrixXd A(2, 2);
  A << -1, 1, 0, -1;
  MatrixXd P_exact(2, 2);
  P_exact << 0.5, 0.25, 0.25, 0.75;
  const CareResult result = solve_care(A, MatrixXd::Zero(2, 1), MatrixXd::Identity(2, 2),
                                       scalar(1.0), with_method(CareMethod::Schur));
  CAPTURE(result.report());
  CHECK(result.reordered_schur_form);
  CHECK(relative_difference(result.P, P_exact) <= kClosedFormTolerance);
  // The reordered form is not normal: no Bauer-Fike bound, the poles come from the closed
  // loop's Schur form (A itself here, B = 0: -1 twice).
  CHECK(std::isnan(result.pole_error_bound));
  CHECK(result.closed_loop_poles.real().maxCoeff() < 0.0);
  // A well-separated spectrum keeps the eigenvector basis.
  const CareResult scalar_case = solve_care(scalar(1.0), scalar(1.0), scalar(1.0), scalar(1.0),
                                            with_method(CareMethod::Schur));
  CHECK_FALSE(scalar_case.reordered_schur_form);
}

TEST_CASE("CARE on a stable system with a lightly damped, unweighted mode", "[care]") {
  // A stable, Q = 0 on the second mode: P exists (no false "not stabilizable").
  MatrixXd A = MatrixXd::Zero(4, 4);
  A(0, 1) = 1;
  A(1, 0) = -400;
  A(1, 1) = -2e-3;
  A(2, 3) = 1;
  A(3, 2) = -1.2e10;
  A(3, 3) = -2 * 5e-5 * std::sqrt(1.2e10);
  MatrixXd B = MatrixXd::Zero(4, 1);
  B(1, 0) = 1e6;
  B(3, 0) = 1e6;
  MatrixXd Q = MatrixXd::Zero(4, 4);
  Q(0, 0) = 1;
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  const CareResult result = solve_care(A, B, Q, scalar(0.01), with_method(method));
  CAPTURE(to_string(method), result.report());
  CHECK(result.closed_loop_poles.real().maxCoeff() < 0.0);
  CHECK(result.relative_residual <= 4 * 4 * kEpsilon);
}

TEST_CASE("solve_care rejects bad input, naming the problem", "[care][errors]") {
  const MatrixXd A = -MatrixXd::Identity(2, 2);
  const MatrixXd B = MatrixXd::Ones(2, 1);
  const MatrixXd Q = MatrixXd::Identity(2, 2);
  const MatrixXd R = scalar(1.0);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(solve_care(MatrixXd::Ones(2, 3), B, Q, R), Contains("A must be square"));
  CHECK_THROWS_WITH(solve_care(MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(0, 0), R),
                    Contains("A must be square and non-empty"));
  CHECK_THROWS_WITH(solve_care(A, MatrixXd::Ones(3, 1), Q, R), Contains("B must have 2 rows"));
  CHECK_THROWS_WITH(solve_care(A, MatrixXd(2, 0), Q, MatrixXd(0, 0)),
                    Contains("at least one column"));
  CHECK_THROWS_WITH(solve_care(A, B, MatrixXd::Identity(3, 3), R), Contains("Q must be 2 x 2"));
  CHECK_THROWS_WITH(solve_care(A, B, Q, MatrixXd::Identity(2, 2)), Contains("R must be 1 x 1"));
  CHECK_THROWS_WITH(solve_care(A, B, Q, R, MatrixXd::Ones(1, 1), CareOptions{}),
                    Contains("N must be 2 x 1"));
  MatrixXd not_finite = A;
  not_finite(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(solve_care(not_finite, B, Q, R), Contains("A has non-finite"));
  CHECK_THROWS_WITH(solve_care(A, MatrixXd::Constant(2, 1, INFINITY), Q, R),
                    Contains("B has non-finite"));
  CHECK_THROWS_WITH(solve_care(A, B, not_finite, R), Contains("Q has non-finite"));
  CHECK_THROWS_WITH(solve_care(A, B, Q, scalar(NAN)), Contains("R has non-finite"));
  CHECK_THROWS_WITH(solve_care(A, B, Q, R, MatrixXd::Constant(2, 1, NAN), CareOptions{}),
                    Contains("N has non-finite"));
  MatrixXd asymmetric = Q;
  asymmetric(0, 1) = 0.5;
  CHECK_THROWS_WITH(solve_care(A, B, asymmetric, R), Contains("Q is not symmetric"));
  MatrixXd R2(2, 2);
  R2 << 1, 0.5, 0, 1;
  CHECK_THROWS_WITH(solve_care(A, MatrixXd::Ones(2, 2), Q, R2), Contains("R is not symmetric"));
  CHECK_THROWS_WITH(solve_care(A, B, Q, scalar(-1.0)), Contains("R is not positive definite"));
  CHECK_THROWS_WITH(solve_care(A, B, Q, scalar(0.0)), Contains("R is not positive definite"));
  // An indefinite Q, or [Q, N; N^T, R] indefinite although Q and R are definite, is valid
  // input (care_carex_test.cpp solves such problems).
  MatrixXd indefinite(2, 2);
  indefinite << 1, 0, 0, -1e-3;
  CHECK_NOTHROW(solve_care(A, B, indefinite, R));
  CHECK_NOTHROW(solve_care(A, B, Q, R, MatrixXd::Constant(2, 1, 2.0), CareOptions{}));
  CareOptions options;
  options.max_iterations = 0;
  CHECK_THROWS_WITH(solve_care(A, B, Q, R, options), Contains("max_iterations"));
  options = CareOptions{};
  options.max_refinement_steps = -1;
  CHECK_THROWS_WITH(solve_care(A, B, Q, R, options), Contains("max_refinement_steps"));
  options = CareOptions{};
  options.refinement_target = -1.0;
  CHECK_THROWS_WITH(solve_care(A, B, Q, R, options), Contains("refinement_target"));
  options = CareOptions{};
  options.method = static_cast<CareMethod>(7);  // e.g. a value cast from a config file
  CHECK_THROWS_WITH(solve_care(A, B, Q, R, options), Contains("options.method = 7"));
  options.balance = false;
  CHECK_THROWS_AS(solve_care(A, B, Q, R, options), std::invalid_argument);
  CHECK_THROWS_AS(solve_care(A, B, asymmetric, R), std::invalid_argument);
}

TEST_CASE("solve_care reports a missing stabilizing solution", "[care][errors]") {
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  using Catch::Matchers::Contains;
  // Unstable and uncontrollable: Hamiltonian eigenvalues +-1 but the +1 mode cannot move.
  {
    MatrixXd A(2, 2), B(2, 1);
    A << 1, 0, 0, -1;
    B << 0, 1;
    CHECK_THROWS_AS(solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1.0), with_method(method)),
                    NumericalError);
  }
  // Undamped oscillator that no input reaches: Hamiltonian eigenvalues at +-i.
  {
    MatrixXd A(2, 2);
    A << 0, 1, -1, 0;
    // Doubling's breakdown says only that it cannot tell; the fallback hands the verdict to
    // balanced Schur.
    CHECK_THROWS_WITH(solve_care(A, MatrixXd::Zero(2, 1), MatrixXd::Identity(2, 2), scalar(1.0),
                                 with_method(method)),
                      Contains(method == CareMethod::Doubling ? "cannot tell whether a stabilizing"
                                                              : "no stabilizing solution"));
    CareOptions fallback = with_method(method);
    fallback.fallback_to_schur = true;
    CHECK_THROWS_WITH(
        solve_care(A, MatrixXd::Zero(2, 1), MatrixXd::Identity(2, 2), scalar(1.0), fallback),
        Contains("no stabilizing solution"));
  }
  // Undamped oscillator with Q = 0: P = 0 solves the equation but does not stabilize.
  {
    MatrixXd A(2, 2), B(2, 1);
    A << 0, 1, -1, 0;
    B << 0, 1;
    CHECK_THROWS_AS(solve_care(A, B, MatrixXd::Zero(2, 2), scalar(1.0), with_method(method)),
                    NumericalError);
  }
}

// Found by tests/fuzz/care_input_fuzzer: weights and couplings near the ends of the double
// range (B ~ 1e48, a coupling ~ 1e173, Q ~ 1e150, R = 1e300) whose solution, finite in the
// balanced and scaled coordinates, overflows in the caller's. It was returned as Success
// with infinite entries in P and the gain; it must be reported instead: as the overflow, or
// as the precision limit (scaled to unit size, the entries that decide its stabilizability
// lie 1e-181 below max |Q| and leave the double range).
TEST_CASE("solve_care reports a solution that overflows the caller's coordinates",
          "[care][errors]") {
  MatrixXd A(3, 3), B(3, 1), Q(3, 3);
  A << 7.291122019556398e-304, 0.5, 5.41117215742e-312,  //
      -0.000457763671875, 7.291122019556398e-304, 0.0,   //
      5.252148727641338e+173, -0.000457763671875, 0.0;
  B << 0.0, 2.649024683356969e+48, 0.0;
  Q << 0.0, -3.1551558598498024e-31, 5.678650507663608e-270,  //
      0.0, 5.933916464425887e-272, 1e+150,                    //
      -5.2788255588050644e-273, 0.0, 1e+150;
  Q = (0.5 * (Q + Q.transpose())).eval();
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  CAPTURE(beamlqr::control::to_string(method));
  try {
    const CareResult result = solve_care(A, B, Q, scalar(1e300), with_method(method));
    // A result is only acceptable with every entry finite.
    CHECK(result.P.allFinite());
    CHECK(result.gain.allFinite());
  } catch (const NumericalError& error) {
    // The overflow, the precision limit, or (without options.fallback_to_schur) a breakdown
    // of the doubling iteration that says it gives no verdict.
    CHECK_THAT(error.what(), Catch::Matchers::Contains("overflow") ||
                                 Catch::Matchers::Contains("too far apart") ||
                                 Catch::Matchers::Contains("broke down"));
  }
}

TEST_CASE("care_relative_residual is zero for the exact scalar solution", "[care]") {
  // a = 0, b = 1, q = 4, r = 1: p = 2 exactly.
  CHECK(beamlqr::control::care_relative_residual(scalar(0.0), scalar(1.0), scalar(4.0), scalar(1.0),
                                                 scalar(2.0)) == 0.0);
  // p = 1 leaves residual -1 + 4 = 3 against a scale 4 + 0 + 1.
  CHECK(beamlqr::control::care_relative_residual(scalar(0.0), scalar(1.0), scalar(4.0), scalar(1.0),
                                                 scalar(1.0)) ==
        Approx(3.0 / 5.0).epsilon(4 * kEpsilon));
  CHECK_THROWS_AS(beamlqr::control::care_relative_residual(scalar(0.0), scalar(1.0), scalar(4.0),
                                                           scalar(1.0), MatrixXd::Ones(2, 2)),
                  std::invalid_argument);
}

TEST_CASE(
    "extreme weights: solved, or an honest status or message, never a wrong success (any method)",
    "[care][errors]") {
  // Damped oscillator x'' + 0.1 x' + x = u, Q = q I, R = r: stabilizable and detectable for
  // every q, r > 0. Closed form in cancellation-free form (p12, p22 roots of quadratics).
  const double a = 1.0, b = 0.1;
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -a, -b;
  B << 0, 1;
  using Weights = std::pair<double, double>;
  for (const auto& [q, r] :
       {Weights{1e300, 1e300}, Weights{1e-300, 1e-300}, Weights{1e150, 1e150},
        Weights{1e-150, 1e-150}, Weights{1e20, 1.0}, Weights{1e30, 1.0}, Weights{1e100, 1.0},
        Weights{1e300, 1.0}, Weights{1.0, 1e-150}, Weights{1e-100, 1.0}}) {
    CAPTURE(q, r);
    const double ratio = q / r;
    const double p12 = ratio / (a + std::sqrt(a * a + ratio));
    const double p22 = (2 * p12 + ratio) / (b + std::sqrt(b * b + 2 * p12 + ratio));
    MatrixXd exact(2, 2);
    exact << b * p12 + a * p22 + p12 * p22, p12, p12, p22;
    exact *= r;
    for (const CareMethod method :
         {CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling}) {
      for (const bool balance : {true, false}) {
        CAPTURE(method, balance);
        CareOptions options = with_method(method);
        options.balance = balance;
        try {
          const CareResult result =
              solve_care(A, B, q * MatrixXd::Identity(2, 2), scalar(r), options);
          if (result.info != beamlqr::ComputationInfo::Success) continue;  // an honest status
          const double error =
              ((result.P - exact).cwiseAbs().array() / exact.cwiseAbs().array()).maxCoeff();
          // A success is right to within its own forward error estimate.
          CHECK(error <= std::max(kClosedFormTolerance, 10 * result.forward_error_estimate));
        } catch (const NumericalError& error) {
          // The precision limit (named by the Schur method's count or by the closed loop's
          // poles), or a doubling breakdown that says it gives no verdict.
          CHECK_THAT(error.what(), Catch::Contains("too far apart") ||
                                       Catch::Contains("doubling iteration broke down"));
        }
      }
    }
  }
  // Q and R scaled together are the same problem: always solved.
  for (const double s : {1e300, 1e-300, 1e150, 1e-150}) {
    CAPTURE(s);
    const CareResult scaled = solve_care(A, B, s * MatrixXd::Identity(2, 2), scalar(s));
    const CareResult unit = solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1.0));
    CHECK(scaled.info == beamlqr::ComputationInfo::Success);
    CHECK((scaled.P / s - unit.P).norm() <= kClosedFormTolerance * unit.P.norm());
  }
}

TEST_CASE("every CARE method's name parses back, and only those", "[care]") {
  for (const CareMethod method : beamlqr::control::kCareMethods)
    CHECK(beamlqr::control::parse_care_method(to_string(method)) == method);
  CHECK_THROWS_WITH(beamlqr::control::parse_care_method("newton"),
                    "unknown CARE method 'newton' (expected 'schur', 'sign-function' or "
                    "'doubling')");
  CHECK_THROWS_AS(beamlqr::control::parse_care_method("Schur"), std::invalid_argument);
}
