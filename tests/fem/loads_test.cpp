// Actuator and sensor localisation: nodal actuators, consistent point loads, interpolation.
#include "beamlqr/fem/loads.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "beamlqr/fem/hermite_element.hpp"

namespace {
using namespace beamlqr::fem;
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

TEST_CASE("The distributed actuator is the identity on the free DOFs", "[fem]") {
  const BeamModel model;
  const Eigen::MatrixXd actuator = distributed_actuator_matrix(model);
  CHECK(actuator.rows() == 98);
  CHECK(actuator == Eigen::MatrixXd::Identity(98, 98));
}

TEST_CASE("A point force at a node is a unit vector on its deflection DOF", "[fem]") {
  for (const BoundaryCondition bc :
       {BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
        BoundaryCondition::PinnedPinned}) {
    const BeamModel model(BeamParameters{}, bc);
    std::vector<double> nodes;
    for (int i = 1; i < 50; ++i) nodes.push_back(model.node_position(i));
    const Eigen::MatrixXd loads = point_force_matrix(model, nodes);
    for (int i = 1; i < 50; ++i) {
      Eigen::VectorXd unit = Eigen::VectorXd::Zero(model.free_dofs());
      unit(model.free_index(2 * i)) = 1.0;
      CHECK(loads.col(i - 1) == unit);  // exactly: the shape functions are (1, 0, 0, 0) there
    }
  }
  // The free tip of the cantilever carries a force too.
  const BeamModel cantilever(BeamParameters{}, BoundaryCondition::ClampedFree);
  const Eigen::MatrixXd tip = point_force_matrix(cantilever, {1.0});
  CHECK(tip(cantilever.free_index(100), 0) == 1.0);
  CHECK(tip.sum() == 1.0);
}

TEST_CASE("Between nodes the load is the element's shape functions", "[fem]") {
  const BeamModel model;  // x = 1/3 is inside element 16, [0.32, 0.34]
  const double x = 1.0 / 3.0;
  const Eigen::MatrixXd loads = point_force_matrix(model, {x, 0.5, 0.9999});
  const double h = model.parameters().element_length();
  const Eigen::Vector4d expected = hermite_shape_functions((x - 0.32) / h, h);
  for (int local = 0; local < 4; ++local)
    CHECK(loads(model.free_index(32 + local), 0) == Approx(expected(local)).margin(8 * kEps));
  CHECK(loads.col(0).cwiseAbs().sum() == Approx(expected.cwiseAbs().sum()).epsilon(8 * kEps));
  // The deflection weights sum to 1 (a rigid translation is interpolated exactly).
  double deflection_sum = 0.0;
  for (Eigen::Index r = 0; r < loads.rows(); ++r)
    if (model.free_dof_indices()[static_cast<std::size_t>(r)] % 2 == 0)
      deflection_sum += loads(r, 0);
  CHECK(deflection_sum == Approx(1.0).margin(4 * kEps));
  // Next to a clamped end the removed DOFs are dropped: the column keeps only w_49, theta_49.
  CHECK((loads.col(2).array() != 0.0).count() == 2);
}

TEST_CASE("The collocated sensor reads the Hermite interpolant", "[fem]") {
  const BeamModel model;
  // Nodal values of w = sin(pi x) sin(3 x), a smooth field; the sensor row is the transpose.
  Eigen::VectorXd dofs(model.free_dofs());
  for (Eigen::Index i = 0; i < dofs.size(); ++i) {
    const int dof = model.free_dof_indices()[static_cast<std::size_t>(i)];
    const double x = model.node_position(dof / 2);
    dofs(i) = dof % 2 == 0 ? std::sin(x) * x * (1 - x)
                           : std::cos(x) * x * (1 - x) + std::sin(x) * (1 - 2 * x);
  }
  const std::vector<double> positions = {0.0, 0.01, 1.0 / 3.0, 0.5, 0.77, 1.0};
  const Eigen::VectorXd read = interpolate_deflection(model, dofs, positions);
  const Eigen::MatrixXd sensors = point_force_matrix(model, {0.01, 1.0 / 3.0, 0.5, 0.77});
  CHECK(read(0) == 0.0);
  CHECK(read(5) == 0.0);
  for (int j = 0; j < 4; ++j) {
    const double x = positions[static_cast<std::size_t>(j + 1)];
    CHECK(read(j + 1) == Approx(sensors.col(j).dot(dofs)).margin(8 * kEps));
    // Hermite interpolation error h^4 max|w''''| / 384 with |w''''| < 20 on [0, 1].
    CHECK(std::abs(read(j + 1) - std::sin(x) * x * (1 - x)) <= std::pow(0.02, 4) * 20 / 384);
  }
}

TEST_CASE("Point loads and interpolation reject bad positions", "[fem]") {
  const BeamModel clamped;
  const BeamModel pinned(BeamParameters{}, BoundaryCondition::PinnedPinned);
  const BeamModel cantilever(BeamParameters{}, BoundaryCondition::ClampedFree);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double x : {0.0, 1.0, -0.1, 1.1, nan})
    CHECK_THROWS_AS(point_force_matrix(clamped, {0.5, x}), std::invalid_argument);
  CHECK_THROWS_WITH(point_force_matrix(clamped, {0.0}), Catch::Matchers::Contains("support"));
  CHECK_THROWS_AS(point_force_matrix(pinned, {1.0}), std::invalid_argument);
  CHECK_THROWS_AS(point_force_matrix(cantilever, {0.0}), std::invalid_argument);
  CHECK_NOTHROW(point_force_matrix(cantilever, {1.0}));
  CHECK(point_force_matrix(clamped, {}).cols() == 0);
  const Eigen::VectorXd dofs = Eigen::VectorXd::Zero(clamped.free_dofs());
  CHECK_THROWS_AS(interpolate_deflection(clamped, dofs, {1.5}), std::invalid_argument);
  CHECK_THROWS_AS(interpolate_deflection(clamped, Eigen::VectorXd::Zero(3), {0.5}),
                  std::invalid_argument);
}
