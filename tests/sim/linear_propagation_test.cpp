// Exact propagation against closed forms: damped oscillators (stiff and lightly damped, as
// the beam's modes: omega up to 1e5 rad/s, zeta = 5e-5), the same modes seen through an
// orthogonal change of coordinates, and a defective double integrator.
#include "beamlqr/sim/linear_propagation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "beamlqr/core/error.hpp"
#include "beamlqr/sim/response_metrics.hpp"
#include "sim/oscillators.hpp"

namespace {
using beamlqr::sim::propagate_linear;
using beamlqr::sim::PropagationMethod;
using beamlqr::sim::PropagationOptions;
using beamlqr::sim::Trajectory;
using beamlqr::sim::testing::modal_response;
using beamlqr::sim::testing::modal_system;
using beamlqr::sim::testing::Oscillator;

constexpr double kEps = std::numeric_limits<double>::epsilon();

const std::vector<Oscillator> kStiffModes = {
    {1.0, 5e-5}, {37.0, 5e-5}, {1.3e3, 5e-5}, {1e5, 5e-5}, {2.0, 0.3}};

Trajectory propagate(const Eigen::MatrixXd& A, const Eigen::VectorXd& x0,
                     const Eigen::VectorXd& times, PropagationMethod method) {
  PropagationOptions options;
  options.method = method;
  return propagate_linear(A, x0, times, options);
}

// Largest error of mode i over the record, in units of its amplitude sqrt(q0^2 + (v0/w)^2)
// (the velocity error divided by omega), so every mode is measured on the same scale.
double worst_modal_error(const std::vector<Oscillator>& modes, const Eigen::VectorXd& x0,
                         const Trajectory& result, const Eigen::MatrixXd& to_modal) {
  const Eigen::Index n = static_cast<Eigen::Index>(modes.size());
  const Eigen::VectorXd modal_x0 = to_modal * x0;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < result.times.size(); ++k) {
    const Eigen::VectorXd expected = modal_response(modes, modal_x0, result.times(k));
    const Eigen::VectorXd actual = to_modal * result.states.col(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double w = modes[static_cast<std::size_t>(i)].omega;
      const double amplitude = std::hypot(modal_x0(i), modal_x0(n + i) / w);
      worst = std::max(worst, std::abs(actual(i) - expected(i)) / amplitude);
      worst = std::max(worst, std::abs(actual(n + i) - expected(n + i)) / (w * amplitude));
    }
  }
  return worst;
}

// Orthogonal coupling of all states: a product of Givens rotations (exact inverse: transpose).
Eigen::MatrixXd coupling(Eigen::Index size) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(size, size);
  for (Eigen::Index i = 0; i + 1 < size; ++i) {
    const double angle = 0.3 + 0.1 * static_cast<double>(i);
    Eigen::MatrixXd G = Eigen::MatrixXd::Identity(size, size);
    G(i, i) = std::cos(angle);
    G(i + 1, i + 1) = std::cos(angle);
    G(i, i + 1) = -std::sin(angle);
    G(i + 1, i) = std::sin(angle);
    T = G * T;
  }
  return T;
}
}  // namespace

TEST_CASE("a single damped oscillator matches its closed form by both methods", "[sim]") {
  const std::vector<Oscillator> mode = {{2.0, 0.05}};
  const Eigen::MatrixXd A = modal_system(mode);
  const Eigen::Vector2d x0(0.3, -1.1);
  const double horizon = 20.0;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(401, 0.0, horizon);
  // The phase omega t carries eps * omega * t from the rounding of t and omega, in the
  // closed form and in e^{lambda t} alike; the rest is O(10) roundings of O(1) terms
  // (cond(V) of the balanced matrix <= 2). Factor 32 for both.
  const double tolerance = 32 * kEps * (1 + 2.0 * horizon);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(2, 2);
  const Trajectory eigen = propagate(A, x0, times, PropagationMethod::Eigendecomposition);
  CHECK(eigen.info == beamlqr::ComputationInfo::Success);
  CHECK(eigen.method == "eigendecomposition");
  CHECK(worst_modal_error(mode, x0, eigen, identity) <= tolerance);
  // k steps of e^{A h}, each accurate to eps (1 + omega h) (the condition of the exponential,
  // Higham 2008, sec. 10.2): k eps + eps omega t, the second part already in `tolerance`.
  const Trajectory exponential = propagate(A, x0, times, PropagationMethod::MatrixExponential);
  CHECK(exponential.method == "matrix-exponential");
  CHECK(exponential.steps == 1);  // a uniform grid needs one exponential
  CHECK(worst_modal_error(mode, x0, exponential, identity) <= tolerance + 32 * kEps * 400);
  CHECK(exponential.states.col(0) == Eigen::VectorXd(x0));
}

