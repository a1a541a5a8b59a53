// The GSL path: agreement with exact propagation on a coupled closed loop (every stepper),
// a saturated feedback against its piecewise closed form, and every error channel.
//
// Error bound used throughout: GSL accepts a step when each component's error estimate is
// below 1.1 (abs + rel |x_i|) (gsl_odeiv2_control_y_new), i.e. a local error of at most
// 1.1 sqrt(n) (abs + rel max|x|) in the 2-norm. Propagated by e^{A (t - t_j)}, bounded by
// cond_2(V) when Re lambda <= 0, the global error is at most
//   cond_2(V) * steps * 1.1 sqrt(n) (abs + rel max|x|).
#include "beamlqr/sim/ode_integration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "beamlqr/sim/control_law.hpp"
#include "beamlqr/sim/linear_propagation.hpp"
#include "beamlqr/sim/response_metrics.hpp"
#include "sim/oscillators.hpp"

namespace {
using beamlqr::ComputationInfo;
using beamlqr::sim::ControlLaw;
using beamlqr::sim::integrate_ode;
using beamlqr::sim::OdeMethod;
using beamlqr::sim::OdeOptions;
using beamlqr::sim::Trajectory;

double eigenvector_condition(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(solver.eigenvectors());
  return svd.singularValues()(0) / svd.singularValues()(svd.singularValues().size() - 1);
}

double global_error_bound(const Eigen::MatrixXd& closed_loop, const Trajectory& result,
                          const OdeOptions& options) {
  const double n = static_cast<double>(closed_loop.rows());
  const double scale = result.states.cwiseAbs().maxCoeff();
  return eigenvector_condition(closed_loop) * static_cast<double>(result.steps) * 1.1 *
         std::sqrt(n) * (options.absolute_tolerance + options.relative_tolerance * scale);
}

// Two masses on springs (a two-mode "beam"), lightly damped, a force on each.
struct TwoMassPlant {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
};

TwoMassPlant two_mass_plant() {
  const Eigen::Matrix2d stiffness = (Eigen::Matrix2d() << 50.0, -20.0, -20.0, 20.0).finished();
  const Eigen::Matrix2d damping = 1e-3 * stiffness;
  TwoMassPlant p{Eigen::MatrixXd::Zero(4, 4), Eigen::MatrixXd::Zero(4, 2)};
  p.A.topRightCorner(2, 2).setIdentity();
  p.A.bottomLeftCorner(2, 2) = -stiffness;
  p.A.bottomRightCorner(2, 2) = -damping;
  p.B.bottomRows(2).setIdentity();
  return p;
}

const Eigen::MatrixXd kGain =
    (Eigen::MatrixXd(2, 4) << 1.0, 0.5, 2.0, 0.3, -0.2, 0.8, 0.1, 1.5).finished();
}  // namespace

TEST_CASE("every GSL stepper agrees with exact propagation on a coupled closed loop", "[sim]") {
  const TwoMassPlant plant = two_mass_plant();
  const Eigen::MatrixXd closed_loop = plant.A - plant.B * kGain;
  const Eigen::Vector4d x0(1e-2, -2e-2, 0.0, 0.05);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(101, 0.0, 10.0);
  const Trajectory exact = beamlqr::sim::propagate_linear(closed_loop, x0, times);
  REQUIRE(exact.info == ComputationInfo::Success);
  for (const OdeMethod method :
       {OdeMethod::RungeKuttaPrinceDormand8, OdeMethod::ImplicitGauss4, OdeMethod::Bdf}) {
    OdeOptions options;
    options.method = method;
    options.absolute_tolerance = 1e-13;
    options.relative_tolerance = 1e-11;
    const Trajectory ode =
        integrate_ode(plant.A, plant.B, beamlqr::sim::linear_feedback(kGain), x0, times, options);
    REQUIRE(ode.info == ComputationInfo::Success);
    REQUIRE(ode.states.cols() == times.size());
    CHECK(ode.message.empty());
    const double error = (ode.states - exact.states).cwiseAbs().maxCoeff();
    const double bound = global_error_bound(closed_loop, ode, options);
    INFO(ode.method << ": " << ode.steps << " steps, error " << error << ", bound " << bound);
    CHECK(error <= bound);
    CHECK(error > 0.0);  // two independent computations: identical output would be suspect
  }
}

