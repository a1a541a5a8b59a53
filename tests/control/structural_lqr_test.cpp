// structural_lqr: the 2x2 closed form against solve_care mode by mode, the closed form
// against the coupled modal path on the consistent-cost beam, the nodal residual, symmetry
// and stability, agreement with solve_care on small nodal problems, the point-force beam,
// a rigid-body mode, and every error path.
#include "beamlqr/control/structural_lqr.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/fem/stiffness_factor.hpp"

namespace {

using beamlqr::NumericalError;
using beamlqr::control::CareResult;
using beamlqr::control::solve_care;
using beamlqr::control::structural_lqr;
using beamlqr::control::StructuralCost;
using beamlqr::control::StructuralLqrOptions;
using beamlqr::control::StructuralLqrResult;
using beamlqr::control::StructuralSystem;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

struct Problem {
  StructuralSystem system;
  StructuralCost cost;
};

// The consistent-cost beam with a control field in the Hermite basis: L = M, Q_q = M,
// Q_v = 0.01 M, R = 0.01 M, modal damping (it decouples exactly in the modes).
Problem consistent_beam(int elements) {
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = elements;
  const beamlqr::fem::BeamModel model(parameters);
  Problem problem;
  const MatrixXd M = MatrixXd(model.mass());
  problem.system.mass = M;
  problem.system.stiffness = MatrixXd(model.stiffness());
  problem.system.modal_damping_ratio = parameters.damping_ratio;
  problem.system.input = M;
  problem.cost.displacement = M;
  problem.cost.velocity = 0.01 * M;
  problem.cost.control = 0.01 * M;
  return problem;
}

// Point forces at L/3, L/2, 2L/3: Q_q = M, Q_v = 0.1 M, R = 0.1 I (coupled in the modes).
Problem point_force_beam(int elements) {
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = elements;
  const beamlqr::fem::BeamModel model(parameters);
  const double length = parameters.length;
  Problem problem;
  const MatrixXd M = MatrixXd(model.mass());
  problem.system.mass = M;
  problem.system.stiffness = MatrixXd(model.stiffness());
  problem.system.modal_damping_ratio = parameters.damping_ratio;
  problem.system.input =
      beamlqr::fem::point_force_matrix(model, {length / 3.0, length / 2.0, 2.0 * length / 3.0});
  problem.cost.displacement = M;
  problem.cost.velocity = 0.1 * M;
  problem.cost.control = 0.1 * MatrixXd::Identity(3, 3);
  return problem;
}

// The nodal CARE data x = (q, q'): A = [[0, I], [-M^-1 K, -M^-1 C]], B = [0; M^-1 L],
// Q = blockdiag(Q_q, Q_v); only for small, well-conditioned test problems (K > 0 with
// modal damping).
struct NodalForm {
  MatrixXd A, B, Q;
};

NodalForm nodal_form(const Problem& problem) {
  const StructuralSystem& s = problem.system;
  const Eigen::Index n = s.mass.rows();
  const Eigen::LLT<MatrixXd> mass(s.mass);
  MatrixXd damping = s.damping;
  if (damping.size() == 0) {  // modal damping C = M Phi diag(2 zeta omega) Phi^T M
    const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> modes(s.stiffness, s.mass);
    const MatrixXd M_Phi = s.mass * modes.eigenvectors();
    const VectorXd modal = 2.0 * s.modal_damping_ratio * modes.eigenvalues().cwiseSqrt();
    damping = M_Phi * modal.asDiagonal() * M_Phi.transpose();
  }
  NodalForm form;
  form.A = MatrixXd::Zero(2 * n, 2 * n);
  form.A.topRightCorner(n, n).setIdentity();
  form.A.bottomLeftCorner(n, n) = -mass.solve(s.stiffness);
  form.A.bottomRightCorner(n, n) = -mass.solve(damping);
  form.B = MatrixXd::Zero(2 * n, s.input.cols());
  form.B.bottomRows(n) = mass.solve(s.input);
  form.Q = MatrixXd::Zero(2 * n, 2 * n);
  form.Q.topLeftCorner(n, n) = problem.cost.displacement;
  form.Q.bottomRightCorner(n, n) = problem.cost.velocity;
  return form;
}

double relative_difference(const MatrixXd& computed, const MatrixXd& reference) {
  return (computed - reference).norm() / reference.norm();
}

// The nodal residual is a sum of products over 2n terms on each side of the congruence
// P_x = S^T P_z S; its rounding is a small multiple of (2n) eps.
double residual_tolerance(const Problem& problem) {
  return 4.0 * static_cast<double>(2 * problem.system.mass.rows()) * kEpsilon;
}

// Two solutions of one problem differ by at most the sum of their forward errors; the factor
// 10 covers the estimates' first-order nature (they are within 15% on the beam models), and
// the back transformation adds O(n eps).
double agreement_tolerance(const CareResult& a, const CareResult& b, Eigen::Index n) {
  return 10.0 * (a.forward_error_estimate + b.forward_error_estimate) +
         16.0 * static_cast<double>(n) * kEpsilon;
}

}  // namespace

