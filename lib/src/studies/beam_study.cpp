#include "beamlqr/studies/beam_study.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_state_space.hpp"

namespace beamlqr::studies {
namespace {

// Paper Section 3.4: initial modal displacements of the first 15 modes.
constexpr Eigen::Index kExcitedModes = 15;
constexpr double kInitialModalDisplacement = 1e-5;

double weight_or_default(const std::optional<double>& weight, double scenario_default,
                         const char* name) {
  if (!weight) return scenario_default;
  require(std::isfinite(*weight) && *weight > 0.0, std::string("make_beam_study: ") + name +
                                                       " must be finite and positive, got " +
                                                       std::to_string(*weight));
  return *weight;
}

}  // namespace

BeamStudy make_beam_study(const BeamStudyOptions& options) {
  options.parameters.validate();
  const bool distributed = options.scenario == LqrScenario::Distributed;
  const double velocity_weight =
      weight_or_default(options.velocity_weight, distributed ? 0.01 : 0.1, "velocity weight");
  const double input_weight =
      weight_or_default(options.input_weight, distributed ? 0.01 : 0.1, "input weight");
  fem::BeamModel model(options.parameters);
  fem::ModalOptions modal_options;
  modal_options.normalization = options.normalization;
  fem::ModalModel modal = fem::compute_modal_model(model, modal_options);
  std::vector<double> positions;
  Eigen::MatrixXd nodal_input;
  if (distributed) {
    nodal_input = fem::distributed_actuator_matrix(model);
  } else {
    require(!options.actuator_fractions.empty(), "make_beam_study: no actuator positions");
    for (const double fraction : options.actuator_fractions) {
      require(std::isfinite(fraction) && fraction > 0.0 && fraction < 1.0,
              "make_beam_study: actuator position must be strictly inside (0, 1) L, got " +
                  std::to_string(fraction));
      positions.push_back(fraction * options.parameters.length);
    }
    nodal_input = fem::point_force_matrix(model, positions);
  }
  fem::ModalStateSpace state_space = fem::modal_state_space(modal, nodal_input);
  const Eigen::Index modes = modal.frequencies.size();
  LqrProblem problem;
  problem.A = std::move(state_space.A);
  problem.B = std::move(state_space.B);
  Eigen::VectorXd state_weights(2 * modes);
  state_weights << Eigen::VectorXd::Ones(modes), Eigen::VectorXd::Constant(modes, velocity_weight);
  problem.Q = state_weights.asDiagonal();
  problem.R = input_weight * Eigen::MatrixXd::Identity(problem.B.cols(), problem.B.cols());
  problem.x0 = Eigen::VectorXd::Zero(2 * modes);
  problem.x0.head(std::min(kExcitedModes, modes)).setConstant(kInitialModalDisplacement);
  return BeamStudy{std::move(model), std::move(modal), std::move(nodal_input), std::move(positions),
                   std::move(problem)};
}

}  // namespace beamlqr::studies