TEST_CASE("stiff lightly damped modes (1 to 1e5 rad/s, zeta 5e-5) propagate exactly", "[sim]") {
  const Eigen::MatrixXd A = modal_system(kStiffModes);
  const Eigen::Index n = static_cast<Eigen::Index>(kStiffModes.size());
  Eigen::VectorXd x0(2 * n);
  x0 << 1e-5, -2e-5, 3e-5, 1e-5, 2e-5, 0.0, 1e-3, -0.5, 0.7, 1e-4;
  const double horizon = 2.0;  // 3e4 periods of the stiffest mode
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(201, 0.0, horizon);
  const double omega_max = 1e5;
  const double tolerance = 32 * kEps * (1 + omega_max * horizon);  // as for one oscillator
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(2 * n, 2 * n);

  const Trajectory automatic = propagate(A, x0, times, PropagationMethod::Automatic);
  CHECK(automatic.method == "eigendecomposition");
  // Balancing by powers of two leaves each pair's row ratio within a factor 2 of omega, so
  // the unit eigenvectors [1, +-i s]/|.| with 1/2 <= s <= 2 have cond <= 2 (1 + O(zeta)).
  CHECK(automatic.eigenvector_condition <= 2.0 * (1.0 + 0.3));
  CHECK(worst_modal_error(kStiffModes, x0, automatic, identity) <= tolerance);

  const Trajectory exponential = propagate(A, x0, times, PropagationMethod::MatrixExponential);
  CHECK(worst_modal_error(kStiffModes, x0, exponential, identity) <= tolerance + 32 * kEps * 200);
}

TEST_CASE("coupled coordinates: modes seen through an orthogonal change of basis", "[sim]") {
  // Every state mixes every mode. Forming A = T D T^T rounds it by ~2n eps ||A|| (2n-term
  // sums), which moves each eigenvalue by up to cond(V) times that (Bauer-Fike), so the
  // frequencies here span one decade only: with 1e5 rad/s mixed in, eps ||A|| = 2e-6 would
  // be a real change of the 1 rad/s mode, not an error of the propagator.
  const std::vector<Oscillator> modes = {{1.0, 0.01}, {3.0, 0.1}, {10.0, 5e-5}};
  const Eigen::Index n = static_cast<Eigen::Index>(modes.size());
  const Eigen::MatrixXd T = coupling(2 * n);
  const Eigen::MatrixXd A = T * modal_system(modes) * T.transpose();
  Eigen::VectorXd modal_x0(2 * n);
  modal_x0 << 1.0, -2.0, 0.5, 0.0, 3.0, -4.0;
  const Eigen::VectorXd x0 = T * modal_x0;
  const double horizon = 5.0;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(51, 0.0, horizon);
  const Trajectory automatic = propagate(A, x0, times, PropagationMethod::Automatic);
  CHECK(automatic.method == "eigendecomposition");
  REQUIRE(automatic.eigenvector_condition < 1e3);
  // Phase error cond * 2n eps ||A|| t plus O(cond eps) amplitude error; factor 32 as above.
  const double norm = A.norm();
  const double tolerance = 32 * kEps * automatic.eigenvector_condition * 2 *
                           static_cast<double>(n) * (1 + norm * horizon);
  CHECK(worst_modal_error(modes, x0, automatic, T.transpose()) <= tolerance);
  const Trajectory exponential = propagate(A, x0, times, PropagationMethod::MatrixExponential);
  CHECK(worst_modal_error(modes, x0, exponential, T.transpose()) <= tolerance + 32 * kEps * 50);
}

TEST_CASE("a defective double integrator falls back to the matrix exponential", "[sim]") {
  const Eigen::Matrix2d A = (Eigen::Matrix2d() << 0.0, 1.0, 0.0, 0.0).finished();
  const Eigen::Vector2d x0(0.5, -0.25);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(11, 0.0, 10.0);
  const Trajectory result = propagate(A, x0, times, PropagationMethod::Automatic);
  CHECK(result.method == "matrix-exponential");
  CHECK(result.eigenvector_condition > PropagationOptions{}.max_eigenvector_condition);
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    // e^{A t} = [[1, t], [0, 1]]: Pade is exact for this nilpotent A up to rounding.
    CHECK(std::abs(result.states(0, k) - (0.5 - 0.25 * times(k))) <= 8 * kEps * (1 + times(k)));
    CHECK(result.states(1, k) == -0.25);
  }
  CHECK_THROWS_AS(propagate(A, x0, times, PropagationMethod::Eigendecomposition),
                  beamlqr::NumericalError);
}