TEST_CASE("the 2x2 closed form matches solve_care mode by mode on diagonal problems",
          "[structural_lqr]") {
  // Diagonal M, K, C, L, Q_q, Q_v, R: each coordinate is one mode with
  // x_i = (q_i, q_i'), A_i = [[0, 1], [-k/m, -c/m]], B_i = [0; l/m], Q_i = diag(qq, qv).
  std::mt19937 generator(GENERATE(1u, 2u, 3u));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto log_uniform = [&](double low, double high) {
    return std::exp(std::log(low) + unit(generator) * (std::log(high) - std::log(low)));
  };
  const int n = 6;
  VectorXd m(n), k(n), c(n), l(n), qq(n), qv(n), r(n);
  for (int i = 0; i < n; ++i) {
    m(i) = log_uniform(0.1, 10.0);
    k(i) = m(i) * std::pow(log_uniform(1.0, 1e5), 2);  // omega up to 1e5 rad/s
    c(i) = i % 3 == 0 ? 0.0 : 2.0 * log_uniform(1e-4, 0.5) * std::sqrt(k(i) * m(i));
    l(i) = log_uniform(0.1, 10.0);
    qq(i) = i % 4 == 1 ? 0.0 : log_uniform(1e-3, 1e3);  // zero weights, never both
    qv(i) = i % 4 == 2 ? 0.0 : log_uniform(1e-3, 1e3);
    r(i) = log_uniform(1e-3, 1e1);
  }
  k(n - 1) = m(n - 1) * 1e10;  // omega = 1e5 exactly
  Problem problem;
  problem.system.mass = m.asDiagonal();
  problem.system.stiffness = k.asDiagonal();
  problem.system.damping = c.asDiagonal();
  problem.system.input = l.asDiagonal();
  problem.cost.displacement = qq.asDiagonal();
  problem.cost.velocity = qv.asDiagonal();
  problem.cost.control = r.asDiagonal();
  const StructuralLqrResult result = structural_lqr(problem.system, problem.cost);
  REQUIRE(result.closed_form);
  for (int i = 0; i < n; ++i) {
    MatrixXd A(2, 2), B(2, 1), Q = MatrixXd::Zero(2, 2);
    A << 0.0, 1.0, -k(i) / m(i), -c(i) / m(i);
    B << 0.0, l(i) / m(i);
    Q.diagonal() << qq(i), qv(i);
    const CareResult mode = solve_care(A, B, Q, MatrixXd::Constant(1, 1, r(i)));
    MatrixXd P(2, 2);
    P << result.care.P(i, i), result.care.P(i, n + i), result.care.P(n + i, i),
        result.care.P(n + i, n + i);
    CAPTURE(i, std::sqrt(k(i) / m(i)), c(i), qq(i), qv(i), mode.report());
    // The modal closed form has O(1) relative rounding per entry of P_z, and the diagonal
    // back transformation adds a few more; the mode's CARE is solved to its forward error.
    CHECK(relative_difference(P, mode.P) <= 10.0 * mode.forward_error_estimate + 64 * kEpsilon);
    CHECK(std::abs(result.displacement_gain(i, i) - mode.gain(0, 0)) <=
          (10.0 * mode.forward_error_estimate + 64 * kEpsilon) * mode.gain.norm());
    CHECK(std::abs(result.velocity_gain(i, i) - mode.gain(0, 1)) <=
          (10.0 * mode.forward_error_estimate + 64 * kEpsilon) * mode.gain.norm());
  }
  // Every other entry couples different modes and is exactly zero.
  MatrixXd off_diagonal = result.displacement_gain;
  off_diagonal.diagonal().setZero();
  CHECK(off_diagonal.cwiseAbs().maxCoeff() == 0.0);
  CHECK(result.care.relative_residual <= residual_tolerance(problem));
  CHECK(result.care.closed_loop_poles.real().maxCoeff() < 0.0);
}

