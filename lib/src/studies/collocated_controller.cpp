#include "beamlqr/studies/collocated_controller.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::studies {

Eigen::VectorXd inherited_collocated_gains(
    const Eigen::Ref<const Eigen::MatrixXd>& nodal_velocity_gain,
    const Eigen::Ref<const Eigen::MatrixXd>& load_matrix) {
  require(nodal_velocity_gain.rows() == load_matrix.cols() &&
              nodal_velocity_gain.cols() == load_matrix.rows() && load_matrix.size() > 0,
          "inherited_collocated_gains: F_2 must be inputs x DOFs = " +
              std::to_string(load_matrix.cols()) + " x " + std::to_string(load_matrix.rows()) +
              ", got " + std::to_string(nodal_velocity_gain.rows()) + " x " +
              std::to_string(nodal_velocity_gain.cols()));
  Eigen::VectorXd gains(load_matrix.cols());
  for (Eigen::Index i = 0; i < gains.size(); ++i) {
    const double load_norm_squared = load_matrix.col(i).squaredNorm();
    require(load_norm_squared > 0.0,
            "inherited_collocated_gains: load vector " + std::to_string(i) + " is zero");
    gains(i) = nodal_velocity_gain.row(i).dot(load_matrix.col(i)) / load_norm_squared;
  }
  return gains;
}

Eigen::MatrixXd collocated_modal_gain(const Eigen::Ref<const Eigen::VectorXd>& gains,
                                      const Eigen::Ref<const Eigen::MatrixXd>& load_matrix,
                                      const fem::ModalModel& modal) {
  require(gains.size() == load_matrix.cols() && load_matrix.rows() == modal.shapes.rows(),
          "collocated_modal_gain: need one gain per load column and load rows = shape rows (" +
              std::to_string(modal.shapes.rows()) + "), got " + std::to_string(gains.size()) +
              " gains for a " + std::to_string(load_matrix.rows()) + " x " +
              std::to_string(load_matrix.cols()) + " load matrix");
  const Eigen::Index modes = modal.shapes.cols();
  Eigen::MatrixXd gain = Eigen::MatrixXd::Zero(gains.size(), 2 * modes);
  gain.rightCols(modes) = gains.asDiagonal() * (load_matrix.transpose() * modal.shapes);
  return gain;
}

GainScaleSearch gain_scale_search(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                  const Eigen::Ref<const Eigen::MatrixXd>& B,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                  const Eigen::Ref<const Eigen::MatrixXd>& R,
                                  const Eigen::Ref<const Eigen::MatrixXd>& gain,
                                  const Eigen::Ref<const Eigen::VectorXd>& x0, double min_scale,
                                  double max_scale, int grid_points, double relative_tolerance) {
  require(min_scale > 0.0 && max_scale > min_scale && std::isfinite(max_scale),
          "gain_scale_search: need 0 < min_scale < max_scale, got " + std::to_string(min_scale) +
              ", " + std::to_string(max_scale));
  require(grid_points >= 3,
          "gain_scale_search: grid_points must be >= 3, got " + std::to_string(grid_points));
  require(relative_tolerance > 0.0, "gain_scale_search: relative_tolerance must be > 0, got " +
                                        std::to_string(relative_tolerance));
  GainScaleSearch search;
  auto cost = [&](double log_scale) {
    ++search.evaluations;
    const Eigen::MatrixXd scaled = std::exp(log_scale) * gain;
    return control::static_gain_cost(A, B, Q, R, scaled, x0).J;
  };
  const double log_min = std::log(min_scale), log_max = std::log(max_scale);
  const double log_step = (log_max - log_min) / (grid_points - 1);
  int best = 0;
  for (int k = 0; k < grid_points; ++k) {
    const double log_scale = k + 1 == grid_points ? log_max : log_min + k * log_step;
    search.scales.push_back(std::exp(log_scale));
    search.costs.push_back(cost(log_scale));
    if (search.costs.back() < search.costs[static_cast<std::size_t>(best)]) best = k;
  }
  // Golden section on [grid(best - 1), grid(best + 1)] in log s (clipped at the ends).
  double low = log_min + std::max(best - 1, 0) * log_step;
  double high = std::min(log_min + (best + 1) * log_step, log_max);
  const double inverse_golden = (std::sqrt(5.0) - 1.0) / 2.0;
  double left = high - inverse_golden * (high - low), right = low + inverse_golden * (high - low);
  double cost_left = cost(left), cost_right = cost(right);
  // A bracket of width tol in log s is a relative width of ~tol in s.
  while (high - low > relative_tolerance) {
    if (cost_left <= cost_right) {
      high = right;
      right = left;
      cost_right = cost_left;
      left = high - inverse_golden * (high - low);
      cost_left = cost(left);
    } else {
      low = left;
      left = right;
      cost_left = cost_right;
      right = low + inverse_golden * (high - low);
      cost_right = cost(right);
    }
  }
  search.best_scale = search.scales[static_cast<std::size_t>(best)];
  search.best_cost = search.costs[static_cast<std::size_t>(best)];
  const double refined = cost_left <= cost_right ? left : right;
  const double refined_cost = std::min(cost_left, cost_right);
  if (refined_cost < search.best_cost) {
    search.best_scale = std::exp(refined);
    search.best_cost = refined_cost;
  }
  return search;
}

}  // namespace beamlqr::studies
