#include "beamlqr/fem/hermite_element.hpp"

#include <cmath>
#include <sstream>

#include "beamlqr/core/error.hpp"

namespace beamlqr::fem {
namespace {

void require_positive(double value, const char* function, const char* what) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message.precision(17);
  message << function << ": " << what << " must be finite and > 0, got " << value;
  throw std::invalid_argument(message.str());
}

void require_local_coordinate(double xi, const char* function) {
  if (xi >= 0.0 && xi <= 1.0) return;
  std::ostringstream message;
  message.precision(17);
  message << function << ": xi must be in [0, 1], got " << xi;
  throw std::invalid_argument(message.str());
}

}  // namespace

Eigen::Vector4d hermite_shape_functions(double xi, double element_length) {
  require_local_coordinate(xi, "hermite_shape_functions");
  require_positive(element_length, "hermite_shape_functions", "element length");
  const double h = element_length;
  const double xi2 = xi * xi;
  // Factored forms: exactly (1, 0, 0, 0) at xi = 0 and (0, 0, 1, 0) at xi = 1.
  return {(1.0 - xi) * (1.0 - xi) * (1.0 + 2.0 * xi), h * xi * (1.0 - xi) * (1.0 - xi),
          xi2 * (3.0 - 2.0 * xi), h * xi2 * (xi - 1.0)};
}

Eigen::Vector4d hermite_shape_slopes(double xi, double element_length) {
  require_local_coordinate(xi, "hermite_shape_slopes");
  require_positive(element_length, "hermite_shape_slopes", "element length");
  const double h = element_length;
  const double w_slope = 6.0 * xi * (xi - 1.0) / h;  // d/dx of 1 - 3xi^2 + 2xi^3
  return {w_slope, (1.0 - xi) * (1.0 - 3.0 * xi), -w_slope, xi * (3.0 * xi - 2.0)};
}

Eigen::Matrix4d element_stiffness(double bending_stiffness, double element_length) {
  require_positive(bending_stiffness, "element_stiffness", "bending stiffness EI");
  require_positive(element_length, "element_stiffness", "element length");
  const double h = element_length;
  const double h2 = h * h;
  Eigen::Matrix4d stiffness;
  stiffness << 12.0, 6.0 * h, -12.0, 6.0 * h,  //
      6.0 * h, 4.0 * h2, -6.0 * h, 2.0 * h2,   //
      -12.0, -6.0 * h, 12.0, -6.0 * h,         //
      6.0 * h, 2.0 * h2, -6.0 * h, 4.0 * h2;
  return stiffness * (bending_stiffness / (h * h2));
}

Eigen::Matrix4d element_mass(double mass_per_length, double element_length) {
  require_positive(mass_per_length, "element_mass", "mass per length rho A");
  require_positive(element_length, "element_mass", "element length");
  const double h = element_length;
  const double h2 = h * h;
  Eigen::Matrix4d mass;
  mass << 156.0, 22.0 * h, 54.0, -13.0 * h,     //
      22.0 * h, 4.0 * h2, 13.0 * h, -3.0 * h2,  //
      54.0, 13.0 * h, 156.0, -22.0 * h,         //
      -13.0 * h, -3.0 * h2, -22.0 * h, 4.0 * h2;
  return mass * (mass_per_length * h / 420.0);
}

}  // namespace beamlqr::fem