TEST_CASE("consistent-cost beam: the closed form equals the coupled modal path",
          "[structural_lqr][beam]") {
  const Problem problem = consistent_beam(20);
  const StructuralLqrResult closed = structural_lqr(problem.system, problem.cost);
  StructuralLqrOptions coupled_options;
  coupled_options.use_closed_form = false;
  const StructuralLqrResult coupled = structural_lqr(problem.system, problem.cost, coupled_options);
  REQUIRE(closed.closed_form);
  REQUIRE_FALSE(coupled.closed_form);
  const Eigen::Index n = problem.system.mass.rows();
  CAPTURE(closed.care.report(), coupled.care.report());
  const double tolerance = agreement_tolerance(closed.care, coupled.care, 2 * n);
  CHECK(relative_difference(closed.care.P, coupled.care.P) <= tolerance);
  CHECK(relative_difference(closed.care.gain, coupled.care.gain) <= tolerance);
  CHECK((closed.frequencies - coupled.frequencies).norm() == 0.0);
  // Both report the condition of the balanced modal CARE (the same balancing of the same
  // matrices): the closed form with the exact sep over its mode blocks, solve_care with a
  // power-method lower bound of it, so the closed form's cannot be smaller (1% for the
  // different rounding of the two P).
  CHECK(closed.care.condition_estimate >= 0.99 * coupled.care.condition_estimate);
  for (const StructuralLqrResult* result : {&closed, &coupled}) {
    // CareResult's contract on both paths: Success is proven (a positive margin, both
    // estimates computed and the forward error within the bound).
    CHECK(result->care.info == beamlqr::ComputationInfo::Success);
    CHECK(result->care.stability_margin > 0.0);
    CHECK(result->care.stability_margin <= -result->care.closed_loop_poles.real().maxCoeff());
    CHECK(result->care.estimate_status == beamlqr::control::CareEstimateStatus::Estimated);
    CHECK(result->care.relative_residual <= residual_tolerance(problem));
    CHECK(result->care.P == result->care.P.transpose());
    CHECK(result->care.closed_loop_poles.size() == 2 * n);
    CHECK(result->care.closed_loop_poles.real().maxCoeff() < 0.0);
    CHECK(result->displacement_gain == result->care.gain.leftCols(n));
    CHECK(result->velocity_gain == result->care.gain.rightCols(n));
  }
  // The poles are invariant under the change of coordinates: the same set on both paths.
  std::vector<double> closed_moduli, coupled_moduli;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    closed_moduli.push_back(std::abs(closed.care.closed_loop_poles(i)));
    coupled_moduli.push_back(std::abs(coupled.care.closed_loop_poles(i)));
  }
  std::sort(closed_moduli.begin(), closed_moduli.end());
  std::sort(coupled_moduli.begin(), coupled_moduli.end());
  for (std::size_t i = 0; i < closed_moduli.size(); ++i) {
    CHECK(std::abs(closed_moduli[i] - coupled_moduli[i]) <= 1e3 * tolerance * closed_moduli[i]);
  }
}

