#include "beamlqr/analytic/feedback_kernel.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"

namespace beamlqr::analytic {
namespace {

struct SplitWeight {
  double full;
  double regular;
};

// The weights of the state and control terms, alpha = q_pos / (c gamma^(0 or 1)) = 1 / c on
// the position and beta = 1 / c on the velocity (modal_riccati_gains with R = c).
struct CostScales {
  double alpha;
  double beta;
};

// w_n and r_n = w_n - w_inf of one mode. Each difference is rewritten as a quotient
// (sqrt(1 + e) - 1 = e / (sqrt(1 + e) + 1)), so r_n keeps full relative accuracy even when it
// is 1e-26 (gamma ~ 1e26 at n = 10^6).
SplitWeight split_weight(FeedbackKernel kernel, CostWeighting cost, double control_weight,
                         double gamma) {
  const double inverse_gamma = 1.0 / gamma;
  switch (kernel) {
    case FeedbackKernel::Paper: {
      const double beta = paper_velocity_gain(gamma);
      return {beta, inverse_gamma / (beta + 1.0)};
    }
    case FeedbackKernel::Green:
      return {inverse_gamma, inverse_gamma};
    case FeedbackKernel::Velocity:
    case FeedbackKernel::Position:
      break;
  }
  const ModalRiccatiGains gains = modal_riccati_gains(gamma, cost, control_weight);
  const CostScales w{1.0 / control_weight, 1.0 / control_weight};
  if (cost == CostWeighting::State) {
    // w_inf = sqrt(beta) for the velocity gain, 0 for the position gain:
    // p22 - sqrt(beta) = 2 p12 / (p22 + sqrt(beta)).
    if (kernel == FeedbackKernel::Position) return {gains.p12, gains.p12};
    return {gains.p22, 2.0 * gains.p12 / (gains.p22 + std::sqrt(w.beta))};
  }
  // Energy: p12 = alpha / (1 + s) with s = sqrt(1 + alpha/gamma), so
  // p12 - alpha/2 = -alpha (alpha/gamma) / (2 (1 + s)^2), and
  // p22 - sqrt(alpha + beta) = 2 (p12 - alpha/2) / (p22 + sqrt(alpha + beta)).
  const double ratio = w.alpha * inverse_gamma;
  const double s = std::sqrt(1.0 + ratio);
  const double p12_minus_half = -w.alpha * ratio / (2.0 * (1.0 + s) * (1.0 + s));
  if (kernel == FeedbackKernel::Position) return {gains.p12, p12_minus_half};
  return {gains.p22, 2.0 * p12_minus_half / (gains.p22 + std::sqrt(w.alpha + w.beta))};
}

double delta_weight(FeedbackKernel kernel, CostWeighting cost, double control_weight) {
  const double alpha = 1.0 / control_weight;
  const double beta = 1.0 / control_weight;
  switch (kernel) {
    case FeedbackKernel::Paper:
      return 1.0;
    case FeedbackKernel::Velocity:
      return cost == CostWeighting::State ? std::sqrt(beta) : std::sqrt(alpha + beta);
    case FeedbackKernel::Position:
      return cost == CostWeighting::State ? 0.0 : alpha / 2.0;
    case FeedbackKernel::Green:
      break;
  }
  return 0.0;
}

// lim gamma r_n (series in 1/gamma of the regular weights above): 1/2 for the paper's
// sqrt(1 + 1/gamma) - 1; alpha/2 and alpha/(2 sqrt(beta)) for p12 and p22 - sqrt(beta) of the
// state cost; -alpha^2/8 and -alpha^2/(8 sqrt(alpha + beta)) for p12 - alpha/2 and
// p22 - sqrt(alpha + beta) of the energy cost.
double green_coefficient(FeedbackKernel kernel, CostWeighting cost, double control_weight) {
  if (kernel == FeedbackKernel::Green) return 1.0;
  if (kernel == FeedbackKernel::Paper) return 0.5;
  const double alpha = 1.0 / control_weight;
  const double beta = 1.0 / control_weight;
  if (cost == CostWeighting::State)
    return kernel == FeedbackKernel::Position ? alpha / 2.0 : alpha / (2.0 * std::sqrt(beta));
  const double energy = -alpha * alpha / 8.0;
  return kernel == FeedbackKernel::Position ? energy : energy / std::sqrt(alpha + beta);
}

}  // namespace

const char* to_string(FeedbackKernel kernel) noexcept {
  switch (kernel) {
    case FeedbackKernel::Paper:
      return "paper";
    case FeedbackKernel::Velocity:
      return "velocity";
    case FeedbackKernel::Position:
      return "position";
    case FeedbackKernel::Green:
      break;
  }
  return "green";
}

FeedbackKernel parse_feedback_kernel(const std::string& text) {
  return parse_name(text, kFeedbackKernels, "kernel");
}

ModalKernelWeights feedback_kernel_weights(FeedbackKernel kernel, int ntr, CostWeighting cost,
                                           ModeNormalization normalization, double control_weight) {
  require(ntr >= 1, "feedback_kernel_weights: ntr must be >= 1, got " + std::to_string(ntr));
  require(std::isfinite(control_weight) && control_weight > 0.0,
          "feedback_kernel_weights: the control weight c must be finite and positive, got " +
              std::to_string(control_weight));
  require(normalization != ModeNormalization::UnitMaximum,
          "feedback_kernel_weights: the unit-max normalization applies to the finite element "
          "beam only (expected 'mass' or 'paper')");
  constexpr std::int64_t kVectors = 3;  // weights, regular weights, the roots
  require_allocation("feedback_kernel_weights: " + std::to_string(ntr) + " modes (3 vectors)",
                     ByteCount::doubles(kVectors * ntr));
  ModalKernelWeights result;
  result.delta_weight = delta_weight(kernel, cost, control_weight);
  result.green_coefficient = green_coefficient(kernel, cost, control_weight);
  result.weights.resize(ntr);
  result.regular_weights.resize(ntr);
  const std::vector<double> roots = clamped_clamped_roots(ntr);
  for (int i = 0; i < ntr; ++i) {
    const double k2 = roots[i] * roots[i];
    const double gamma = k2 * k2;
    const SplitWeight split = split_weight(kernel, cost, control_weight, gamma);
    // Paper normalisation: ||h_n||^2 = 1 / (1 + 1/gamma), and the kernel weight is w_n/||h_n||^2.
    const double scale = normalization == ModeNormalization::Paper ? 1.0 + 1.0 / gamma : 1.0;
    result.weights(i) = split.full * scale;
    result.regular_weights(i) = split.regular * scale;
  }
  return result;
}

Eigen::MatrixXd clamped_clamped_mode_table(const Eigen::Ref<const Eigen::VectorXd>& points, int ntr,
                                           ModeNormalization normalization) {
  require(ntr >= 1, "clamped_clamped_mode_table: ntr must be >= 1, got " + std::to_string(ntr));
  for (Eigen::Index i = 0; i < points.size(); ++i)
    require(
        points(i) >= 0.0 && points(i) <= 1.0,
        "clamped_clamped_mode_table: points must lie in [0, 1], got " + std::to_string(points(i)));
  require_allocation("clamped_clamped_mode_table: " + std::to_string(points.size()) + " points x " +
                         std::to_string(ntr) + " modes (doubles)",
                     ByteCount::dense_matrix(points.size(), ntr));
  Eigen::MatrixXd table(points.size(), ntr);
  for (int n = 1; n <= ntr; ++n) {
    const ClampedClampedMode mode(n, normalization);
    for (Eigen::Index i = 0; i < points.size(); ++i) table(i, n - 1) = mode.value(points(i));
  }
  return table;
}

Eigen::MatrixXd modal_kernel_matrix(const Eigen::Ref<const Eigen::MatrixXd>& row_modes,
                                    const Eigen::Ref<const Eigen::MatrixXd>& column_modes,
                                    const Eigen::Ref<const Eigen::VectorXd>& weights) {
  require(row_modes.cols() == weights.size() && column_modes.cols() == weights.size(),
          "modal_kernel_matrix: both mode tables need one column per weight, got " +
              std::to_string(row_modes.cols()) + " and " + std::to_string(column_modes.cols()) +
              " columns for " + std::to_string(weights.size()) + " weights");
  // The result, and T_x diag(w), which Eigen evaluates before the matrix product.
  require_allocation("modal_kernel_matrix: a " + std::to_string(row_modes.rows()) + " x " +
                         std::to_string(column_modes.rows()) + " kernel from " +
                         std::to_string(weights.size()) + " modes (doubles)",
                     ByteCount::dense_matrix(row_modes.rows(), column_modes.rows()) +
                         ByteCount::dense_matrix(row_modes.rows(), weights.size()));
  return row_modes * weights.asDiagonal() * column_modes.transpose();
}

}  // namespace beamlqr::analytic
