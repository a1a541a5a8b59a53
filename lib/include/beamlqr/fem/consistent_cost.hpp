#pragma once
/// @file
/// The consistent (Galerkin) discretisation of a quadratic PDE cost on the Hermite beam, for
/// a control field u(x) = sum u_j psi_j(x) in the same basis as the deflection.
///
/// A control field is a force per unit mass (m/s^2): rho A w_tt + EI w_xxxx = rho A u.
/// Derivation: papers/lqr-decentralization/derivations/consistent-cost.md.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <string>

#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/beam_parameters.hpp"

namespace beamlqr::fem {

/// Weights a, b, c of a consistent field cost (see FieldCost); all finite, a, b >= 0, c > 0,
/// a + b > 0.
struct FieldCostWeights {
  double displacement = 1.0;  ///< a, on w (L2) or on w_xx (Energy)
  double velocity = 1.0;      ///< b, on w_t
  double control = 1.0;       ///< c, on the control field u
};

/// The PDE cost J = int_0^inf int_0^L (...) dx dt that is discretised.
enum class FieldCost {
  L2,     ///< rho A (a w^2 + b w_t^2 + c u^2)
  Energy  ///< a EI w_xx^2 + b rho A w_t^2 + c rho A u^2 (the energy norm of the state)
};

/// Every FieldCost in declaration order: the one list its names are built from.
inline constexpr std::array<FieldCost, 2> kFieldCosts = {FieldCost::L2, FieldCost::Energy};

/// "l2" or "energy".
[[nodiscard]] const char* to_string(FieldCost cost) noexcept;

/// Parses "l2" or "energy". @throws std::invalid_argument naming the text.
[[nodiscard]] FieldCost parse_field_cost(const std::string& text);

/// Nodal matrices of a consistent cost, free DOFs x free DOFs:
/// J = int (q^T Q_q q + q_t^T Q_v q_t + u^T R u) dt.
struct NodalCost {
  Eigen::SparseMatrix<double> displacement;  ///< Q_q: a M (L2) or a K (Energy)
  Eigen::SparseMatrix<double> velocity;      ///< Q_v = b M
  Eigen::SparseMatrix<double> control;       ///< R = c M on the control-field coefficients u
};

/// The Galerkin discretisation of `cost`: with w = sum q_j psi_j and M = rho A G, K the
/// consistent matrices of the model (G the L2 Gram matrix of the Hermite basis),
/// int rho A w^2 = q^T M q and int EI w_xx^2 = q^T K q exactly (derivation, Sections 1-2).
/// In mass-normalised modes the L2 cost with (a, b) = (1, 0.01) is the paper's
/// Q = diag(I, 0.01 I).
/// @throws std::invalid_argument on weights that are not finite, a or b < 0, a + b = 0, or
///         c <= 0 (naming the function and the values).
[[nodiscard]] NodalCost consistent_cost(const BeamModel& model, FieldCost cost,
                                        const FieldCostWeights& weights);

/// L_u of a control field: the nodal load of u = sum u_j psi_j is M u, so L_u = M (dense,
/// free DOFs x free DOFs; units kg on deflection rows, kg m on slope rows).
[[nodiscard]] Eigen::MatrixXd control_field_input_matrix(const BeamModel& model);

/// c M^-1: the weight on nodal loads f = M u (a force and a torque at every free node) that
/// gives the same cost int rho A c u^2 dx = u^T (c M) u = f^T (c M^-1) f (derivation,
/// Section 4). Computed by a banded Cholesky factorization of M and solves M X = I column by
/// column, backward stable whatever the diagonal scaling of M (its deflection and slope DOFs
/// differ by h^2), then scaled by c and symmetrised exactly; no explicit inverse is formed.
/// @throws std::invalid_argument unless control_weight is finite and > 0.
/// @throws beamlqr::NumericalError if the Cholesky factorization of M fails.
[[nodiscard]] Eigen::MatrixXd nodal_load_control_weight(const BeamModel& model,
                                                        double control_weight);

/// The normalised beam of the analytic module (w_tt = -w_xxxx + u) in SI form: L = 1 m,
/// b = h = 1 m, rho = 1 kg/m^3, E = 12 Pa, so that EI = rho A = 1 exactly, no damping, with
/// `elements` elements. Its FEM eigenvalues omega_i^2 approximate the analytic k_i^4.
/// @throws std::invalid_argument unless elements is in [1, 2^24] (BeamParameters::validate).
[[nodiscard]] BeamParameters normalized_beam_parameters(int elements);

}  // namespace beamlqr::fem