TEST_CASE("non-uniform output times: one exponential per distinct step", "[sim]") {
  const std::vector<Oscillator> mode = {{3.0, 0.02}};
  const Eigen::MatrixXd A = modal_system(mode);
  const Eigen::Vector2d x0(1.0, 0.5);
  Eigen::VectorXd times(6);
  times << 1.0, 1.5, 2.0, 2.25, 4.0, 4.25;  // steps 0.5, 0.5, 0.25, 1.75, 0.25
  const Trajectory result = propagate(A, x0, times, PropagationMethod::MatrixExponential);
  CHECK(result.steps == 4);  // the cache holds the last step only: 0.5, 0.25, 1.75, 0.25
  // times(0) = 1 is the initial time: compare with the closed form at t - 1.
  Trajectory shifted = result;
  shifted.times.array() -= 1.0;
  const double tolerance = 32 * kEps * (1 + 3.0 * 3.25) + 32 * kEps * 5;
  CHECK(worst_modal_error(mode, x0, shifted, Eigen::MatrixXd::Identity(2, 2)) <= tolerance);
  const Trajectory eigen = propagate(A, x0, times, PropagationMethod::Eigendecomposition);
  Trajectory shifted_eigen = eigen;
  shifted_eigen.times.array() -= 1.0;
  CHECK(worst_modal_error(mode, x0, shifted_eigen, Eigen::MatrixXd::Identity(2, 2)) <= tolerance);
}

TEST_CASE("an undamped system conserves its mechanical energy", "[sim]") {
  const std::vector<Oscillator> modes = {{1.0, 0.0}, {40.0, 0.0}, {2e3, 0.0}, {1e5, 0.0}};
  const Eigen::VectorXd omega = (Eigen::VectorXd(4) << 1.0, 40.0, 2e3, 1e5).finished();
  const Eigen::MatrixXd A = modal_system(modes);
  Eigen::VectorXd x0(8);
  x0 << 1e-5, 1e-5, 1e-5, 1e-5, 0.0, 0.0, 0.0, 0.0;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(1001, 0.0, 5.0);
  for (const PropagationMethod method :
       {PropagationMethod::Eigendecomposition, PropagationMethod::MatrixExponential}) {
    const Trajectory result = propagate(A, x0, times, method);
    const Eigen::VectorXd energy = beamlqr::sim::modal_energy(result.states, omega);
    const double drift = (energy.array() - energy(0)).abs().maxCoeff() / energy(0);
    // Energy is insensitive to phase: only amplitude errors count. The eigendecomposition
    // evaluates each time afresh: O(n eps). Each exponential step e^{A h} is accurate to its
    // condition number, ~ ||A h|| = omega_max h for a normal A (Higham 2008, sec. 10.2), so
    // k steps accumulate k (1 + omega_max h) eps = (k + omega_max t) eps.
    const double steps = static_cast<double>(times.size() - 1);
    const double tolerance = method == PropagationMethod::Eigendecomposition
                                 ? 32 * 8 * kEps
                                 : 32 * kEps * (steps + 1e5 * times(times.size() - 1));
    INFO(result.method << " drift " << drift);
    CHECK(drift <= tolerance);
  }
}

TEST_CASE("propagate_linear rejects bad input", "[sim]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Matrix2d A = Eigen::Matrix2d::Identity() * -1.0;
  const Eigen::Vector2d x0(1.0, 2.0);
  const Eigen::Vector3d times(0.0, 1.0, 2.0);
  CHECK_THROWS_WITH(propagate_linear(Eigen::MatrixXd::Ones(2, 3), x0, times),
                    Catch::Contains("A must be square and non-empty, got 2x3"));
  CHECK_THROWS_WITH(propagate_linear(A, Eigen::Vector3d::Ones(), times),
                    Catch::Contains("x0 has 3 entries, A is 2x2"));
  CHECK_THROWS_WITH(propagate_linear(Eigen::Matrix2d::Constant(nan), x0, times),
                    Catch::Contains("A must be finite"));
  CHECK_THROWS_WITH(propagate_linear(A, Eigen::Vector2d(nan, 0.0), times),
                    Catch::Contains("x0 must be finite"));
  CHECK_THROWS_WITH(propagate_linear(A, x0, Eigen::VectorXd(0)),
                    Catch::Contains("at least the initial time"));
  CHECK_THROWS_WITH(propagate_linear(A, x0, Eigen::Vector3d(0.0, 1.0, 1.0)),
                    Catch::Contains("strictly increasing"));
  CHECK_THROWS_WITH(propagate_linear(A, x0, Eigen::Vector3d(0.0, nan, 1.0)),
                    Catch::Contains("times must be finite"));
  PropagationOptions options;
  options.max_eigenvector_condition = 0.5;
  CHECK_THROWS_WITH(propagate_linear(A, x0, times, options),
                    Catch::Contains("max_eigenvector_condition"));
  options = PropagationOptions{};
  options.method = static_cast<PropagationMethod>(-1);
  CHECK_THROWS_WITH(propagate_linear(A, x0, times, options),
                    Catch::Contains("is not a PropagationMethod"));
}

