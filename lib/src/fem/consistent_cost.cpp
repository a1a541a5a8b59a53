// The consistent discretisation of the PDE cost: papers/lqr-decentralization/derivations/
// consistent-cost.md (cited below by section).
#include "beamlqr/fem/consistent_cost.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/name_table.hpp"

namespace beamlqr::fem {
namespace {

void require_valid_weights(const FieldCostWeights& weights, const char* function) {
  const double a = weights.displacement;
  const double b = weights.velocity;
  const double c = weights.control;
  const bool valid = std::isfinite(a) && std::isfinite(b) && std::isfinite(c) && a >= 0.0 &&
                     b >= 0.0 && a + b > 0.0 && c > 0.0;
  if (valid) return;
  std::ostringstream message;
  message.precision(17);
  message << function
          << ": the weights must be finite with displacement, velocity >= 0, displacement + "
             "velocity > 0 and control > 0, got displacement = "
          << a << ", velocity = " << b << ", control = " << c;
  throw std::invalid_argument(message.str());
}

}  // namespace

const char* to_string(FieldCost cost) noexcept { return cost == FieldCost::L2 ? "l2" : "energy"; }

FieldCost parse_field_cost(const std::string& text) {
  try {
    return parse_name(text, kFieldCosts, "field cost");
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("parse_field_cost: ") + error.what());
  }
}

// Sections 1-2: int rho A w^2 = q^T M q, int EI w_xx^2 = q^T K q, int rho A u^2 = u^T M u.
NodalCost consistent_cost(const BeamModel& model, FieldCost cost, const FieldCostWeights& weights) {
  require_valid_weights(weights, "consistent_cost");
  const Eigen::SparseMatrix<double>& mass = model.mass();
  NodalCost nodal;
  nodal.displacement = weights.displacement * (cost == FieldCost::L2 ? mass : model.stiffness());
  nodal.velocity = weights.velocity * mass;
  nodal.control = weights.control * mass;
  return nodal;
}

// Section 3: the Galerkin load of rho A u is int psi_i rho A u dx = (M u)_i.
Eigen::MatrixXd control_field_input_matrix(const BeamModel& model) {
  return Eigen::MatrixXd(model.mass());
}

// Section 4. The natural ordering keeps the Cholesky factor inside M's band (no fill-in).
Eigen::MatrixXd nodal_load_control_weight(const BeamModel& model, double control_weight) {
  if (!(std::isfinite(control_weight) && control_weight > 0.0)) {
    std::ostringstream message;
    message.precision(17);
    message << "nodal_load_control_weight: the control weight must be finite and > 0, got "
            << control_weight;
    throw std::invalid_argument(message.str());
  }
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>
      cholesky(model.mass());
  if (cholesky.info() != Eigen::Success) {
    throw NumericalError("nodal_load_control_weight: the Cholesky factorization of M failed");
  }
  const Eigen::Index n = model.free_dofs();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd inverse = cholesky.solve(identity);
  // The columns are solved independently: symmetrise the rounding away.
  return 0.5 * control_weight * (inverse + inverse.transpose());
}

BeamParameters normalized_beam_parameters(int elements) {
  BeamParameters parameters;
  parameters.length = 1.0;
  parameters.width = 1.0;
  parameters.thickness = 1.0;
  parameters.density = 1.0;
  parameters.youngs_modulus = 12.0;  // EI = E b h^3 / 12 = 1 exactly
  parameters.damping_ratio = 0.0;
  parameters.elements = elements;
  try {
    parameters.validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("normalized_beam_parameters: ") + error.what());
  }
  return parameters;
}

}  // namespace beamlqr::fem
