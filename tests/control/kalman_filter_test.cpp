// kalman_filter: scalar and 2 x 2 closed forms, the cross-intensity against its equivalent
// form without it, the dual regulator bit for bit, the residual of the filter equation itself,
// and every error path.
#include "beamlqr/control/kalman_filter.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <string>

#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/fem/modal_state_space.hpp"
#include "beamlqr/fem/sensors.hpp"
#include "quad_care_reference.hpp"

namespace {

using beamlqr::ComputationInfo;
using beamlqr::control::CareMethod;
using beamlqr::control::CareOptions;
using beamlqr::control::CareResult;
using beamlqr::control::kalman_filter;
using beamlqr::control::KalmanResult;
using beamlqr::control::solve_care;
using Eigen::MatrixXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Well-conditioned closed forms (condition ~ 1): a few dozen roundings in the
// factorizations, the refinement and the closed form itself (as the regulator's tests).
constexpr double kClosedFormTolerance = 64 * kEpsilon;

MatrixXd scalar(double value) { return MatrixXd::Constant(1, 1, value); }

CareOptions with_method(CareMethod method) {
  CareOptions options;
  options.method = method;
  return options;
}

bool bitwise_equal(const MatrixXd& a, const MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// ||A P + P A^T - (P C^T + G N) V^-1 (C P + N^T G^T) + G W G^T||_F over the sum of the terms'
// norms: the filter equation evaluated as written, independently of the dual's residual.
double filter_residual(const MatrixXd& A, const MatrixXd& G, const MatrixXd& C, const MatrixXd& W,
                       const MatrixXd& V, const MatrixXd& N, const MatrixXd& P) {
  const MatrixXd AP = A * P;
  const MatrixXd cross = P * C.transpose() + G * N;
  const MatrixXd correction = cross * V.llt().solve(cross.transpose());
  const MatrixXd noise = G * W * G.transpose();
  const MatrixXd residual = AP + AP.transpose() - correction + noise;
  return residual.norm() / (2 * AP.norm() + correction.norm() + noise.norm());
}

// The paper's beam (Table 1) with `elements` elements, all modes: force noise at the paper's
// three actuator positions L/3, L/2, 2L/3 and a displacement and a velocity sensor at each.
struct BeamFilterProblem {
  MatrixXd A, G, C, W, V;
};

BeamFilterProblem beam_filter_problem(int elements) {
  namespace fem = beamlqr::fem;
  fem::BeamParameters parameters;
  parameters.elements = elements;
  const fem::BeamModel model(parameters);
  const fem::ModalModel modal = fem::compute_modal_model(model);
  const double L = parameters.length;
  const std::vector<double> positions = {L / 3, L / 2, 2 * L / 3};
  BeamFilterProblem problem;
  problem.A = fem::modal_state_space(modal, fem::point_force_matrix(model, positions)).A;
  // Force noise of 1e-6 N^2 s at each point (a millinewton rms over a 1 Hz band), sensor
  // noise of 1e-12 m^2 s (a micrometre) and 1e-8 (m/s)^2 s (10 um/s). Only W / V matters to
  // L; a ratio 10^6 higher (an estimator 30 times faster) makes the 50-element filter's
  // condition ~ 1e16, beyond what double precision resolves (forward error ~ 0.4).
  const fem::ProcessNoise noise =
      fem::point_disturbances(model, modal, positions, {1e-6, 1e-6, 1e-6});
  problem.G = noise.G;
  problem.W = noise.W;
  fem::SensorLayout layout;
  for (const double x : positions) {
    layout.points.push_back({fem::SensorQuantity::Displacement, x, 1e-12});
    layout.points.push_back({fem::SensorQuantity::Velocity, x, 1e-8});
  }
  const fem::SensorOutput output = fem::sensor_output(model, modal, layout);
  problem.C = output.C;
  problem.V = output.V;
  return problem;
}

}  // namespace

TEST_CASE("scalar filter matches the closed form", "[kalman]") {
  // 2 a p - (c p)^2 / v + g^2 w = 0, i.e. gamma p^2 - 2 a p - q = 0 with gamma = c^2 / v,
  // q = g^2 w: p = q / (sqrt(a^2 + gamma q) - a) for a < 0 and (a + sqrt(a^2 + gamma q)) /
  // gamma for a >= 0 (the forms without cancellation); L = c p / v; the estimator pole
  // a - L c = a - gamma p = -sqrt(a^2 + gamma q).
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  const double a = GENERATE(-3.0, -1e-3, 0.0, 0.5, 40.0);
  const double g = 1.5, c = 2.0, w = 3.0, v = 0.7;
  const double gamma = c * c / v, q = g * g * w;
  const double root = std::sqrt(a * a + gamma * q);
  const double p = a < 0.0 ? q / (root - a) : (a + root) / gamma;
  const KalmanResult result =
      kalman_filter(scalar(a), scalar(g), scalar(c), scalar(w), scalar(v), with_method(method));
  CAPTURE(a, to_string(method), result.report());
  CHECK(result.dual.info == ComputationInfo::Success);
  CHECK(std::abs(result.P(0, 0) - p) <= kClosedFormTolerance * p);
  CHECK(std::abs(result.L(0, 0) - c * p / v) <= kClosedFormTolerance * c * p / v);
  CHECK(std::abs(result.E(0) - std::complex<double>(-root, 0.0)) <= kClosedFormTolerance * root);
  CHECK(result.dual.relative_residual <= kClosedFormTolerance);
  CHECK(result.dual.stability_margin > 0.0);
}

TEST_CASE("scalar filter with cross-intensity matches the closed form", "[kalman]") {
  // (c p + g n)^2 / v expands to gamma p^2 + 2 (c g n / v) p + g^2 n^2 / v: the equation of
  // a~ = a - c g n / v, q~ = g^2 (w - n^2 / v) without cross term; L = (c p + g n) / v.
  const double a = GENERATE(-2.0, 0.0, 3.0);
  const double n = GENERATE(-0.8, 0.4);
  const double g = 1.5, c = 2.0, w = 3.0, v = 0.7;
  const double gamma = c * c / v;
  const double a_eq = a - c * g * n / v, q_eq = g * g * (w - n * n / v);
  const double root = std::sqrt(a_eq * a_eq + gamma * q_eq);
  const double p = a_eq < 0.0 ? q_eq / (root - a_eq) : (a_eq + root) / gamma;
  const double gain = (c * p + g * n) / v;
  const KalmanResult result =
      kalman_filter(scalar(a), scalar(g), scalar(c), scalar(w), scalar(v), scalar(n), {});
  CAPTURE(a, n, result.report());
  CHECK(result.dual.info == ComputationInfo::Success);
  CHECK(std::abs(result.P(0, 0) - p) <= kClosedFormTolerance * p);
  CHECK(std::abs(result.L(0, 0) - gain) <= kClosedFormTolerance * std::abs(gain));
  // a - L c = a~ - gamma p = -root.
  CHECK(std::abs(result.E(0).real() + root) <= kClosedFormTolerance * root);
}

TEST_CASE("double integrator with force noise and a position sensor: the closed form", "[kalman]") {
  // x = (position, velocity), A = [0 1; 0 0], G = [0; 1], C = [1 0]. The entries (2,2), (1,1),
  // (1,2) of the filter equation give p12 = sqrt(w v), p11 = sqrt(2 v p12), p22 = p11 p12 / v;
  // L = [p11; p12] / v = [sqrt2 r; r^2], r = (w / v)^(1/4); s^2 + sqrt2 r s + r^2 = 0, so
  // the estimator poles are r (-1 +- i) / sqrt2.
  const CareMethod method =
      GENERATE(CareMethod::Schur, CareMethod::SignFunction, CareMethod::Doubling);
  const double w = GENERATE(1.0, 1e-6, 1e6);
  const double v = 0.25;
  MatrixXd A(2, 2), G(2, 1), C(1, 2);
  A << 0, 1, 0, 0;
  G << 0, 1;
  C << 1, 0;
  const KalmanResult result = kalman_filter(A, G, C, scalar(w), scalar(v), with_method(method));
  const double p12 = std::sqrt(w * v), p11 = std::sqrt(2 * v * p12), p22 = p11 * p12 / v;
  MatrixXd P(2, 2), L(2, 1);
  P << p11, p12, p12, p22;
  L << p11 / v, p12 / v;
  CAPTURE(w, to_string(method), result.report());
  CHECK(result.dual.info == ComputationInfo::Success);
  // Balanced entrywise (the entries span w^(1/4) to w^(3/4)): each within the closed-form
  // tolerance of itself.
  for (Eigen::Index i = 0; i < 2; ++i) {
    for (Eigen::Index j = 0; j < 2; ++j) {
      CHECK(std::abs(result.P(i, j) - P(i, j)) <= kClosedFormTolerance * P(i, j));
    }
    CHECK(std::abs(result.L(i, 0) - L(i, 0)) <= kClosedFormTolerance * L(i, 0));
  }
  const double r = std::pow(w / v, 0.25);
  const std::complex<double> pole(-r / std::sqrt(2.0), r / std::sqrt(2.0));
  // A - L C = [-l1 1; -l2 0] is far from normal when r >> 1: its eigenvalues move by up to
  // kappa(X) ||dAc|| for a perturbation dAc (Bauer & Fike 1960), X its eigenvector matrix,
  // and L carries the closed-form tolerance relative to itself.
  const MatrixXd Ac = A - L * C;
  const Eigen::EigenSolver<MatrixXd> eigen(Ac);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(eigen.eigenvectors());
  const double kappa = svd.singularValues()(0) / svd.singularValues()(1);
  const double pole_tolerance = kClosedFormTolerance * kappa * Ac.norm();
  for (Eigen::Index k = 0; k < 2; ++k) {
    const std::complex<double> exact = result.E(k).imag() > 0 ? pole : std::conj(pole);
    CAPTURE(std::abs(result.E(k) - exact), pole_tolerance);
    CHECK(std::abs(result.E(k) - exact) <= pole_tolerance);
  }
}

TEST_CASE("cross-intensity equals its equivalent form without it", "[kalman]") {
  // With N, the filter equation is that of A - G N V^-1 C and G (W - N V^-1 N^T) G^T without
  // it; the gains differ by G N V^-1. A damped oscillator pair, two noises, two sensors.
  MatrixXd A(4, 4), G(4, 2), C(2, 4), W(2, 2), V(2, 2), N(2, 2);
  A << 0, 0, 1, 0, 0, 0, 0, 1, -4, 1, -0.2, 0, 1, -9, 0, -0.3;
  G << 0, 0, 0, 0, 1, 0.3, 0, 1;
  C << 1, 0, 0, 0, 0.5, 1, 0, 0.1;
  W << 2, 0.3, 0.3, 1;
  V << 0.5, 0.1, 0.1, 0.8;
  N << 0.2, -0.1, 0.05, 0.3;
  const MatrixXd V_inverse = V.inverse();
  const MatrixXd A_eq = A - G * N * V_inverse * C;
  MatrixXd W_eq = W - N * V_inverse * N.transpose();
  W_eq = (W_eq + W_eq.transpose().eval()) / 2;
  const KalmanResult with_cross = kalman_filter(A, G, C, W, V, N, {});
  const KalmanResult equivalent = kalman_filter(A_eq, G, C, W_eq, V);
  CAPTURE(with_cross.report(), equivalent.report());
  REQUIRE(with_cross.dual.info == ComputationInfo::Success);
  REQUIRE(equivalent.dual.info == ComputationInfo::Success);
  // Two solves of one equation, each within its forward-error estimate of the exact P, and
  // the two data sets differ by a few roundings (condition estimate times eps).
  const double tolerance = with_cross.dual.forward_error_estimate +
                           equivalent.dual.forward_error_estimate +
                           16 * kEpsilon * with_cross.dual.condition_estimate;
  CHECK((with_cross.P - equivalent.P).norm() <= tolerance * equivalent.P.norm());
  const MatrixXd gain_eq = equivalent.L + G * N * V_inverse;
  CHECK((with_cross.L - gain_eq).norm() <= tolerance * gain_eq.norm() * 4);
  CHECK(filter_residual(A, G, C, W, V, N, with_cross.P) <= kClosedFormTolerance);
  CHECK(with_cross.E.real().maxCoeff() < 0.0);
}

TEST_CASE("the filter is the dual regulator, bit for bit", "[kalman]") {
  // CAREX 1.1 and 1.2 (Abels & Benner 1999, from Arnold & Laub 1984 and Laub 1979) and the
  // 10-element beam's regulator with the three point forces and Q = C^T C of its six sensors:
  // the filter of (A^T, I, B^T, Q, R) is solve_care on (A, B, Q, R), the same computation
  // (with G = I, G Q G^T = Q exactly), so P, L^T and the poles agree in every bit.
  const int example = GENERATE(1, 2, 3);
  const bool cross = GENERATE(false, true);
  MatrixXd A, B, Q, R;
  if (example == 1) {
    A = MatrixXd(2, 2);
    A << 0, 1, 0, 0;
    B = MatrixXd(2, 1);
    B << 0, 1;
    Q = MatrixXd(2, 2);
    Q << 1, 0, 0, 2;
    R = scalar(1);
  } else if (example == 2) {
    A = MatrixXd(2, 2);
    A << 4, 3, -4.5, -3.5;
    B = MatrixXd(2, 1);
    B << 1, -1;
    Q = MatrixXd(2, 2);
    Q << 9, 6, 6, 4;
    R = scalar(1);
  } else {
    const BeamFilterProblem beam = beam_filter_problem(10);
    A = beam.A;
    B = beam.G;
    Q = beam.C.transpose() * beam.C;
    Q = (Q + Q.transpose().eval()) / 2;
    R = MatrixXd::Identity(B.cols(), B.cols());
  }
  const Eigen::Index n = A.rows(), m = B.cols();
  // A small cross term that keeps [Q, N; N^T, R] definite on CAREX: 1e-3 of the geometric
  // scale; on the beam, whose Q is singular, it need not be (solve_care allows indefinite).
  const MatrixXd N = MatrixXd::Constant(n, m, 1e-3 * std::sqrt(Q.norm() * R.norm()));
  const MatrixXd At = A.transpose(), Bt = B.transpose(), I = MatrixXd::Identity(n, n);
  const CareResult regulator = cross ? solve_care(A, B, Q, R, N, {}) : solve_care(A, B, Q, R);
  const KalmanResult filter =
      cross ? kalman_filter(At, I, Bt, Q, R, N, {}) : kalman_filter(At, I, Bt, Q, R);
  CAPTURE(example, cross, regulator.report(), filter.report());
  CHECK(regulator.info == ComputationInfo::Success);
  CHECK(bitwise_equal(filter.P, regulator.P));
  CHECK(bitwise_equal(filter.L, regulator.gain.transpose()));
  CHECK(filter.E == regulator.closed_loop_poles);
  CHECK(filter.dual.relative_residual == regulator.relative_residual);
  CHECK(filter.dual.forward_error_estimate == regulator.forward_error_estimate);
  CHECK(filter.dual.stability_margin == regulator.stability_margin);
}

TEST_CASE("filter invariants: residual, symmetry, stable estimator", "[kalman]") {
  // The 10-element beam's filter: the filter equation itself, evaluated as written, meets the
  // refinement's round-off floor up to the evaluation's own rounding (below).
  const BeamFilterProblem problem = beam_filter_problem(10);
  const KalmanResult result = kalman_filter(problem.A, problem.G, problem.C, problem.W, problem.V);
  CAPTURE(result.report());
  REQUIRE(result.dual.info == ComputationInfo::Success);
  const MatrixXd N = MatrixXd::Zero(problem.G.cols(), problem.C.rows());
  // n eps: one rounding per term of each of the n-term inner products of A P and P C^T.
  const double residual_tolerance = static_cast<double>(problem.A.rows()) * kEpsilon;
  const double residual =
      filter_residual(problem.A, problem.G, problem.C, problem.W, problem.V, N, result.P);
  CAPTURE(residual);
  CHECK(residual <= residual_tolerance);
  CHECK(result.P == result.P.transpose());
  const Eigen::VectorXcd poles = (problem.A - result.L * problem.C).eigenvalues();
  CHECK(poles.real().maxCoeff() < 0.0);
  CHECK(result.E.real().maxCoeff() < 0.0);
  CHECK(result.dual.stability_margin > 0.0);
  CHECK(result.L.rows() == problem.A.rows());
  CHECK(result.L.cols() == problem.C.rows());
}

TEST_CASE("kalman_filter rejects bad input in the filter's own names", "[kalman]") {
  MatrixXd A(2, 2), G(2, 1), C(1, 2);
  A << 0, 1, -1, -0.1;
  G << 0, 1;
  C << 1, 0;
  const MatrixXd W = scalar(1), V = scalar(0.5), N = scalar(0.1);
  const auto message = [&](auto&& call) {
    try {
      call();
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no exception");
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(message([&] { (void)kalman_filter(MatrixXd(2, 3), G, C, W, V); }),
             Contains("kalman_filter: A must be square"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, MatrixXd(3, 1), C, W, V); }),
             Contains("kalman_filter: G must have 2 rows"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, MatrixXd(1, 3), W, V); }),
             Contains("kalman_filter: C must have 2 columns"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, MatrixXd::Identity(2, 2), V); }),
             Contains("kalman_filter: W must be 1 x 1"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, MatrixXd::Identity(2, 2)); }),
             Contains("kalman_filter: V must be 1 x 1"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, V, MatrixXd(2, 1), {}); }),
             Contains("kalman_filter: N must be 1 x 1"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MatrixXd bad_A = A;
  bad_A(0, 1) = nan;
  CHECK_THAT(message([&] { (void)kalman_filter(bad_A, G, C, W, V); }),
             Contains("kalman_filter: A has non-finite entries"));
  MatrixXd bad_G = G;
  bad_G(1, 0) = std::numeric_limits<double>::infinity();
  CHECK_THAT(message([&] { (void)kalman_filter(A, bad_G, C, W, V); }),
             Contains("kalman_filter: G has non-finite entries"));
  MatrixXd bad_C = C;
  bad_C(0, 0) = nan;
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, bad_C, W, V); }),
             Contains("kalman_filter: C has non-finite entries"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, scalar(nan), V); }),
             Contains("kalman_filter: W has non-finite entries"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, scalar(nan)); }),
             Contains("kalman_filter: V has non-finite entries"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, V, scalar(nan), {}); }),
             Contains("kalman_filter: N has non-finite entries"));
  MatrixXd W2(2, 2), G2(2, 2);
  W2 << 1, 0.5, 0, 1;
  G2 << 1, 0, 0, 1;
  CHECK_THAT(message([&] { (void)kalman_filter(A, G2, C, W2, V); }),
             Contains("kalman_filter: W is not symmetric"));
  MatrixXd C2(2, 2), V2(2, 2);
  C2 << 1, 0, 0, 1;
  V2 << 1, 0.5, 0, 1;
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C2, W, V2); }),
             Contains("kalman_filter: V is not symmetric"));
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, scalar(0.0)); }),
             Contains("kalman_filter: V (the sensor noise intensity) is not positive definite"));
  MatrixXd singular_V(2, 2);
  singular_V << 1, 1, 1, 1;
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C2, W, singular_V); }),
             Contains("kalman_filter: V (the sensor noise intensity) is not positive definite"));
  CareOptions options;
  options.max_iterations = 0;
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, V, options); }),
             Contains("kalman_filter: options.max_iterations"));
  options = CareOptions{};
  options.max_forward_error = 0.0;
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, V, options); }),
             Contains("kalman_filter: options.max_forward_error"));
  options = CareOptions{};
  options.method = static_cast<CareMethod>(17);
  CHECK_THAT(message([&] { (void)kalman_filter(A, G, C, W, V, options); }),
             Contains("kalman_filter: options.method"));
}

