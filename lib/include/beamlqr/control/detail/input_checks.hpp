#pragma once
/// @file
/// Detail interface of the control module (not a stable API; shared with the distributed module):
/// input checks shared by the control module's entry points.

#include <Eigen/Dense>
#include <limits>
#include <string>

#include "beamlqr/control/detail/text.hpp"
#include "beamlqr/core/error.hpp"

namespace beamlqr::control::detail {

/// "rows x cols", for messages.
inline std::string size_text(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

/// The largest max |M - M^T| of a symmetric n x n matrix M with max |M| = scale formed in
/// floating point (as C^T C or from symmetric data): a few ulps times its order,
/// 4 (n + 4) eps scale. The one symmetry rule of the Riccati and Lyapunov solvers.
[[nodiscard]] inline double symmetry_tolerance(Eigen::Index n, double scale) {
  return 4.0 * static_cast<double>(n + 4) * std::numeric_limits<double>::epsilon() * scale;
}

/// Throws std::invalid_argument ("function: name is not symmetric (...)") unless M is
/// symmetric to working precision. A matrix formed as C^T C or from symmetric data in
/// floating point is symmetric to a few ulps times its order, 4 (n + 4) eps max |M|;
/// anything larger is a genuinely non-symmetric input.
inline void require_symmetric(const std::string& function, const std::string& name,
                              const Eigen::Ref<const Eigen::MatrixXd>& M) {
  const double scale = M.cwiseAbs().maxCoeff();
  const double asymmetry = (M - M.transpose()).cwiseAbs().maxCoeff();
  require(asymmetry <= symmetry_tolerance(M.rows(), scale),
          function + ": " + name + " is not symmetric (max |M - M^T| = " + to_text(asymmetry) +
              ", max |M| = " + to_text(scale) + ")");
}

/// Whether the Cholesky factorization `cholesky` of the symmetric n x n matrix M shows M
/// positive definite to working precision: LLT succeeds on matrices that are definite only
/// to rounding, so a pivot below n eps max |M| is taken as numerically singular.
inline bool positive_definite(const Eigen::LLT<Eigen::MatrixXd>& cholesky,
                              const Eigen::Ref<const Eigen::MatrixXd>& M) {
  if (cholesky.info() != Eigen::Success) return false;
  const double scale = M.cwiseAbs().maxCoeff();
  const double smallest_pivot = cholesky.matrixLLT().diagonal().array().square().minCoeff();
  return smallest_pivot >
         static_cast<double>(M.rows()) * std::numeric_limits<double>::epsilon() * scale;
}

/// Throws std::invalid_argument naming `function` unless the iteration options of a Riccati
/// solver are usable: at least one step, no negative refinement count or target.
inline void require_iteration_options(const std::string& function, int max_iterations,
                                      int max_refinement_steps, double refinement_target) {
  require(max_iterations >= 1, function + ": options.max_iterations must be >= 1, got " +
                                   std::to_string(max_iterations));
  require(max_refinement_steps >= 0, function +
                                         ": options.max_refinement_steps must be >= 0, got " +
                                         std::to_string(max_refinement_steps));
  require(refinement_target >= 0.0,
          function + ": options.refinement_target must be >= 0, got " + to_text(refinement_target));
}

}  // namespace beamlqr::control::detail
