#include "beamlqr/studies/lqr_scenario.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "beamlqr/core/error.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/fem/modal_state_space.hpp"

namespace beamlqr::studies {
namespace {

// Paper Section 3.4: initial modal displacements of the first 15 modes.
constexpr Eigen::Index kExcitedModes = 15;
constexpr double kInitialModalDisplacement = 1e-5;

}  // namespace

const char* to_string(LqrScenario scenario) noexcept {
  switch (scenario) {
    case LqrScenario::Distributed:
      return "distributed";
    case LqrScenario::Point:
      return "point";
  }
  return "unknown";
}

LqrScenario parse_lqr_scenario(const std::string& text) {
  if (text == "distributed") return LqrScenario::Distributed;
  if (text == "point") return LqrScenario::Point;
  throw std::invalid_argument("unknown LQR scenario '" + text +
                              "' (expected 'distributed' or 'point')");
}

LqrProblem make_lqr_problem(LqrScenario scenario, const fem::BeamParameters& parameters) {
  parameters.validate();
  const fem::BeamModel model(parameters);
  const fem::ModalModel modal = fem::compute_modal_model(model);
  const double length = parameters.length;
  const Eigen::MatrixXd nodal_input =
      scenario == LqrScenario::Distributed
          ? fem::distributed_actuator_matrix(model)
          : fem::point_force_matrix(model, {length / 3.0, length / 2.0, 2.0 * length / 3.0});
  const double velocity_weight = scenario == LqrScenario::Distributed ? 0.01 : 0.1;
  const double input_weight = scenario == LqrScenario::Distributed ? 0.01 : 0.1;
  fem::ModalStateSpace state_space = fem::modal_state_space(modal, nodal_input);
  LqrProblem problem;
  const Eigen::Index modes = modal.frequencies.size();
  problem.A = std::move(state_space.A);
  problem.B = std::move(state_space.B);
  Eigen::VectorXd state_weights(2 * modes);
  state_weights << Eigen::VectorXd::Ones(modes), Eigen::VectorXd::Constant(modes, velocity_weight);
  problem.Q = state_weights.asDiagonal();
  problem.R = input_weight * Eigen::MatrixXd::Identity(problem.B.cols(), problem.B.cols());
  problem.x0 = Eigen::VectorXd::Zero(2 * modes);
  problem.x0.head(std::min(kExcitedModes, modes)).setConstant(kInitialModalDisplacement);
  return problem;
}

}  // namespace beamlqr::studies
