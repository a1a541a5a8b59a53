#pragma once
/// @file
/// The two-node Euler-Bernoulli beam element with cubic Hermite shape functions.
///
/// Element DOFs, in order: (w_1, theta_1, w_2, theta_2), deflection and slope dw/dx at the
/// left and right node. Source: Przemieniecki 1968, Theory of Matrix Structural Analysis,
/// ch. 5 and 11 (the consistent matrices); paper Section 3.1.

#include <Eigen/Core>

namespace beamlqr::fem {

/// Shape functions at xi = (x - x_left) / h in [0, 1], so that w(x) = N(xi) . u_e:
/// N = (1 - 3xi^2 + 2xi^3, h xi (1 - xi)^2, 3xi^2 - 2xi^3, h xi^2 (xi - 1)).
/// At xi = 0 and xi = 1 the vector is exactly a unit vector.
/// @throws std::invalid_argument unless 0 <= xi <= 1 and h > 0.
[[nodiscard]] Eigen::Vector4d hermite_shape_functions(double xi, double element_length);

/// dN/dx at xi (1/m for the deflection terms, dimensionless for the slope terms), so that
/// dw/dx(x) = N'(xi) . u_e.
/// @throws std::invalid_argument unless 0 <= xi <= 1 and h > 0.
[[nodiscard]] Eigen::Vector4d hermite_shape_slopes(double xi, double element_length);

/// Consistent element stiffness int_0^h EI N''^T N'' dx =
/// EI / h^3 [[12, 6h, -12, 6h], [6h, 4h^2, -6h, 2h^2], [-12, -6h, 12, -6h], [6h, 2h^2, -6h, 4h^2]].
/// @throws std::invalid_argument unless EI > 0 and h > 0.
[[nodiscard]] Eigen::Matrix4d element_stiffness(double bending_stiffness, double element_length);

/// Consistent element mass int_0^h rho A N^T N dx = rho A h / 420
/// [[156, 22h, 54, -13h], [22h, 4h^2, 13h, -3h^2], [54, 13h, 156, -22h], [-13h, -3h^2, -22h,
/// 4h^2]].
/// @throws std::invalid_argument unless rho A > 0 and h > 0.
[[nodiscard]] Eigen::Matrix4d element_mass(double mass_per_length, double element_length);

}  // namespace beamlqr::fem
