#include "beamlqr/fem/beam_parameters.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::fem {
namespace {

void require_positive(double value, const char* field, const char* unit) {
  std::ostringstream message;
  message.precision(17);
  message << "BeamParameters: " << field << " must be finite and > 0 " << unit << ", got " << value;
  require(std::isfinite(value) && value > 0.0, message.str());
}

}  // namespace

void BeamParameters::validate() const {
  require_positive(length, "length", "m");
  require_positive(width, "width", "m");
  require_positive(thickness, "thickness", "m");
  require_positive(density, "density", "kg/m^3");
  require_positive(youngs_modulus, "youngs_modulus", "Pa");
  std::ostringstream damping;
  damping.precision(17);
  damping << "BeamParameters: damping_ratio must be finite and >= 0, got " << damping_ratio;
  require(std::isfinite(damping_ratio) && damping_ratio >= 0.0, damping.str());
  // The upper bound keeps 2 (N_e + 1) DOF indices far inside int.
  constexpr int kMaxElements = 1 << 24;
  require(elements >= 1 && elements <= kMaxElements, "BeamParameters: elements must be in [1, " +
                                                         std::to_string(kMaxElements) + "], got " +
                                                         std::to_string(elements));
  // A, I, EI and rho A of extreme but finite inputs can still overflow or underflow.
  require_positive(bending_stiffness(), "youngs_modulus * second_moment() (EI)", "N m^2");
  require_positive(mass_per_length(), "density * area() (rho A)", "kg/m");
}

}  // namespace beamlqr::fem
