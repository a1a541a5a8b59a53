#include "beamlqr/fem/modal_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::fem {
namespace {

// Index of the largest |w| among the deflection DOFs of `shape` (the first on ties).
Eigen::Index largest_deflection(const BeamModel& model,
                                const Eigen::Ref<const Eigen::VectorXd>& shape) {
  const std::vector<int>& global = model.free_dof_indices();
  const auto is_deflection = [&global](Eigen::Index i) {
    return global[static_cast<std::size_t>(i)] % 2 == 0;  // odd global DOFs are slopes
  };
  double largest = 0.0;
  for (Eigen::Index i = 0; i < shape.size(); ++i)
    if (is_deflection(i)) largest = std::max(largest, std::abs(shape(i)));
  // Symmetric and antisymmetric modes of the uniform beam have their largest |w| at mirror
  // nodes, equal up to the eigenvector's rounding (~1e-12 relative): the leftmost entry
  // within 1e-6 of the largest decides, so that the sign - and with it the paper's modal
  // initial condition - does not depend on how the BLAS rounds.
  constexpr double kTieTolerance = 1e-6;
  for (Eigen::Index i = 0; i < shape.size(); ++i)
    if (is_deflection(i) && largest > 0.0 && std::abs(shape(i)) >= (1.0 - kTieTolerance) * largest)
      return i;
  return -1;
}

}  // namespace

ByteCount modal_model_bytes(Eigen::Index dofs, Eigen::Index modes) {
  constexpr std::uint64_t kSquareMatrices = 4;  // K, its Cholesky factor, C, the eigenvectors
  constexpr std::int64_t kVectors = 4;          // eigenvalues, diagonal, subdiagonal, Householder
  return kSquareMatrices * ByteCount::dense_matrix(dofs, dofs) +
         ByteCount::dense_matrix(dofs, modes) + ByteCount::doubles(kVectors * dofs) +
         ByteCount::doubles(3 * modes);  // frequencies, modal masses, damping ratios
}

ModalModel compute_modal_model(const BeamModel& model, const ModalOptions& options) {
  const Eigen::Index n = model.free_dofs();
  require(options.modes == -1 || (options.modes >= 1 && options.modes <= n),
          "compute_modal_model: modes must be -1 (all) or in [1, " + std::to_string(n) + "], got " +
              std::to_string(options.modes));
  require(options.normalization != ModeNormalization::Paper,
          "compute_modal_model: the paper normalization applies to the analytic modes only "
          "(expected 'mass' or 'unit-max')");
  const Eigen::Index kept = options.modes == -1 ? n : options.modes;
  require_allocation(
      "compute_modal_model: " + std::to_string(kept) + " modes of " + std::to_string(n) +
          " DOFs (" + std::to_string(model.parameters().elements) + " elements; dense " +
          std::to_string(n) + " x " + std::to_string(n) + " generalized eigenproblem)",
      modal_model_bytes(n, kept));

  // M phi = mu K phi with K = L L^T becomes C y = mu y, C = L^{-1} M L^{-T}, phi = L^{-T} y.
  const Eigen::MatrixXd stiffness = Eigen::MatrixXd(model.stiffness());
  const Eigen::LLT<Eigen::MatrixXd> cholesky(stiffness);
  if (cholesky.info() != Eigen::Success)
    throw NumericalError("compute_modal_model: the stiffness matrix is not positive definite");
  Eigen::MatrixXd reduced = Eigen::MatrixXd(model.mass());
  cholesky.matrixL().solveInPlace(reduced);              // L^{-1} M
  cholesky.matrixL().solveInPlace(reduced.transpose());  // L^{-1} M L^{-T}
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(reduced);
  if (eigen.info() != Eigen::Success)
    throw NumericalError("compute_modal_model: the symmetric eigensolver did not converge");

  // mu ascending = omega descending: the lowest modes are the last columns.
  ModalModel modal;
  modal.frequencies.resize(kept);
  modal.shapes.resize(n, kept);
  modal.modal_mass.resize(kept);
  modal.damping_ratios = Eigen::VectorXd::Constant(kept, model.parameters().damping_ratio);
  for (Eigen::Index i = 0; i < kept; ++i) {
    const Eigen::Index column = n - 1 - i;
    const double mu = eigen.eigenvalues()(column);
    if (!(mu > 0.0))
      throw NumericalError("compute_modal_model: non-positive eigenvalue 1/omega^2 = " +
                           std::to_string(mu) + " of mode " + std::to_string(i + 1));
    modal.frequencies(i) = 1.0 / std::sqrt(mu);
    modal.shapes.col(i) = eigen.eigenvectors().col(column);
  }
  cholesky.matrixU().solveInPlace(modal.shapes);  // phi = L^{-T} y

  for (Eigen::Index i = 0; i < kept; ++i) {
    Eigen::Ref<Eigen::VectorXd> shape = modal.shapes.col(i);
    const Eigen::Index peak = largest_deflection(model, shape);
    require(peak >= 0 && shape(peak) != 0.0,
            "compute_modal_model: mode " + std::to_string(i + 1) +
                " has no nodal deflection to sign or scale it by (too few elements)");
    if (options.normalization == ModeNormalization::UnitMaximum) {
      shape /= shape(peak);  // a division: the peak becomes exactly +1
      modal.modal_mass(i) = shape.dot(model.mass() * shape);
    } else {
      const double sign = shape(peak) < 0.0 ? -1.0 : 1.0;
      shape *= sign / std::sqrt(shape.dot(model.mass() * shape));
      modal.modal_mass(i) = 1.0;
    }
  }
  return modal;
}

Eigen::VectorXd frequency_rounding_bound(const BeamModel& model, const ModalModel& modal) {
  require(modal.shapes.rows() == model.free_dofs(),
          "frequency_rounding_bound: the shapes have " + std::to_string(modal.shapes.rows()) +
              " rows, the model " + std::to_string(model.free_dofs()) + " free DOFs");
  const Eigen::SparseMatrix<double> absolute_stiffness = model.stiffness().cwiseAbs();
  Eigen::VectorXd bound(modal.shapes.cols());
  for (Eigen::Index i = 0; i < modal.shapes.cols(); ++i) {
    const Eigen::VectorXd shape = modal.shapes.col(i);
    const Eigen::VectorXd magnitude = shape.cwiseAbs();
    bound(i) = std::numeric_limits<double>::epsilon() *
               magnitude.dot(absolute_stiffness * magnitude) /
               (2.0 * shape.dot(model.stiffness() * shape));
  }
  return bound;
}

double modal_assurance_criterion(const Eigen::Ref<const Eigen::VectorXd>& a,
                                 const Eigen::Ref<const Eigen::VectorXd>& b) {
  require(a.size() == b.size() && a.size() > 0,
          "modal_assurance_criterion: vectors must be non-empty and of one size, got " +
              std::to_string(a.size()) + " and " + std::to_string(b.size()));
  const double a_norm = a.stableNorm();  // no overflow or underflow of the squares
  const double b_norm = b.stableNorm();
  require(a_norm > 0.0 && b_norm > 0.0, "modal_assurance_criterion: zero vector");
  // Normalise first: (a^T b)^2 itself could overflow or underflow.
  const double cosine = (a / a_norm).dot(b / b_norm);
  return std::min(1.0, cosine * cosine);
}

}  // namespace beamlqr::fem