TEST_CASE("small nodal problems: structural_lqr agrees with solve_care on the nodal form",
          "[structural_lqr]") {
  // Random SPD M, K, PSD C (Rayleigh damping, which decouples, or a general one, which does
  // not), two inputs; the nodal form of four coordinates is well conditioned.
  const bool rayleigh = GENERATE(true, false);
  std::mt19937 generator(7u);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto random = [&](int rows, int cols) {
    MatrixXd X(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) X(i, j) = normal(generator);
    return X;
  };
  const int n = 4, m = 2;
  const MatrixXd a = random(n, n), b = random(n, n), c = random(n, n), d = random(n, n);
  Problem problem;
  problem.system.mass = a * a.transpose() + MatrixXd::Identity(n, n);
  problem.system.stiffness = b * b.transpose() + MatrixXd::Identity(n, n);
  problem.system.damping =
      rayleigh ? MatrixXd(0.05 * problem.system.mass + 0.02 * problem.system.stiffness)
               : MatrixXd(0.1 * c * c.transpose());
  problem.system.input = random(n, m);
  problem.cost.displacement = d * d.transpose();
  problem.cost.velocity = MatrixXd::Identity(n, n);
  problem.cost.control = MatrixXd::Identity(m, m) + 0.1 * MatrixXd::Ones(m, m);
  const StructuralLqrResult result = structural_lqr(problem.system, problem.cost);
  const NodalForm form = nodal_form(problem);
  const CareResult nodal = solve_care(form.A, form.B, form.Q, problem.cost.control);
  CAPTURE(rayleigh, result.care.report(), nodal.report());
  CHECK_FALSE(result.closed_form);  // d d^T and the inputs couple the modes
  const double tolerance = agreement_tolerance(result.care, nodal, 2 * n);
  CHECK(relative_difference(result.care.P, nodal.P) <= tolerance);
  CHECK(relative_difference(result.care.gain, nodal.gain) <= tolerance);
  CHECK(result.care.relative_residual <= residual_tolerance(problem));
  // The nodal residual as solve_care defines it, evaluated directly on the nodal form.
  const double direct = beamlqr::control::care_relative_residual(
      form.A, form.B, form.Q, problem.cost.control, result.care.P);
  CHECK(std::abs(direct - result.care.relative_residual) <= residual_tolerance(problem));
  // The frequencies are those of the pencil (K, M): both eigensolvers are backward stable,
  // |delta omega^2| <= c n eps omega_max^2, so |delta omega| / omega <= c n eps (omega_max /
  // omega_min)^2 / 2.
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> pencil(problem.system.stiffness,
                                                                  problem.system.mass);
  const VectorXd omega = pencil.eigenvalues().cwiseSqrt();
  const double spread = omega(n - 1) / omega(0);
  CHECK(((result.frequencies - omega).array() / omega.array()).abs().maxCoeff() <=
        16.0 * n * kEpsilon * spread * spread);
}

TEST_CASE("a rigid-body mode (K only semidefinite) is solved in the coordinate eta itself",
          "[structural_lqr]") {
  // Two unit masses joined by a unit spring: omega = 0 (rigid body) and sqrt 2. Forces on
  // each mass and consistent weights decouple, so the closed form's zero-frequency branch
  // is compared with solve_care on the (well-conditioned) nodal form.
  Problem problem;
  problem.system.mass = MatrixXd::Identity(2, 2);
  problem.system.stiffness.resize(2, 2);
  problem.system.stiffness << 1.0, -1.0, -1.0, 1.0;
  problem.system.modal_damping_ratio = 0.1;  // C = 0 on the rigid-body mode
  problem.system.input = MatrixXd::Identity(2, 2);
  problem.cost.displacement = MatrixXd::Identity(2, 2);
  problem.cost.velocity = 0.5 * MatrixXd::Identity(2, 2);
  problem.cost.control = 2.0 * MatrixXd::Identity(2, 2);
  const StructuralLqrResult result = structural_lqr(problem.system, problem.cost);
  REQUIRE(result.closed_form);
  CHECK(result.frequencies(0) == 0.0);
  CHECK(result.frequencies(1) == Approx(std::sqrt(2.0)).epsilon(16 * kEpsilon));
  // The modal damping of the elastic mode, 2 zeta omega, in nodal form: C = 0.1 sqrt 2 K.
  problem.system.damping = 0.1 * std::sqrt(2.0) * problem.system.stiffness;
  const NodalForm form = nodal_form(problem);
  const CareResult nodal = solve_care(form.A, form.B, form.Q, problem.cost.control);
  const double tolerance = agreement_tolerance(result.care, nodal, 4);
  CAPTURE(result.care.report(), nodal.report());
  CHECK(relative_difference(result.care.P, nodal.P) <= tolerance);
  CHECK(relative_difference(result.care.gain, nodal.gain) <= tolerance);
  CHECK(result.care.relative_residual <= 64 * kEpsilon);
}

