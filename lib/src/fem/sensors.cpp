#include "beamlqr/fem/sensors.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"
#include "beamlqr/fem/boundary_condition.hpp"
#include "beamlqr/fem/hermite_element.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_state_space.hpp"
#include "element_point.hpp"

namespace beamlqr::fem {
namespace {

using detail::exact_text;

void require_on_beam(const BeamModel& model, double x, const std::string& function) {
  require(std::isfinite(x) && x >= 0.0 && x <= model.parameters().length,
          function + ": position must be in [0, L] = [0, " + exact_text(model.parameters().length) +
              "] m, got " + exact_text(x));
}

void require_intensity(double value, const std::string& what) {
  require(std::isfinite(value) && value > 0.0,
          what + " must be finite and > 0, got " + exact_text(value));
}

void require_shapes(const BeamModel& model, const ModalModel& modal, const std::string& function) {
  require(modal.shapes.rows() == model.free_dofs() && modal.shapes.cols() > 0,
          function + ": the modal shapes must have " + std::to_string(model.free_dofs()) +
              " rows (the model's free DOFs) and at least one column, got " +
              std::to_string(modal.shapes.rows()) + " x " + std::to_string(modal.shapes.cols()));
}

// Whether the support at x (an end of the beam) holds w (`deflection`) or w' there.
bool held_at(const BeamModel& model, double x, bool deflection) {
  const EndSupports supports = end_supports(model.boundary_condition());
  const auto holds = [deflection](EndSupport support) {
    const EndConstraints constraints = end_constraints(support);
    return deflection ? constraints.deflection : constraints.slope;
  };
  return (x == 0.0 && holds(supports.left)) ||
         (x == model.parameters().length && holds(supports.right));
}

// psi'(x)^T on the free DOFs (removed DOFs dropped).
Eigen::RowVectorXd slope_row(const BeamModel& model, double x) {
  const detail::ElementPoint point = detail::locate(model, x);
  const Eigen::Vector4d slopes =
      hermite_shape_slopes(point.xi, model.parameters().element_length());
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(model.free_dofs());
  for (int local = 0; local < 4; ++local) {
    const int free = model.free_index(2 * point.element + local);
    if (free >= 0) row(free) += slopes(local);
  }
  return row;
}

// Symmetric positive definite to working precision: a Cholesky pivot below p eps max |V| is
// taken as numerically singular (as solve_care's test of R).
bool positive_definite(const Eigen::MatrixXd& V) {
  const Eigen::LLT<Eigen::MatrixXd> cholesky(V);
  if (cholesky.info() != Eigen::Success) return false;
  const double smallest_pivot = cholesky.matrixLLT().diagonal().array().square().minCoeff();
  return smallest_pivot > static_cast<double>(V.rows()) * std::numeric_limits<double>::epsilon() *
                              V.cwiseAbs().maxCoeff();
}

}  // namespace

const char* to_string(SensorQuantity quantity) noexcept {
  switch (quantity) {
    case SensorQuantity::Displacement:
      return "displacement";
    case SensorQuantity::Slope:
      return "slope";
    case SensorQuantity::Velocity:
      return "velocity";
  }
  return "unknown";
}

SensorQuantity parse_sensor_quantity(const std::string& text) {
  return parse_name(text, kSensorQuantities, "sensor quantity");
}

Eigen::MatrixXd point_sensor_matrix(const BeamModel& model, SensorQuantity quantity,
                                    const std::vector<double>& positions_m) {
  const std::string function = "point_sensor_matrix";
  const bool reads_slope = quantity == SensorQuantity::Slope;
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    const double x = positions_m[i];
    require_on_beam(model, x, function);
    require(!held_at(model, x, !reads_slope),
            function + ": a " + to_string(quantity) + " sensor at " + exact_text(x) +
                " m, a supported end of the " + to_string(model.boundary_condition()) +
                " beam, reads zero identically");
    require(std::find(positions_m.begin(), positions_m.begin() + static_cast<std::ptrdiff_t>(i),
                      x) == positions_m.begin() + static_cast<std::ptrdiff_t>(i),
            function + ": repeated " + to_string(quantity) + " sensor position " + exact_text(x) +
                " m");
  }
  if (!reads_slope) return deflection_basis_matrix(model, positions_m);
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(positions_m.size()), model.free_dofs());
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    rows.row(static_cast<Eigen::Index>(i)) = slope_row(model, positions_m[i]);
  }
  return rows;
}

Eigen::RowVectorXd patch_sensor_row(const BeamModel& model, double start_m, double end_m) {
  const std::string function = "patch_sensor_row";
  require_on_beam(model, start_m, function);
  require_on_beam(model, end_m, function);
  require(start_m < end_m, function + ": a patch needs start < end, got [" + exact_text(start_m) +
                               ", " + exact_text(end_m) + "] m");
  require(!(held_at(model, start_m, false) && held_at(model, end_m, false)),
          function + ": a patch from " + exact_text(start_m) + " to " + exact_text(end_m) +
              " m spans the " + to_string(model.boundary_condition()) +
              " beam between two clamped ends and reads zero identically");
  // int_{x1}^{x2} w'' dx = w'(x2) - w'(x1) (the Hermite interpolant is C1).
  return slope_row(model, end_m) - slope_row(model, start_m);
}