TEST_CASE("an undetectable pair has no stabilizing filter", "[kalman]") {
  // x1' = x1 (unstable), unseen by C = [0 1]: A - L C keeps the eigenvalue 1 for every L.
  MatrixXd A(2, 2), G = MatrixXd::Identity(2, 2), C(1, 2);
  A << 1, 0, 0, -1;
  C << 0, 1;
  CHECK_THROWS_AS(kalman_filter(A, G, C, MatrixXd::Identity(2, 2), scalar(1)),
                  beamlqr::NumericalError);
}

TEST_CASE("the 50-element beam with three point sensors and force noise", "[kalman][beam]") {
  const BeamFilterProblem problem = beam_filter_problem(50);
  const KalmanResult result = kalman_filter(problem.A, problem.G, problem.C, problem.W, problem.V);
  CAPTURE(result.report());
  REQUIRE(result.dual.info == ComputationInfo::Success);
  // The refinement target, 4 eps: the floor of the residual's own evaluation (CareOptions).
  CHECK(result.dual.relative_residual <= CareOptions{}.refinement_target);
  CHECK(result.dual.stability_margin > 0.0);
  CHECK(result.E.real().maxCoeff() < 0.0);
  CHECK(result.P == result.P.transpose());
  CHECK(result.L.rows() == problem.A.rows());
  CHECK(result.L.cols() == 6);
  CHECK(result.dual.estimate_status == beamlqr::control::CareEstimateStatus::Estimated);
  CHECK(result.dual.forward_error_estimate <= CareOptions{}.max_forward_error);
  // The filter equation evaluated as written: n eps, one rounding per term of the n-term
  // inner products of A P and P C^T.
  const MatrixXd N = MatrixXd::Zero(problem.G.cols(), problem.C.rows());
  CHECK(filter_residual(problem.A, problem.G, problem.C, problem.W, problem.V, N, result.P) <=
        static_cast<double>(problem.A.rows()) * kEpsilon);
}

TEST_CASE("the filter's forward-error estimate covers its error against binary128",
          "[kalman][beam][reference]") {
  // Provenance of the reference: computed here, the dual regulator (A^T, C^T, G W G^T, V)
  // solved in IEEE binary128 (quad_care_reference) to a residual of 1e-28, so its own error
  // is ~ condition * 1e-28 and rounding it to double adds eps / 2: far below the estimate.
  const int elements = GENERATE(5, 10);
  const BeamFilterProblem problem = beam_filter_problem(elements);
  const KalmanResult result = kalman_filter(problem.A, problem.G, problem.C, problem.W, problem.V);
  REQUIRE(result.dual.info == ComputationInfo::Success);
  MatrixXd Q = problem.G * problem.W * problem.G.transpose();
  Q = (Q + Q.transpose().eval()) / 2;
  const auto reference = beamlqr::testing::quad_care_reference(problem.A.transpose(),
                                                               problem.C.transpose(), Q, problem.V);
  REQUIRE(reference);
  const double error = (result.P - reference->X).norm() / reference->X.norm();
  CAPTURE(elements, result.report(), error, result.dual.forward_error_estimate);
  CHECK(error <= result.dual.forward_error_estimate);
}