TEST_CASE("point-force beam: the coupled path solves the nodal CARE to round-off",
          "[structural_lqr][beam]") {
  const Problem problem = point_force_beam(10);
  const StructuralLqrResult result = structural_lqr(problem.system, problem.cost);
  CAPTURE(result.care.report());
  REQUIRE_FALSE(result.closed_form);
  CHECK(result.care.relative_residual <= residual_tolerance(problem));
  CHECK(result.care.P == result.care.P.transpose());
  CHECK(result.care.closed_loop_poles.real().maxCoeff() < 0.0);
  CHECK(result.care.gain.rows() == 3);
  // At 10 elements the nodal form is still solvable (condition ~ 1e8): both agree to the
  // nodal solution's forward error.
  const NodalForm form = nodal_form(problem);
  const CareResult nodal = solve_care(form.A, form.B, form.Q, problem.cost.control);
  CAPTURE(nodal.report());
  const double tolerance = agreement_tolerance(result.care, nodal, 2 * problem.system.mass.rows());
  CHECK(relative_difference(result.care.gain, nodal.gain) <= tolerance);
  CHECK(relative_difference(result.care.P, nodal.P) <= tolerance);
}

TEST_CASE("structural_lqr rejects bad input naming itself and the values",
          "[structural_lqr][errors]") {
  Problem good;
  good.system.mass = MatrixXd::Identity(2, 2);
  good.system.stiffness = MatrixXd::Identity(2, 2);
  good.system.stiffness(1, 1) = 4.0;  // distinct frequencies: one input controls both
  good.system.input = MatrixXd::Ones(2, 1);
  good.cost.displacement = MatrixXd::Identity(2, 2);
  good.cost.velocity = MatrixXd::Identity(2, 2);
  good.cost.control = MatrixXd::Identity(1, 1);
  REQUIRE_NOTHROW(structural_lqr(good.system, good.cost));
  const auto rejects = [](const Problem& p, const std::string& text) {
    CHECK_THROWS_AS(structural_lqr(p.system, p.cost), std::invalid_argument);
    CHECK_THROWS_WITH(structural_lqr(p.system, p.cost),
                      Contains("structural_lqr") && Contains(text));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Problem p = good;
  p.system.mass = MatrixXd(0, 0);
  rejects(p, "M must be square and non-empty, got 0 x 0");
  p = good;
  p.system.mass = MatrixXd::Identity(2, 3);
  rejects(p, "M must be square");
  p = good;
  p.system.stiffness = MatrixXd::Identity(3, 3);
  rejects(p, "K must be 2 x 2, got 3 x 3");
  p = good;
  p.system.damping = MatrixXd::Identity(3, 3);
  rejects(p, "C must be 2 x 2, got 3 x 3");
  p = good;
  p.system.input = MatrixXd::Ones(3, 1);
  rejects(p, "L must have 2 rows and at least one column, got 3 x 1");
  p = good;
  p.system.input = MatrixXd(2, 0);
  rejects(p, "L must have 2 rows");
  p = good;
  p.cost.displacement = MatrixXd::Identity(3, 3);
  rejects(p, "Q_q must be 2 x 2, got 3 x 3");
  p = good;
  p.cost.velocity = MatrixXd::Identity(1, 1);
  rejects(p, "Q_v must be 2 x 2, got 1 x 1");
  p = good;
  p.cost.control = MatrixXd::Identity(2, 2);
  rejects(p, "R must be 1 x 1, got 2 x 2");
  // Non-finite entries.
  p = good;
  p.system.mass(0, 0) = nan;
  rejects(p, "M has non-finite entries");
  p = good;
  p.system.stiffness(1, 1) = std::numeric_limits<double>::infinity();
  rejects(p, "K has non-finite entries");
  p = good;
  p.system.damping = MatrixXd::Identity(2, 2);
  p.system.damping(0, 1) = nan;
  rejects(p, "C has non-finite entries");
  p = good;
  p.system.input(1, 0) = nan;
  rejects(p, "L has non-finite entries");
  p = good;
  p.cost.displacement(0, 0) = nan;
  rejects(p, "Q_q has non-finite entries");
  p = good;
  p.cost.velocity(0, 0) = nan;
  rejects(p, "Q_v has non-finite entries");
  p = good;
  p.cost.control(0, 0) = nan;
  rejects(p, "R has non-finite entries");
  p = good;
  p.system.modal_damping_ratio = nan;
  rejects(p, "modal_damping_ratio must be finite and >= 0, got nan");
  p = good;
  p.system.modal_damping_ratio = -0.1;
  rejects(p, "modal_damping_ratio must be finite and >= 0, got -0.1");
  p = good;
  p.system.damping = MatrixXd::Identity(2, 2);
  p.system.modal_damping_ratio = 0.02;
  rejects(p, "damping given both as C (2 x 2) and as modal_damping_ratio = 0.02");
  // Symmetry and definiteness.
  p = good;
  p.system.mass(0, 1) = 0.5;
  rejects(p, "M is not symmetric (max |M - M^T| = 0.5");
  p = good;
  p.system.mass(1, 1) = -1.0;
  rejects(p, "M is not positive definite");
  p = good;
  p.system.mass(1, 1) = 0.0;
  rejects(p, "M is not positive definite");
  p = good;
  p.system.stiffness(1, 0) = 1.0;
  rejects(p, "K is not symmetric");
  p = good;
  p.system.stiffness(1, 1) = -1.0;
  rejects(p, "K is not positive semidefinite (eigenvalue -1 of (K, M)");
  p = good;
  p.system.damping = MatrixXd::Identity(2, 2);
  p.system.damping(0, 1) = 1.0;
  rejects(p, "C is not symmetric");
  p = good;
  p.system.damping = -MatrixXd::Identity(2, 2);
  rejects(p, "C is not positive semidefinite (smallest eigenvalue -1");
  p = good;
  p.system.damping.resize(2, 2);
  p.system.damping << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3, -1: coupled in the modes
  rejects(p, "C is not positive semidefinite (smallest eigenvalue -1");
  p = good;
  p.cost.displacement(0, 1) = 1.0;
  rejects(p, "Q_q is not symmetric");
  p = good;
  p.cost.displacement(0, 0) = -2.0;
  rejects(p, "Q_q is not positive semidefinite (smallest eigenvalue -2");
  p = good;
  p.cost.velocity << 1.0, 2.0, 2.0, 1.0;
  rejects(p, "Q_v is not positive semidefinite (smallest eigenvalue -1");
  p = good;
  p.cost.velocity(1, 0) = 3.0;
  rejects(p, "Q_v is not symmetric");
  p = good;
  p.cost.control = MatrixXd::Constant(1, 1, 0.0);
  rejects(p, "R is not positive definite");
  p = good;
  p.system.input = MatrixXd::Ones(2, 2);
  p.cost.control.resize(2, 2);
  p.cost.control << 1.0, 0.0, 1.0, 1.0;
  rejects(p, "R is not symmetric");
  // Invalid CARE options reach solve_care on the coupled path.
  p = good;
  p.cost.displacement << 2.0, 1.0, 1.0, 2.0;
  StructuralLqrOptions options;
  options.care.max_iterations = 0;
  CHECK_THROWS_WITH(structural_lqr(p.system, p.cost, options), Contains("max_iterations"));
}

TEST_CASE("structural_lqr throws NumericalError without a stabilizing solution",
          "[structural_lqr][errors]") {
  Problem p;
  p.system.mass = MatrixXd::Identity(2, 2);
  p.system.stiffness.resize(2, 2);
  p.system.stiffness << 1.0, 0.0, 0.0, 4.0;
  p.system.input = MatrixXd::Zero(2, 1);
  p.system.input(0, 0) = 1.0;  // the mode at omega = 2 is not controlled ...
  p.cost.displacement = MatrixXd::Identity(2, 2);
  p.cost.velocity = MatrixXd::Identity(2, 2);
  p.cost.control = MatrixXd::Identity(1, 1);
  // ... nor damped: closed form and coupled path both report it.
  CHECK_THROWS_AS(structural_lqr(p.system, p.cost), NumericalError);
  CHECK_THROWS_WITH(structural_lqr(p.system, p.cost), Contains("mode 2 (omega = 2 rad/s)"));
  StructuralLqrOptions coupled;
  coupled.use_closed_form = false;
  CHECK_THROWS_AS(structural_lqr(p.system, p.cost, coupled), NumericalError);
  // Damping makes it stable, hence solvable.
  p.system.modal_damping_ratio = 0.1;
  CHECK_NOTHROW(structural_lqr(p.system, p.cost));
  // A rigid-body mode without displacement weight cannot be brought to rest.
  Problem rigid;
  rigid.system.mass = MatrixXd::Identity(1, 1);
  rigid.system.stiffness = MatrixXd::Zero(1, 1);
  rigid.system.input = MatrixXd::Identity(1, 1);
  rigid.cost.displacement = MatrixXd::Zero(1, 1);
  rigid.cost.velocity = MatrixXd::Identity(1, 1);
  rigid.cost.control = MatrixXd::Identity(1, 1);
  CHECK_THROWS_WITH(structural_lqr(rigid.system, rigid.cost),
                    Contains("mode 1 has zero frequency"));
}

TEST_CASE("a stiffness factor gives the low frequencies to eps omega_max / omega", "[control]") {
  // 160 elements: omega_max / omega_1 ~ 2e5. The eigensolver on L^-1 K L^-T leaves omega_1^2
  // a relative error ~ eps (omega_max / omega_1)^2 ~ 1e-5; the SVD of B L^-T
  // eps omega_max / omega_1 ~ 1e-11. The reference is fem::compute_modal_model, which factors
  // K (its low frequencies are relatively accurate).
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = 160;
  const beamlqr::fem::BeamModel model(parameters);
  Problem problem = consistent_beam(160);
  const StructuralLqrResult plain = structural_lqr(problem.system, problem.cost);
  problem.system.stiffness_factor = MatrixXd(beamlqr::fem::stiffness_factor(model));
  const StructuralLqrResult factored = structural_lqr(problem.system, problem.cost);
  const VectorXd reference = beamlqr::fem::compute_modal_model(model).frequencies;
  const double ratio = factored.frequencies.maxCoeff() / factored.frequencies(0);
  const auto n = static_cast<double>(model.free_dofs());
  for (Eigen::Index i = 0; i < 5; ++i) {
    CAPTURE(i);
    const double error = std::abs(factored.frequencies(i) / reference(i) - 1);
    // Backward error of the SVD, a few n eps sigma_max, relative to omega_i.
    CHECK(error <= n * kEpsilon * ratio);
  }
  // Same closed form, same poles and residual quality; the gains agree to the plain path's
  // own low-mode error.
  CHECK(factored.closed_form);
  CHECK(factored.care.relative_residual <= 16 * n * kEpsilon);
  const double gain_difference = (factored.displacement_gain - plain.displacement_gain).norm() /
                                 plain.displacement_gain.norm();
  CHECK(gain_difference <= kEpsilon * ratio * ratio);

  // A factor that does not factor K, or of the wrong size, is refused.
  problem.system.stiffness_factor *= 1.001;
  CHECK_THROWS_WITH(structural_lqr(problem.system, problem.cost), Contains("does not factor K"));
  problem.system.stiffness_factor = MatrixXd::Ones(3, 2);
  CHECK_THROWS_WITH(structural_lqr(problem.system, problem.cost),
                    Contains("stiffness factor B must have"));
}

TEST_CASE("a factorization solves every cost as structural_lqr does, bit for bit", "[control]") {
  // The modal basis is computed once; each solve must return exactly what the one-shot call
  // returns, on the closed form (consistent costs) and on the coupled path (point forces).
  for (const Problem& problem : {consistent_beam(12), point_force_beam(12)}) {
    const beamlqr::control::StructuralLqrFactorization factorization(problem.system);
    for (const double c : {1e-6, 0.01, 10.0}) {
      StructuralCost cost = problem.cost;
      cost.control = (c / problem.cost.control(0, 0)) * problem.cost.control;
      const StructuralLqrResult once = structural_lqr(problem.system, cost);
      const StructuralLqrResult reused = factorization.solve(cost);
      CHECK(reused.closed_form == once.closed_form);
      CHECK(reused.care.P == once.care.P);
      CHECK(reused.care.gain == once.care.gain);
      CHECK(reused.frequencies == once.frequencies);
      CHECK(reused.care.relative_residual == once.care.relative_residual);
      CHECK(factorization.frequencies() == once.frequencies);
    }
  }
  // The system is checked when the factorization is made, the cost when it is used.
  Problem bad = consistent_beam(4);
  bad.system.mass(0, 1) += 1.0;
  CHECK_THROWS_AS(beamlqr::control::StructuralLqrFactorization(bad.system), std::invalid_argument);
  const beamlqr::control::StructuralLqrFactorization good(consistent_beam(4).system);
  StructuralCost wrong = consistent_beam(4).cost;
  wrong.control = -wrong.control;
  CHECK_THROWS_AS(good.solve(wrong), std::invalid_argument);
}

TEST_CASE("structural_lqr: weights scaled by 2^k give P scaled by 2^k or a named refusal",
          "[structural_lqr][scaling]") {
  // (Q_q, Q_v, R) 2^k leave the gain unchanged and scale P by 2^k, exactly: on both paths
  // (the closed form and the coupled modal CARE), over the exponent range of the weights.
  for (const bool closed_form : {true, false}) {
    const Problem problem = consistent_beam(8);
    StructuralLqrOptions options;
    options.use_closed_form = closed_form;
    const StructuralLqrResult base = structural_lqr(problem.system, problem.cost, options);
    REQUIRE(base.care.info == beamlqr::ComputationInfo::Success);
    for (int k = -1000; k <= 1000; k += 40) {
      const double scale = std::ldexp(1.0, k);
      StructuralCost cost = problem.cost;
      cost.displacement *= scale;
      cost.velocity *= scale;
      cost.control *= scale;
      CAPTURE(closed_form, k);
      try {
        const StructuralLqrResult result = structural_lqr(problem.system, cost, options);
        CAPTURE(result.care.report(), result.care.info_detail);
        REQUIRE(result.care.info == beamlqr::ComputationInfo::Success);
        // The relative agreement of two round-off solutions of one equation.
        const double tolerance = 64.0 * (base.care.forward_error_estimate + 1e-14);
        CHECK(relative_difference(result.care.P / scale, base.care.P) <= tolerance);
        CHECK(relative_difference(result.care.gain, base.care.gain) <= tolerance);
      } catch (const NumericalError& error) {
        CAPTURE(error.what());
        CHECK_THAT(error.what(), Contains("double range") || Contains("working precision") ||
                                     Contains("too far apart"));
      }
    }
  }
}
