#include "beamlqr/studies/actuator_layout.hpp"

#include <cmath>
#include <stdexcept>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"
#include "beamlqr/core/overloaded.hpp"
#include "beamlqr/fem/consistent_cost.hpp"
#include "beamlqr/fem/loads.hpp"

namespace beamlqr::studies {
namespace {

std::vector<double> point_positions(const fem::BeamModel& model, const PointForces& point) {
  require(!point.fractions.empty(), "nodal_input_matrix: no point force positions");
  std::vector<double> positions;
  for (const double fraction : point.fractions) {
    require(std::isfinite(fraction) && fraction > 0.0 && fraction < 1.0,
            "nodal_input_matrix: a point force position must be strictly inside (0, 1) L, got " +
                std::to_string(fraction));
    positions.push_back(fraction * model.parameters().length);
  }
  return positions;
}

}  // namespace

const char* to_string(const ActuatorLayout& layout) noexcept {
  return std::visit(Overloaded{[](const NodalLoads&) { return "nodal"; },
                               [](const ControlField&) { return "field"; },
                               [](const PointForces&) { return "point"; }},
                    layout);
}

ActuatorLayout parse_actuator_layout(const std::string& text) {
  return parse_alternative<ActuatorLayout>(text, "actuator layout");
}

Eigen::MatrixXd nodal_input_matrix(const fem::BeamModel& model, const ActuatorLayout& layout) {
  return std::visit(Overloaded{[&](const NodalLoads&) -> Eigen::MatrixXd {
                                 return fem::distributed_actuator_matrix(model);
                               },
                               [&](const ControlField&) -> Eigen::MatrixXd {
                                 return fem::control_field_input_matrix(model);
                               },
                               [&](const PointForces& point) -> Eigen::MatrixXd {
                                 return fem::point_force_matrix(model,
                                                                point_positions(model, point));
                               }},
                    layout);
}

std::vector<double> actuator_positions_m(const fem::BeamModel& model,
                                         const ActuatorLayout& layout) {
  return std::visit(
      Overloaded{[](const NodalLoads&) { return std::vector<double>{}; },
                 [](const ControlField&) { return std::vector<double>{}; },
                 [&](const PointForces& point) { return point_positions(model, point); }},
      layout);
}

}  // namespace beamlqr::studies
