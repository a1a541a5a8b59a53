#pragma once
/// @file
/// Private: the element holding a point of the beam, shared by the point loads and the
/// sensors, so that both interpolate in the same element.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "beamlqr/fem/beam_model.hpp"

namespace beamlqr::fem::detail {

/// A number with 17 significant digits (round-trip exact), for messages.
inline std::string exact_text(double x) {
  std::ostringstream text;
  text.precision(17);
  text << x;
  return text.str();
}

/// An element and the local coordinate xi = (x - x_left) / h in [0, 1] of a point in it.
struct ElementPoint {
  int element;
  double xi;
};

/// The element holding x in [0, L] (the left one of two at an interior node is never chosen:
/// a node x_i belongs to element i, so that xi = 0 there exactly) and its local coordinate.
inline ElementPoint locate(const BeamModel& model, double x) {
  const int elements = model.parameters().elements;
  const double h = model.parameters().element_length();
  int element = static_cast<int>(std::floor(x / h));
  element = std::clamp(element, 0, elements - 1);
  // floor(x / h) can be one off from the node positions' own rounding: correct it.
  if (element + 1 < elements && x >= model.node_position(element + 1)) ++element;
  if (element > 0 && x < model.node_position(element)) --element;
  const double left = model.node_position(element);
  const double right = model.node_position(element + 1);
  const double xi = std::clamp((x - left) / (right - left), 0.0, 1.0);
  return {element, xi};
}

}  // namespace beamlqr::fem::detail
