#include "beamlqr/fem/feedback_kernel.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/loads.hpp"

namespace beamlqr::fem {
namespace {

void require_square(const BeamModel& model, const Eigen::Ref<const Eigen::MatrixXd>& matrix,
                    const char* function, const char* name) {
  const Eigen::Index n = model.free_dofs();
  require(matrix.rows() == n && matrix.cols() == n,
          std::string(function) + ": " + name + " must be " + std::to_string(n) + " x " +
              std::to_string(n) + " (the free DOFs), got " + std::to_string(matrix.rows()) + " x " +
              std::to_string(matrix.cols()));
  require(matrix.allFinite(), std::string(function) + ": " + name + " has non-finite entries");
}

// rho A X M^-1 = (M^-1 (rho A X^T))^T by the Cholesky factor of M (M symmetric).
Eigen::MatrixXd right_divide_by_mass(const BeamModel& model, const Eigen::MatrixXd& X) {
  const Eigen::LLT<Eigen::MatrixXd> factor(Eigen::MatrixXd(model.mass()));
  if (factor.info() != Eigen::Success)
    throw NumericalError(
        "fem_feedback_kernel: the mass matrix is not numerically positive "
        "definite (Cholesky failed)");
  return factor.solve(model.parameters().mass_per_length() * X.transpose()).transpose();
}

// tr(A K) for symmetric sparse K: sum over K's nonzeros of A_ji K_ij.
double trace_with_stiffness(const BeamModel& model, const Eigen::MatrixXd& A) {
  double trace = 0.0;
  const Eigen::SparseMatrix<double>& K = model.stiffness();
  for (int j = 0; j < K.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it)
      trace += A(it.col(), it.row()) * it.value();
  return trace;
}

}  // namespace

Eigen::MatrixXd discrete_identity_coefficients(const BeamModel& model) {
  const Eigen::Index n = model.free_dofs();
  return right_divide_by_mass(model, Eigen::MatrixXd::Identity(n, n));
}

FemFeedbackKernel fem_feedback_kernel(const BeamModel& model,
                                      const Eigen::Ref<const Eigen::MatrixXd>& gain) {
  require_square(model, gain, "fem_feedback_kernel", "the gain block");
  FemFeedbackKernel kernel;
  kernel.coefficients = right_divide_by_mass(model, gain);
  const double identity_trace = trace_with_stiffness(model, discrete_identity_coefficients(model));
  kernel.fitted_delta_weight = trace_with_stiffness(model, kernel.coefficients) / identity_trace;
  return kernel;
}

Eigen::MatrixXd regular_kernel_coefficients(const BeamModel& model,
                                            const Eigen::Ref<const Eigen::MatrixXd>& gain,
                                            double delta_weight) {
  require_square(model, gain, "regular_kernel_coefficients", "the gain block");
  require(std::isfinite(delta_weight),
          "regular_kernel_coefficients: the delta weight must be finite, got " +
              std::to_string(delta_weight));
  Eigen::MatrixXd shifted = gain;
  shifted.diagonal().array() -= delta_weight;
  return right_divide_by_mass(model, shifted);
}

Eigen::MatrixXd evaluate_fem_kernel(const BeamModel& model,
                                    const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                    const std::vector<double>& rows_m,
                                    const std::vector<double>& columns_m) {
  require_square(model, coefficients, "evaluate_fem_kernel", "the coefficients");
  return deflection_basis_matrix(model, rows_m) * coefficients *
         deflection_basis_matrix(model, columns_m).transpose();
}

}  // namespace beamlqr::fem