TEST_CASE("saturated feedback on x' = x/2 + u matches its piecewise closed form", "[sim]") {
  // u = sat(-2x, 1), x0 = 1.5: saturated (u = -1) until x = 1/2, then linear.
  //   saturated:  x' = x/2 - 1      =>  x(t) = 2 - (1/2) e^{t/2},  until t1 = 2 ln 3
  //   linear:     x' = -3x/2        =>  x(t) = (1/2) e^{-3 (t - t1) / 2}
  // (Without saturation x(t) = 1.5 e^{-3t/2}; with x0 > 2 the saturated loop would diverge.)
  const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, 0.5);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  const Eigen::MatrixXd gain = Eigen::MatrixXd::Constant(1, 1, 2.0);
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 1.0);
  const ControlLaw law = beamlqr::sim::saturated_linear_feedback(gain, limit);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, 1.5);
  const double t1 = 2.0 * std::log(3.0);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(61, 0.0, 6.0);
  auto closed_form = [t1](double t) {
    return t < t1 ? 2.0 - 0.5 * std::exp(0.5 * t) : 0.5 * std::exp(-1.5 * (t - t1));
  };
  for (const OdeMethod method : {OdeMethod::RungeKuttaPrinceDormand8, OdeMethod::Bdf}) {
    OdeOptions options;
    options.method = method;
    const Trajectory result = integrate_ode(A, B, law, x0, times, options);
    REQUIRE(result.info == ComputationInfo::Success);
    // Scalar: cond = 1, and the saturated phase x' = x/2 - 1 grows errors by at most
    // e^{t1/2} = 3 before the stable phase contracts them: factor 3 on the bound.
    const double bound = 3.0 * static_cast<double>(result.steps) * 1.1 *
                         (options.absolute_tolerance + options.relative_tolerance * 1.5);
    double worst = 0.0;
    for (Eigen::Index k = 0; k < times.size(); ++k) {
      worst = std::max(worst, std::abs(result.states(0, k) - closed_form(times(k))));
    }
    INFO(result.method << ": " << result.steps << " steps, error " << worst);
    CHECK(worst <= bound);

    // Saturation is active, and matters: u = -1 exactly before t1, and at t = 1 the state is
    // far from the unsaturated response.
    const Eigen::MatrixXd inputs = beamlqr::sim::input_history(law, 1, result);
    for (Eigen::Index k = 0; k < times.size() && times(k) < t1; ++k) CHECK(inputs(0, k) == -1.0);
    CHECK(beamlqr::sim::peak_control_effort(inputs)(0) == 1.0);
    CHECK(std::abs(result.states(0, 10) - 1.5 * std::exp(-1.5)) > 0.5);
  }
}

TEST_CASE("the saturated law and its Jacobian", "[sim]") {
  const Eigen::MatrixXd gain = (Eigen::MatrixXd(2, 2) << 1.0, 2.0, -3.0, 0.5).finished();
  const Eigen::Vector2d limits(1.0, std::numeric_limits<double>::infinity());
  const ControlLaw law = beamlqr::sim::saturated_linear_feedback(gain, limits);
  const Eigen::Vector2d x(2.0, 1.0);  // -F x = (-4, 5.5): the first input saturates
  Eigen::VectorXd u(2);
  law.input(0.0, x, u);
  CHECK(u(0) == -1.0);
  CHECK(u(1) == 5.5);
  Eigen::MatrixXd jacobian(2, 2);
  law.input_jacobian(0.0, x, jacobian);
  CHECK(jacobian.row(0).isZero(0.0));
  CHECK(jacobian.row(1) == -gain.row(1));
  const Eigen::Vector2d small(0.1, 0.1);
  law.input_jacobian(0.0, small, jacobian);
  CHECK(jacobian == -gain);
  const ControlLaw linear = beamlqr::sim::linear_feedback(gain);
  linear.input(0.0, x, u);
  CHECK(u == Eigen::VectorXd(-gain * x));
}

