#include "beamlqr/fem/loads.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/hermite_element.hpp"
#include "element_point.hpp"

namespace beamlqr::fem {
namespace {

using detail::exact_text;

// Shape-function weights of w(x) on the free DOFs (removed DOFs are dropped).
void add_deflection_row(const BeamModel& model, double x, Eigen::Ref<Eigen::VectorXd> row) {
  const detail::ElementPoint point = detail::locate(model, x);
  const Eigen::Vector4d shape =
      hermite_shape_functions(point.xi, model.parameters().element_length());
  for (int local = 0; local < 4; ++local) {
    const int free = model.free_index(2 * point.element + local);
    if (free >= 0) row(free) += shape(local);
  }
}

void require_on_beam(const BeamModel& model, double x, const char* function) {
  require(std::isfinite(x) && x >= 0.0 && x <= model.parameters().length,
          std::string(function) + ": position must be in [0, L] = [0, " +
              exact_text(model.parameters().length) + "] m, got " + exact_text(x));
}

}  // namespace

Eigen::MatrixXd distributed_actuator_matrix(const BeamModel& model) {
  return Eigen::MatrixXd::Identity(model.free_dofs(), model.free_dofs());
}

Eigen::MatrixXd point_force_matrix(const BeamModel& model, const std::vector<double>& positions_m) {
  const EndSupports supports = end_supports(model.boundary_condition());
  const double length = model.parameters().length;
  Eigen::MatrixXd loads =
      Eigen::MatrixXd::Zero(model.free_dofs(), static_cast<Eigen::Index>(positions_m.size()));
  for (std::size_t j = 0; j < positions_m.size(); ++j) {
    const double x = positions_m[j];
    require_on_beam(model, x, "point_force_matrix");
    const bool held = (x == 0.0 && end_constraints(supports.left).deflection) ||
                      (x == length && end_constraints(supports.right).deflection);
    require(!held, "point_force_matrix: position " + exact_text(x) +
                       " m is a supported end of the " + to_string(model.boundary_condition()) +
                       " beam (the force would go into the support)");
    add_deflection_row(model, x, loads.col(static_cast<Eigen::Index>(j)));
  }
  return loads;
}

Eigen::VectorXd interpolate_deflection(const BeamModel& model,
                                       const Eigen::Ref<const Eigen::VectorXd>& dofs,
                                       const std::vector<double>& positions_m) {
  require(dofs.size() == model.free_dofs(),
          "interpolate_deflection: expected " + std::to_string(model.free_dofs()) +
              " free DOF values, got " + std::to_string(dofs.size()));
  Eigen::VectorXd deflection(static_cast<Eigen::Index>(positions_m.size()));
  Eigen::VectorXd row(model.free_dofs());
  for (std::size_t j = 0; j < positions_m.size(); ++j) {
    require_on_beam(model, positions_m[j], "interpolate_deflection");
    row.setZero();
    add_deflection_row(model, positions_m[j], row);
    deflection(static_cast<Eigen::Index>(j)) = row.dot(dofs);
  }
  return deflection;
}

Eigen::MatrixXd deflection_basis_matrix(const BeamModel& model,
                                        const std::vector<double>& positions_m) {
  // Built by columns (contiguous), one per position, then transposed.
  Eigen::MatrixXd columns =
      Eigen::MatrixXd::Zero(model.free_dofs(), static_cast<Eigen::Index>(positions_m.size()));
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    require_on_beam(model, positions_m[i], "deflection_basis_matrix");
    add_deflection_row(model, positions_m[i], columns.col(static_cast<Eigen::Index>(i)));
  }
  return columns.transpose();
}

}  // namespace beamlqr::fem
