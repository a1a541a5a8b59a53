// Hermite beam element: closed forms against Gauss-Legendre quadrature of the shape
// functions (exact for these polynomials), rigid-body and constant-curvature states.
#include "beamlqr/fem/hermite_element.hpp"

#include <boost/math/quadrature/gauss.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace {
using namespace beamlqr::fem;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kElementLength = 0.37;  // not a power of two: exercises the h scaling

// Second derivatives of the shape functions from their definition (independent of the
// library): N'' = (12 xi - 6, h (6 xi - 4), 6 - 12 xi, h (6 xi - 2)) / h^2.
Eigen::Vector4d shape_curvatures(double xi, double h) {
  return Eigen::Vector4d(12 * xi - 6, h * (6 * xi - 4), 6 - 12 * xi, h * (6 * xi - 2)) / (h * h);
}

// Entries of O(1) magnitude after ~10 roundings; the quadrature adds ~5 more.
constexpr double kEntryTolerance = 32 * kEps;
}  // namespace

TEST_CASE("Shape functions interpolate the nodal values and slopes", "[fem]") {
  const double h = kElementLength;
  CHECK(hermite_shape_functions(0.0, h) == Eigen::Vector4d(1, 0, 0, 0));
  CHECK(hermite_shape_functions(1.0, h) == Eigen::Vector4d(0, 0, 1, 0));
  // Slopes at the nodes select theta_1 and theta_2 (a few roundings).
  CHECK((hermite_shape_slopes(0.0, h) - Eigen::Vector4d(0, 1, 0, 0)).norm() <= 4 * kEps);
  CHECK((hermite_shape_slopes(1.0, h) - Eigen::Vector4d(0, 0, 0, 1)).norm() <= 4 * kEps);
  for (double xi = 0.0; xi <= 1.0; xi += 0.125) {
    const Eigen::Vector4d n = hermite_shape_functions(xi, h);
    CHECK(n(0) + n(2) == Approx(1.0).margin(4 * kEps));  // rigid translation is exact
    // w = x reproduced exactly: nodal (0, 1, h, 1).
    CHECK(n(1) + h * n(2) + n(3) == Approx(xi * h).margin(8 * kEps));
    // slopes are the derivative of the values (central difference, O(delta^2) ~ 1e-10).
    if (xi > 0.0 && xi < 1.0) {
      const double delta = 1e-5;
      const Eigen::Vector4d fd =
          (hermite_shape_functions(xi + delta, h) - hermite_shape_functions(xi - delta, h)) /
          (2 * delta * h);
      CHECK((fd - hermite_shape_slopes(xi, h)).norm() <= 1e-9);
    }
  }
}

TEST_CASE("Element matrices match quadrature of the shape functions", "[fem]") {
  const double h = kElementLength;
  const double ei = 2.5, rho_a = 0.7;
  Eigen::Matrix4d stiffness = Eigen::Matrix4d::Zero(), mass = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      // 4-point Gauss is exact for degree 7; the integrands have degree <= 6.
      stiffness(i, j) = boost::math::quadrature::gauss<double, 4>::integrate(
          [&](double xi) {
            return ei * shape_curvatures(xi, h)(i) * shape_curvatures(xi, h)(j) * h;
          },
          0.0, 1.0);
      mass(i, j) = boost::math::quadrature::gauss<double, 4>::integrate(
          [&](double xi) {
            return rho_a * hermite_shape_functions(xi, h)(i) * hermite_shape_functions(xi, h)(j) *
                   h;
          },
          0.0, 1.0);
    }
  const Eigen::Matrix4d k = element_stiffness(ei, h), m = element_mass(rho_a, h);
  CHECK((k - stiffness).cwiseAbs().maxCoeff() <= kEntryTolerance * k.cwiseAbs().maxCoeff());
  CHECK((m - mass).cwiseAbs().maxCoeff() <= kEntryTolerance * m.cwiseAbs().maxCoeff());
  CHECK(k == k.transpose());
  CHECK(m == m.transpose());
}

TEST_CASE("Element stiffness: rigid motions are free, constant curvature gives end moments",
          "[fem]") {
  const double h = kElementLength, ei = 3.0;
  const Eigen::Matrix4d k = element_stiffness(ei, h);
  const double scale = k.cwiseAbs().maxCoeff();
  CHECK((k * Eigen::Vector4d(1, 0, 1, 0)).norm() <= 8 * kEps * scale);  // translation
  CHECK((k * Eigen::Vector4d(0, 1, h, 1)).norm() <= 8 * kEps * scale);  // rotation w = x
  // w = x^2 / 2: curvature 1, bending moment EI; nodal loads (0, -EI, 0, EI).
  const Eigen::Vector4d bent = k * Eigen::Vector4d(0, 0, h * h / 2, h);
  CHECK((bent - Eigen::Vector4d(0, -ei, 0, ei)).norm() <= 8 * kEps * scale * h);
  // Twice the strain energy of the curvature state, int EI (w'')^2 dx = EI h.
  const Eigen::Vector4d u(0, 0, h * h / 2, h);
  CHECK(u.dot(k * u) == Approx(ei * h).epsilon(16 * kEps));
  // Mass of a rigid translation is rho A h.
  const Eigen::Matrix4d m = element_mass(2.0, h);
  CHECK(Eigen::Vector4d(1, 0, 1, 0).dot(m * Eigen::Vector4d(1, 0, 1, 0)) ==
        Approx(2.0 * h).epsilon(8 * kEps));
}

TEST_CASE("Element functions reject bad arguments", "[fem]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(hermite_shape_functions(-0.1, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(hermite_shape_functions(nan, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(hermite_shape_functions(0.5, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(hermite_shape_slopes(1.5, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(hermite_shape_slopes(0.5, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(element_stiffness(0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(element_stiffness(1.0, nan), std::invalid_argument);
  CHECK_THROWS_AS(element_mass(-1.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(element_mass(1.0, 0.0), std::invalid_argument);
}