TEST_CASE("control law helpers reject bad gains and limits", "[sim]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(beamlqr::sim::linear_feedback(Eigen::MatrixXd(0, 0)),
                    Catch::Contains("non-empty"));
  CHECK_THROWS_WITH(beamlqr::sim::linear_feedback(Eigen::MatrixXd::Constant(1, 2, nan)),
                    Catch::Contains("gain must be finite"));
  const Eigen::MatrixXd gain = Eigen::MatrixXd::Ones(2, 3);
  CHECK_THROWS_WITH(beamlqr::sim::saturated_linear_feedback(gain, Eigen::VectorXd::Ones(3)),
                    Catch::Contains("3 limits for 2 inputs"));
  CHECK_THROWS_WITH(beamlqr::sim::saturated_linear_feedback(gain, Eigen::Vector2d(1.0, 0.0)),
                    Catch::Contains("limit 1 must be positive"));
  CHECK_THROWS_AS(beamlqr::sim::saturated_linear_feedback(gain, Eigen::Vector2d(nan, 1.0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(
      beamlqr::sim::saturated_linear_feedback(Eigen::MatrixXd(0, 0), Eigen::VectorXd(0)),
      std::invalid_argument);
  CHECK_THROWS_AS(beamlqr::sim::saturated_linear_feedback(Eigen::MatrixXd::Constant(2, 3, nan),
                                                          Eigen::VectorXd::Ones(2)),
                  std::invalid_argument);
}

TEST_CASE("integrate_ode reports failures as status and rethrows the law's exceptions", "[sim]") {
  const TwoMassPlant plant = two_mass_plant();
  const Eigen::Vector4d x0(1e-2, 0.0, 0.0, 0.0);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);

  SECTION("step budget: NoConvergence, with the outputs reached so far") {
    OdeOptions options;
    options.max_steps = 3;
    const Trajectory result =
        integrate_ode(plant.A, plant.B, beamlqr::sim::linear_feedback(kGain), x0, times, options);
    CHECK(result.info == ComputationInfo::NoConvergence);
    CHECK_THAT(result.message, Catch::Contains("step budget of 3"));
    CHECK(result.steps == 3);
    CHECK(result.times.size() == result.states.cols());
    CHECK(result.times.size() < times.size());
    CHECK(result.states.col(0) == Eigen::VectorXd(x0));
  }
  SECTION("a law that turns non-finite: NumericalIssue at that time") {
    ControlLaw law;
    law.input = [](double t, const Eigen::Ref<const Eigen::VectorXd>&,
                   Eigen::Ref<Eigen::VectorXd> u) {
      u.setConstant(t > 0.45 ? std::numeric_limits<double>::quiet_NaN() : 0.0);
    };
    const Trajectory result = integrate_ode(plant.A, plant.B, law, x0, times);
    CHECK(result.info == ComputationInfo::NumericalIssue);
    CHECK_THAT(result.message, Catch::Contains("non-finite right-hand side"));
    CHECK(result.times.size() == result.states.cols());
    // Outputs 0, ..., 0.4: reaching 0.5 needs the law beyond 0.45.
    CHECK(result.times.size() == 5);
    CHECK(result.states.allFinite());
  }
  SECTION("a non-finite Jacobian stops an implicit stepper the same way") {
    ControlLaw law = beamlqr::sim::linear_feedback(kGain);
    law.input_jacobian = [](double, const Eigen::Ref<const Eigen::VectorXd>&,
                            Eigen::Ref<Eigen::MatrixXd> jacobian) {
      jacobian.setConstant(std::numeric_limits<double>::infinity());
    };
    OdeOptions options;
    options.method = OdeMethod::ImplicitGauss4;
    const Trajectory result = integrate_ode(plant.A, plant.B, law, x0, times, options);
    CHECK(result.info == ComputationInfo::NumericalIssue);
    CHECK_THAT(result.message, Catch::Contains("gsl-rk4imp stopped at t = 0"));
    CHECK(result.times.size() == 1);
  }
  SECTION("an exception thrown by the law comes out unchanged") {
    ControlLaw law;
    law.input = [](double t, const Eigen::Ref<const Eigen::VectorXd>&,
                   Eigen::Ref<Eigen::VectorXd> u) {
      if (t > 0.3) throw std::runtime_error("actuator model failed");
      u.setZero();
    };
    CHECK_THROWS_WITH(integrate_ode(plant.A, plant.B, law, x0, times),
                      Catch::Equals("actuator model failed"));
    law.input_jacobian = [](double, const Eigen::Ref<const Eigen::VectorXd>&,
                            Eigen::Ref<Eigen::MatrixXd>) {
      throw std::domain_error("no Jacobian here");
    };
    OdeOptions options;
    options.method = OdeMethod::Bdf;
    CHECK_THROWS_AS(integrate_ode(plant.A, plant.B, law, x0, times, options), std::domain_error);
  }
  SECTION("a single output time returns x0") {
    const Trajectory result = integrate_ode(plant.A, plant.B, beamlqr::sim::linear_feedback(kGain),
                                            x0, Eigen::VectorXd::Zero(1));
    CHECK(result.info == ComputationInfo::Success);
    CHECK(result.states.col(0) == Eigen::VectorXd(x0));
  }
}

TEST_CASE("integrate_ode rejects bad input", "[sim]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const TwoMassPlant plant = two_mass_plant();
  const ControlLaw law = beamlqr::sim::linear_feedback(kGain);
  const Eigen::Vector4d x0 = Eigen::Vector4d::Zero();
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(3, 0.0, 1.0);
  CHECK_THROWS_WITH(integrate_ode(plant.A, Eigen::MatrixXd::Ones(3, 2), law, x0, times),
                    Catch::Contains("B must have A's 4 rows and at least one column, got 3x2"));
  CHECK_THROWS_AS(integrate_ode(plant.A, Eigen::MatrixXd(4, 0), law, x0, times),
                  std::invalid_argument);
  CHECK_THROWS_WITH(integrate_ode(plant.A, Eigen::MatrixXd::Constant(4, 2, nan), law, x0, times),
                    Catch::Contains("B must be finite"));
  CHECK_THROWS_WITH(integrate_ode(plant.A, plant.B, ControlLaw{}, x0, times),
                    Catch::Contains("no input function"));
  CHECK_THROWS_WITH(integrate_ode(Eigen::MatrixXd::Ones(4, 3), plant.B, law, x0, times),
                    Catch::Contains("A must be square"));
  CHECK_THROWS_WITH(integrate_ode(plant.A, plant.B, law, x0, Eigen::Vector3d(0.0, 2.0, 1.0)),
                    Catch::Contains("strictly increasing"));
  ControlLaw without_jacobian = law;
  without_jacobian.input_jacobian = nullptr;
  for (const OdeMethod method : {OdeMethod::ImplicitGauss4, OdeMethod::Bdf}) {
    OdeOptions options;
    options.method = method;
    CHECK_THROWS_WITH(integrate_ode(plant.A, plant.B, without_jacobian, x0, times, options),
                      Catch::Contains("needs the control law's input_jacobian"));
  }
  OdeOptions options;
  options.absolute_tolerance = -1.0;
  CHECK_THROWS_WITH(integrate_ode(plant.A, plant.B, law, x0, times, options),
                    Catch::Contains("tolerances"));
  options = OdeOptions{};
  options.absolute_tolerance = 0.0;
  options.relative_tolerance = 0.0;
  CHECK_THROWS_AS(integrate_ode(plant.A, plant.B, law, x0, times, options), std::invalid_argument);
  options = OdeOptions{};
  options.initial_step = -1e-3;
  CHECK_THROWS_WITH(integrate_ode(plant.A, plant.B, law, x0, times, options),
                    Catch::Contains("initial_step"));
  options = OdeOptions{};
  options.max_steps = 0;
  CHECK_THROWS_WITH(integrate_ode(plant.A, plant.B, law, x0, times, options),
                    Catch::Contains("max_steps"));
}
