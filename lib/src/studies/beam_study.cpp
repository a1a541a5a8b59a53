#include "beamlqr/studies/beam_study.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/overloaded.hpp"
#include "beamlqr/fem/consistent_cost.hpp"
#include "beamlqr/fem/modal_state_space.hpp"
#include "beamlqr/studies/nodal_gains.hpp"

namespace beamlqr::studies {
namespace {

// Paper Section 3.4: initial modal displacements of the first 15 modes.
constexpr Eigen::Index kExcitedModes = 15;
constexpr double kInitialModalDisplacement = 1e-5;

double weight_or_default(const std::optional<double>& weight, double layout_default,
                         const char* name) {
  if (!weight) return layout_default;
  require(std::isfinite(*weight) && *weight > 0.0, std::string("make_beam_study: ") + name +
                                                       " must be finite and positive, got " +
                                                       std::to_string(*weight));
  return *weight;
}

fem::ModeNormalization normalization_of(const StudyCost& cost) {
  return std::visit(
      Overloaded{[](const ModalWeightCost& paper) { return paper.normalization; },
                 [](const FieldCostSpec&) { return fem::ModeNormalization::MassNormalized; }},
      cost);
}

// The paper's default w and r of a layout: 0.01 (eq. 43) or, for point forces, 0.1 (eq. 45).
double paper_default_weight(const ActuatorLayout& layout) {
  return std::visit(
      Overloaded{[](const NodalLoads&) { return 0.01; }, [](const ControlField&) { return 0.01; },
                 [](const PointForces&) { return 0.1; }},
      layout);
}

// Paper eqs. 43 and 45: Q = diag(I, w I), R = r I, with the layout's default weights.
void set_modal_weights(const ModalWeightCost& cost, const ActuatorLayout& layout,
                       LqrProblem& problem) {
  const double layout_default = paper_default_weight(layout);
  const double w = weight_or_default(cost.velocity_weight, layout_default, "velocity weight");
  const double r = weight_or_default(cost.input_weight, layout_default, "input weight");
  const Eigen::Index modes = problem.A.rows() / 2;
  Eigen::VectorXd state_weights(2 * modes);
  state_weights << Eigen::VectorXd::Ones(modes), Eigen::VectorXd::Constant(modes, w);
  problem.Q = state_weights.asDiagonal();
  problem.R = r * Eigen::MatrixXd::Identity(problem.B.cols(), problem.B.cols());
}

// Q = blockdiag(Phi^T Q_q Phi, Phi^T Q_v Phi), R = c M (field) or c M^-1 (nodal loads)
// (derivations/consistent-cost.md).
void set_field_weights(const FieldCostSpec& spec, const fem::BeamModel& model,
                       const fem::ModalModel& modal, const ActuatorLayout& layout,
                       LqrProblem& problem) {
  // The input weight of each layout: c M of the field itself, or c M^-1 of nodal loads.
  const bool control_field = std::visit(
      Overloaded{[](const NodalLoads&) { return false; }, [](const ControlField&) { return true; },
                 [&](const PointForces&) -> bool {
                   throw std::invalid_argument(
                       std::string("make_beam_study: the ") + fem::to_string(spec.kind) +
                       " cost weighs the field integral of u^2, which point forces do not have "
                       "(use the paper's cost)");
                 }},
      layout);
  const fem::NodalCost nodal = fem::consistent_cost(model, spec.kind, spec.weights);
  const Eigen::MatrixXd& phi = modal.shapes;
  const Eigen::Index modes = phi.cols();
  problem.Q = Eigen::MatrixXd::Zero(2 * modes, 2 * modes);
  problem.Q.topLeftCorner(modes, modes) = phi.transpose() * (nodal.displacement * phi);
  problem.Q.bottomRightCorner(modes, modes) = phi.transpose() * (nodal.velocity * phi);
  // Phi^T S Phi is symmetric in exact arithmetic; make it so in floating point.
  problem.Q = (0.5 * (problem.Q + problem.Q.transpose())).eval();
  problem.R = control_field ? Eigen::MatrixXd(nodal.control)
                            : fem::nodal_load_control_weight(model, spec.weights.control);
}

}  // namespace

BeamStudyOptions paper_study_options(const ActuatorLayout& layout) {
  BeamStudyOptions options;
  options.layout = layout;
  return options;
}

LqrProblem make_lqr_problem(const ActuatorLayout& layout, const fem::BeamParameters& parameters) {
  BeamStudyOptions options = paper_study_options(layout);
  options.parameters = parameters;
  return make_beam_study(options).problem;
}

BeamStudy make_beam_study(const BeamStudyOptions& options) {
  options.parameters.validate();
  fem::BeamModel model(options.parameters, options.boundary_condition);
  fem::ModalOptions modal_options;
  modal_options.normalization = normalization_of(options.cost);
  fem::ModalModel modal = fem::compute_modal_model(model, modal_options);
  if (options.damping) {
    require(options.parameters.damping_ratio == 0.0,
            "make_beam_study: damping given both as the damping model " +
                to_string(*options.damping) + " and as parameters.damping_ratio = " +
                std::to_string(options.parameters.damping_ratio) + " (set the ratio to 0)");
    options.damping->validate();
    for (Eigen::Index i = 0; i < modal.frequencies.size(); ++i)
      modal.damping_ratios(i) =
          options.damping->modal_coefficient(modal.frequencies(i)) / (2.0 * modal.frequencies(i));
  }
  std::vector<double> positions = actuator_positions_m(model, options.layout);
  Eigen::MatrixXd nodal_input = nodal_input_matrix(model, options.layout);
  fem::ModalStateSpace state_space = fem::modal_state_space(modal, nodal_input);
  LqrProblem problem;
  problem.A = std::move(state_space.A);
  problem.B = std::move(state_space.B);
  std::visit(Overloaded{[&](const ModalWeightCost& cost) {
                          set_modal_weights(cost, options.layout, problem);
                        },
                        [&](const FieldCostSpec& spec) {
                          set_field_weights(spec, model, modal, options.layout, problem);
                        }},
             options.cost);
  const Eigen::Index modes = modal.frequencies.size();
  problem.x0 = Eigen::VectorXd::Zero(2 * modes);
  problem.x0.head(std::min(kExcitedModes, modes)).setConstant(kInitialModalDisplacement);
  return BeamStudy{std::move(model),       std::move(modal),     options.layout,    options.cost,
                   std::move(nodal_input), std::move(positions), std::move(problem)};
}

Eigen::VectorXd input_node_positions(const BeamStudy& study) {
  const auto at_free_dofs = [&] { return free_dof_node_positions(study.model); };
  return std::visit(
      Overloaded{[&](const NodalLoads&) { return at_free_dofs(); },
                 [&](const ControlField&) { return at_free_dofs(); },
                 [&](const PointForces&) -> Eigen::VectorXd {
                   return Eigen::Map<const Eigen::VectorXd>(
                              study.actuator_positions_m.data(),
                              static_cast<Eigen::Index>(study.actuator_positions_m.size())) /
                          study.model.parameters().element_length();
                 }},
      study.layout);
}

}  // namespace beamlqr::studies
