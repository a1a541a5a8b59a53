#include "kernel_study_support.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

#include "beamlqr/fem/stiffness_factor.hpp"
#include "proven_solution.hpp"

namespace beamlqr::studies::detail {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::string exact_text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

std::vector<double> grid_with_point(int count, double x0) {
  std::vector<double> points;
  for (int i = 0; i < count; ++i) points.push_back(static_cast<double>(i) / (count - 1));
  if (std::find(points.begin(), points.end(), x0) == points.end()) {
    points.push_back(x0);
    std::sort(points.begin(), points.end());
  }
  return points;
}

Eigen::VectorXd as_vector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

control::StructuralSystem control_field_system(const fem::BeamModel& model) {
  control::StructuralSystem system;
  system.mass = Eigen::MatrixXd(model.mass());
  system.stiffness = Eigen::MatrixXd(model.stiffness());
  system.input = fem::control_field_input_matrix(model);
  // K = B^T B: the low frequencies to eps omega_max / omega instead of eps (omega_max / omega)^2.
  system.stiffness_factor = Eigen::MatrixXd(fem::stiffness_factor(model));
  return system;
}

control::StructuralCost control_field_cost(const fem::BeamModel& model, fem::FieldCost cost,
                                           const fem::FieldCostWeights& weights) {
  const fem::NodalCost nodal = fem::consistent_cost(model, cost, weights);
  control::StructuralCost nodal_cost{Eigen::MatrixXd(nodal.displacement),
                                     Eigen::MatrixXd(nodal.velocity),
                                     Eigen::MatrixXd(nodal.control), Eigen::MatrixXd()};
  if (cost == fem::FieldCost::Energy)  // Q_q = a K = (sqrt(a) B)^T (sqrt(a) B)
    nodal_cost.displacement_factor =
        std::sqrt(weights.displacement) * Eigen::MatrixXd(fem::stiffness_factor(model));
  return nodal_cost;
}

control::StructuralLqrResult control_field_lqr(const fem::BeamModel& model, fem::FieldCost cost,
                                               const fem::FieldCostWeights& weights) {
  control::StructuralLqrResult result = control::structural_lqr(
      control_field_system(model), control_field_cost(model, cost, weights));
  require_proven(result.care, "control-field LQR");
  return result;
}

}  // namespace beamlqr::studies::detail
