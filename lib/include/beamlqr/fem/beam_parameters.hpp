#pragma once
/// @file
/// Physical parameters of a homogeneous rectangular Euler-Bernoulli beam (SI units).

namespace beamlqr::fem {

/// Geometry, material and mesh of the beam; the defaults are the seed paper's Table 1
/// (a 1 m x 0.1 m x 1 mm strip, 10 kg/m^3, 0.1 GPa, modal damping 5e-5) with 50 elements.
struct BeamParameters {
  double length = 1.0;          ///< L, m
  double width = 0.1;           ///< b, m
  double thickness = 0.001;     ///< h, m
  double density = 10.0;        ///< rho, kg/m^3
  double youngs_modulus = 1e8;  ///< E, Pa (0.1 GPa)
  double damping_ratio = 5e-5;  ///< zeta, the same modal damping ratio for every mode
  int elements = 50;            ///< N_e, number of equal beam elements

  /// Checks every field: finite and positive (damping ratio: finite and >= 0), at least one
  /// element.
  /// @throws std::invalid_argument naming the first bad field and its value.
  void validate() const;

  /// Cross-section area A = b h, m^2.
  [[nodiscard]] double area() const noexcept { return width * thickness; }
  /// Second moment of area I = b h^3 / 12 about the neutral axis, m^4.
  [[nodiscard]] double second_moment() const noexcept {
    return width * thickness * thickness * thickness / 12.0;
  }
  /// Bending stiffness EI, N m^2.
  [[nodiscard]] double bending_stiffness() const noexcept {
    return youngs_modulus * second_moment();
  }
  /// Mass per unit length rho A, kg/m.
  [[nodiscard]] double mass_per_length() const noexcept { return density * area(); }
  /// Element length L / N_e, m.
  [[nodiscard]] double element_length() const noexcept { return length / elements; }
};

}  // namespace beamlqr::fem
