#pragma once
/// @file
/// Natural frequencies and mode shapes of the finite element beam.

#include <Eigen/Core>

#include "beamlqr/core/mode_normalization.hpp"
#include "beamlqr/fem/beam_model.hpp"

namespace beamlqr::fem {

/// Scaling of each mode shape phi_i: MassNormalized or UnitMaximum (Paper is the analytic
/// beam's only).
using beamlqr::ModeNormalization;

struct ModalOptions {
  int modes = -1;  ///< number of lowest modes kept, 1..free DOFs; -1 keeps all
  ModeNormalization normalization = ModeNormalization::MassNormalized;
};

/// The modal model of eqs. 33-35: (K - omega_i^2 M) phi_i = 0.
struct ModalModel {
  Eigen::VectorXd frequencies;     ///< omega_i, rad/s, ascending
  Eigen::MatrixXd shapes;          ///< Phi, free DOFs x m
  Eigen::VectorXd modal_mass;      ///< diag(Phi^T M Phi): ones when mass-normalised
  Eigen::VectorXd damping_ratios;  ///< zeta_i (BeamParameters::damping_ratio for all)
};

/// Solves (K - omega^2 M) phi = 0 (paper eq. 33) for the lowest `options.modes` modes.
/// The pencil is solved as M phi = mu K phi, mu = 1/omega^2, by a Cholesky factor of K and a
/// dense symmetric eigensolver: the backward error eps mu_max = eps / omega_1^2 is then
/// relative to the *lowest* modes, which keep full relative accuracy; the M-Cholesky form
/// would give them eps omega_max^2 / omega_1^2 ~ 2 N_e^4 eps instead (the FEM validation tests
/// measure both). About 9 n^3 flops (Cholesky, tridiagonal reduction, QR). The price is paid
/// by the top of the mesh's
/// spectrum, relative error ~ n eps omega_i^2 / omega_1^2, where the discretisation error is
/// O(1) anyway. Each shape is renormalised from its computed phi^T M phi and signed so that
/// its largest |w| is positive - the leftmost one where mirror nodes tie (symmetric and
/// antisymmetric modes) - (UnitMaximum: divided by that entry, which becomes exactly 1).
/// Dense O(n^3): fine up to a few thousand DOFs.
/// @throws std::invalid_argument if a mode has no nodal deflection (one pinned-pinned element).
/// @throws std::invalid_argument unless options.modes is -1 or in 1..free DOFs, or if
///         options.normalization is Paper.
/// @throws beamlqr::AllocationError, before anything is allocated, if
///         modal_model_bytes(model.free_dofs(), m) exceeds beamlqr::allocation_limit().
/// @throws beamlqr::NumericalError if K is not positive definite or the eigensolver fails.
[[nodiscard]] ModalModel compute_modal_model(const BeamModel& model,
                                             const ModalOptions& options = {});

/// Peak memory of compute_modal_model on `dofs` free DOFs keeping `modes` (1..dofs) modes:
/// four dense dofs x dofs matrices (K, its Cholesky factor, L^-1 M L^-T, the eigenvectors of
/// Eigen's SelfAdjointEigenSolver), the dofs x modes shapes, and vectors of dofs entries (the
/// eigenvalues, the tridiagonal form and its Householder coefficients). The BeamModel itself
/// is not counted.
[[nodiscard]] ByteCount modal_model_bytes(Eigen::Index dofs, Eigen::Index modes);

/// Worst-case relative frequency change when every stiffness entry is perturbed by one unit
/// roundoff, |delta omega_i| / omega_i <= eps |phi_i|^T |K| |phi_i| / (2 phi_i^T K phi_i)
/// (first-order eigenvalue perturbation, Wilkinson 1965): the level below which a
/// discretisation error cannot be measured. Independent of the shapes' normalisation.
/// @throws std::invalid_argument if the shapes do not have model.free_dofs() rows.
[[nodiscard]] Eigen::VectorXd frequency_rounding_bound(const BeamModel& model,
                                                       const ModalModel& modal);

/// Modal assurance criterion MAC(a, b) = (a^T b)^2 / ((a^T a)(b^T b)) in [0, 1]: 1 when the
/// vectors are parallel (either sign), 0 when orthogonal (Allemang & Brown 1982).
/// @throws std::invalid_argument on different sizes, empty or zero vectors.
[[nodiscard]] double modal_assurance_criterion(const Eigen::Ref<const Eigen::VectorXd>& a,
                                               const Eigen::Ref<const Eigen::VectorXd>& b);

}  // namespace beamlqr::fem