SensorOutput sensor_output(const BeamModel& model, const ModalModel& modal,
                           const SensorLayout& layout) {
  const std::string function = "sensor_output";
  require_shapes(model, modal, function);
  const Eigen::Index points = static_cast<Eigen::Index>(layout.points.size());
  const Eigen::Index p = points + static_cast<Eigen::Index>(layout.patches.size());
  require(p > 0, function + ": the layout has no sensor");
  const Eigen::Index m = modal.shapes.cols();
  SensorOutput output;
  output.C = Eigen::MatrixXd::Zero(p, 2 * m);
  Eigen::VectorXd intensities(p);
  for (Eigen::Index i = 0; i < points; ++i) {
    const PointSensor& sensor = layout.points[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < i; ++j) {
      const PointSensor& other = layout.points[static_cast<std::size_t>(j)];
      require(!(other.quantity == sensor.quantity && other.position_m == sensor.position_m),
              function + ": repeated " + to_string(sensor.quantity) + " sensor at " +
                  exact_text(sensor.position_m) + " m (points " + std::to_string(j) + " and " +
                  std::to_string(i) + ")");
    }
    const Eigen::MatrixXd row = point_sensor_matrix(model, sensor.quantity, {sensor.position_m});
    const Eigen::Index half = sensor.quantity == SensorQuantity::Velocity ? m : 0;
    output.C.block(i, half, 1, m) = row * modal.shapes;
    intensities(i) = sensor.noise_intensity;
  }
  for (std::size_t k = 0; k < layout.patches.size(); ++k) {
    const PatchSensor& patch = layout.patches[k];
    for (std::size_t j = 0; j < k; ++j) {
      require(
          !(layout.patches[j].start_m == patch.start_m && layout.patches[j].end_m == patch.end_m),
          function + ": repeated patch [" + exact_text(patch.start_m) + ", " +
              exact_text(patch.end_m) + "] m (patches " + std::to_string(j) + " and " +
              std::to_string(k) + ")");
    }
    const Eigen::Index i = points + static_cast<Eigen::Index>(k);
    output.C.block(i, 0, 1, m) = patch_sensor_row(model, patch.start_m, patch.end_m) * modal.shapes;
    intensities(i) = patch.noise_intensity;
  }
  if (layout.noise_covariance.size() == 0) {
    for (Eigen::Index i = 0; i < p; ++i) {
      require_intensity(intensities(i),
                        function + ": the noise intensity of sensor " + std::to_string(i));
    }
    output.V = intensities.asDiagonal();
    return output;
  }
  const Eigen::MatrixXd& V = layout.noise_covariance;
  require(V.rows() == p && V.cols() == p,
          function + ": noise_covariance must be " + std::to_string(p) + " x " + std::to_string(p) +
              " (one row per sensor), got " + std::to_string(V.rows()) + " x " +
              std::to_string(V.cols()));
  require(V.allFinite(), function + ": noise_covariance has non-finite entries");
  // Symmetric data formed in floating point are symmetric to a few ulps times the order.
  const double asymmetry_tolerance = 4.0 * static_cast<double>(p + 4) *
                                     std::numeric_limits<double>::epsilon() *
                                     V.cwiseAbs().maxCoeff();
  require((V - V.transpose()).cwiseAbs().maxCoeff() <= asymmetry_tolerance,
          function + ": noise_covariance is not symmetric");
  require(positive_definite(V),
          function +
              ": noise_covariance (the sensor noise intensity V) is singular or not "
              "positive definite");
  output.V = (V + V.transpose()) / 2.0;
  return output;
}

SensorOutput sensing_field(const BeamModel& model, const ModalModel& modal, SensorQuantity quantity,
                           double noise_intensity) {
  const std::string function = "sensing_field";
  require_shapes(model, modal, function);
  require(quantity != SensorQuantity::Slope,
          function + ": a sensing field reads displacement or velocity, not slope");
  require_intensity(noise_intensity, function + ": noise_intensity");
  const Eigen::MatrixXd mass = Eigen::MatrixXd(model.mass());
  const Eigen::Index m = modal.shapes.cols(), n = model.free_dofs();
  SensorOutput output;
  output.C = Eigen::MatrixXd::Zero(n, 2 * m);
  output.C.block(0, quantity == SensorQuantity::Velocity ? m : 0, n, m) = mass * modal.shapes;
  output.V = noise_intensity * mass;
  return output;
}

ProcessNoise point_disturbances(const BeamModel& model, const ModalModel& modal,
                                const std::vector<double>& positions_m,
                                const std::vector<double>& intensities) {
  const std::string function = "point_disturbances";
  require_shapes(model, modal, function);
  require(!positions_m.empty(), function + ": no disturbance position");
  require(positions_m.size() == intensities.size(),
          function + ": " + std::to_string(positions_m.size()) + " positions but " +
              std::to_string(intensities.size()) + " intensities");
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    require_intensity(intensities[i],
                      function + ": the intensity of disturbance " + std::to_string(i));
    require(std::find(positions_m.begin(), positions_m.begin() + static_cast<std::ptrdiff_t>(i),
                      positions_m[i]) == positions_m.begin() + static_cast<std::ptrdiff_t>(i),
            function + ": repeated disturbance position " + exact_text(positions_m[i]) + " m");
  }
  ProcessNoise noise;
  noise.G = modal_state_space(modal, point_force_matrix(model, positions_m)).B;
  noise.W = Eigen::Map<const Eigen::VectorXd>(intensities.data(),
                                              static_cast<Eigen::Index>(intensities.size()))
                .asDiagonal();
  return noise;
}

ProcessNoise force_noise_field(const BeamModel& model, const ModalModel& modal, double intensity) {
  const std::string function = "force_noise_field";
  require_shapes(model, modal, function);
  require_intensity(intensity, function + ": intensity");
  ProcessNoise noise;
  noise.G = modal_state_space(modal, distributed_actuator_matrix(model)).B;
  noise.W = intensity * Eigen::MatrixXd(model.mass());
  return noise;
}

}  // namespace beamlqr::fem
