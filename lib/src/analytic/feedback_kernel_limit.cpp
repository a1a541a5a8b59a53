#include "beamlqr/analytic/feedback_kernel_limit.hpp"

#include <algorithm>
#include <string>

#include "beamlqr/analytic/green_function.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::analytic {

FeedbackKernelLimit feedback_kernel_limit(FeedbackKernel kernel, CostWeighting cost,
                                          double control_weight, double x0,
                                          const Eigen::Ref<const Eigen::VectorXd>& points,
                                          int ntr) {
  require(kernel == FeedbackKernel::Velocity || kernel == FeedbackKernel::Position,
          std::string("feedback_kernel_limit: the kernel must be velocity or position, got ") +
              to_string(kernel));
  require(x0 >= 0.0 && x0 <= 1.0,
          "feedback_kernel_limit: x0 must lie in [0, 1], got " + std::to_string(x0));
  // The table of every point, and the weights (3 ntr), roots, remainder and h_n(x0).
  constexpr std::int64_t kModalVectors = 6;
  require_allocation("feedback_kernel_limit: " + std::to_string(points.size()) + " points x " +
                         std::to_string(std::max(ntr, 0)) + " modes (doubles)",
                     ByteCount::dense_matrix(points.size(), std::max(ntr, 0)) +
                         ByteCount::doubles(kModalVectors * std::max(ntr, 0) + points.size()));
  const ModalKernelWeights weights =
      feedback_kernel_weights(kernel, ntr, cost, ModeNormalization::MassNormalized, control_weight);
  const double c = weights.green_coefficient;

  // Weights of K_reg - c G: r_n - c / gamma_n. Each term's rounding is ~ eps c / gamma_n, so
  // the sum carries an absolute error ~ eps |c| G, the level of the closed form itself.
  const std::vector<double> roots = clamped_clamped_roots(ntr);
  Eigen::VectorXd remainder(ntr);
  for (int i = 0; i < ntr; ++i) {
    const double k2 = roots[static_cast<std::size_t>(i)] * roots[static_cast<std::size_t>(i)];
    remainder(i) = weights.regular_weights(i) - c / (k2 * k2);
  }

  const Eigen::MatrixXd at_x0 = clamped_clamped_mode_table(Eigen::VectorXd::Constant(1, x0), ntr);
  const Eigen::MatrixXd table = clamped_clamped_mode_table(points, ntr);
  FeedbackKernelLimit limit;
  limit.delta_weight = weights.delta_weight;
  limit.regular = table * remainder.cwiseProduct(at_x0.row(0).transpose());
  for (Eigen::Index i = 0; i < points.size(); ++i)
    limit.regular(i) += c * clamped_clamped_green_function(x0, points(i));
  return limit;
}

}  // namespace beamlqr::analytic