TEST_CASE("an overflowing state is a status, not a success with NaN", "[sim]") {
  // x' = x from x0 = 1: e^t exceeds the double range after t = 710.
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::Vector2d x0(1.0, -1.0);
  const Eigen::Vector3d times(0.0, 100.0, 1000.0);
  for (const PropagationMethod method :
       {PropagationMethod::Automatic, PropagationMethod::Eigendecomposition,
        PropagationMethod::MatrixExponential}) {
    PropagationOptions options;
    options.method = method;
    const beamlqr::sim::Trajectory trajectory = propagate_linear(A, x0, times, options);
    CHECK(trajectory.info == beamlqr::ComputationInfo::NumericalIssue);
    CHECK_THAT(trajectory.message, Catch::Contains("not finite") && Catch::Contains("1000"));
    CHECK(trajectory.states.col(1).allFinite());
  }
}

TEST_CASE("a single output time returns the initial state", "[sim]") {
  const Eigen::Matrix2d A = (Eigen::Matrix2d() << 0.0, 1.0, -4.0, -0.1).finished();
  const Eigen::Vector2d x0(1.0, 2.0);
  for (const PropagationMethod method :
       {PropagationMethod::Eigendecomposition, PropagationMethod::MatrixExponential}) {
    const Trajectory result = propagate(A, x0, Eigen::VectorXd::Constant(1, 3.0), method);
    CHECK(result.states.cols() == 1);
    CHECK(result.states.col(0) == Eigen::VectorXd(x0));
    CHECK(result.info == beamlqr::ComputationInfo::Success);
  }
}

TEST_CASE("one LinearPropagator serves several grids and initial states", "[sim]") {
  const Eigen::MatrixXd A = modal_system(kStiffModes);
  const Eigen::Index n = A.rows();
  const beamlqr::sim::LinearPropagator propagator(A);
  for (const Eigen::VectorXd& times : {Eigen::VectorXd(Eigen::VectorXd::LinSpaced(601, 0.0, 3.0)),
                                       Eigen::VectorXd(Eigen::VectorXd::LinSpaced(11, 0.5, 0.6))}) {
    for (const Eigen::VectorXd& x0 : {Eigen::VectorXd(Eigen::VectorXd::Ones(n)),
                                      Eigen::VectorXd(Eigen::VectorXd::Unit(n, 2))}) {
      const Trajectory reused = propagator.propagate(x0, times);
      const Trajectory fresh = propagate_linear(A, x0, times);
      // The same factorization and the same arithmetic: identical to the last bit.
      CHECK(reused.states == fresh.states);
      CHECK(reused.info == beamlqr::ComputationInfo::Success);
      CHECK(reused.eigenvector_condition == propagator.eigenvector_condition());
    }
  }
  CHECK_THROWS_WITH(propagator.propagate(Eigen::VectorXd::Ones(n + 1), Eigen::Vector2d(0.0, 1.0)),
                    Catch::Contains("x0 has"));
}

TEST_CASE("the real-form eigenvector condition is that of the complex eigenvectors", "[sim]") {
  // Real and complex eigenvalues mixed: a damped oscillator pair, two real poles, a rotation.
  Eigen::MatrixXd A(6, 6);
  A << -0.1, 3.0, 0.2, 0.0, 1.0, 0.0,  //
      -3.0, -0.1, 0.0, 0.4, 0.0, 0.3,  //
      0.0, 0.0, -2.0, 0.5, 0.0, 0.0,   //
      0.0, 0.0, 0.0, -5.0, 0.0, 0.0,   //
      0.0, 0.0, 0.0, 0.0, -0.3, 7.0,   //
      0.0, 0.0, 0.3, 0.0, -7.0, -0.3;
  const beamlqr::sim::LinearPropagator propagator(A);
  // Reference: Eigen's complex unit-column eigenvectors. A is its own balanced matrix (every
  // off-diagonal row and column norm within the factor 2 Parlett-Reinsch accepts, or zero).
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(A);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(eigen.eigenvectors());
  const Eigen::VectorXd sigma = svd.singularValues();
  const double expected = sigma(0) / sigma(sigma.size() - 1);
  INFO("expected " << expected << ", got " << propagator.eigenvector_condition());
  // The identity cond_2(V) = cond_2(V_real S) is exact; the two eigensolvers are backward
  // stable (||E|| ~ n eps ||A||), and with eigenvalue gaps >= ||A|| / 25 the unit
  // eigenvectors, and so cond_2(V), move by ~25 cond_2(V)^2 n eps.
  CHECK(std::abs(propagator.eigenvector_condition() - expected) <=
        64.0 * expected * expected * 6.0 * kEps);
}
