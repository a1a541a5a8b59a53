#include "beamlqr/studies/closed_loop_study.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/analysis/gain_locality.hpp"
#include "beamlqr/control/lqr.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/sim/control_law.hpp"
#include "beamlqr/sim/linear_propagation.hpp"
#include "beamlqr/sim/ode_integration.hpp"
#include "beamlqr/sim/response_metrics.hpp"
#include "beamlqr/studies/nodal_gains.hpp"

namespace beamlqr::studies {
namespace {

void check_gain(const LqrProblem& problem, const Eigen::Ref<const Eigen::MatrixXd>& gain,
                const char* function) {
  require(gain.rows() == problem.B.cols() && gain.cols() == problem.A.rows(),
          std::string(function) + ": gain must be " + std::to_string(problem.B.cols()) + " x " +
              std::to_string(problem.A.rows()) + ", got " + std::to_string(gain.rows()) + " x " +
              std::to_string(gain.cols()));
}

Eigen::VectorXd output_times(const ResponseOptions& options, const char* function) {
  require(std::isfinite(options.horizon_s) && options.horizon_s > 0.0,
          std::string(function) + ": horizon must be positive, got " +
              std::to_string(options.horizon_s));
  require(options.samples >= 2,
          std::string(function) + ": samples must be >= 2, got " + std::to_string(options.samples));
  return Eigen::VectorXd::LinSpaced(options.samples, 0.0, options.horizon_s);
}

// Deflection w at nodes 0..N_e (zero at supported DOFs) from the modal displacements.
Eigen::MatrixXd nodal_deflection_map(const BeamStudy& study) {
  const int elements = study.model.parameters().elements;
  Eigen::MatrixXd map = Eigen::MatrixXd::Zero(elements + 1, study.modal.shapes.cols());
  for (int node = 0; node <= elements; ++node) {
    const int index = study.model.free_index(2 * node);
    if (index >= 0) map.row(node) = study.modal.shapes.row(index);
  }
  return map;
}

// Energy, deflection, settling and effort of a trajectory whose inputs are known.
ClosedLoopResponse summarise(const BeamStudy& study, sim::Trajectory trajectory,
                             Eigen::MatrixXd inputs, const ResponseOptions& options) {
  const Eigen::Index modes = study.modal.shapes.cols();
  // 1/2 sum m_i (q_i'^2 + omega_i^2 q_i^2): the modal energy of sqrt(m_i)-scaled coordinates.
  Eigen::VectorXd root_mass(2 * modes);
  root_mass << study.modal.modal_mass.cwiseSqrt(), study.modal.modal_mass.cwiseSqrt();
  const Eigen::MatrixXd scaled = root_mass.asDiagonal() * trajectory.states;
  ClosedLoopResponse response;
  response.energy = sim::modal_energy(scaled, study.modal.frequencies);
  response.deflection = nodal_deflection_map(study) * trajectory.states.topRows(modes);
  response.settling_time_s =
      sim::settling_time(trajectory.times, response.energy, options.settling_fraction);
  response.peak_control_effort = inputs.size() > 0 ? inputs.cwiseAbs().maxCoeff() : 0.0;
  response.inputs = std::move(inputs);
  response.trajectory = std::move(trajectory);
  return response;
}

}  // namespace

ControllerPerformance controller_performance(const LqrProblem& problem,
                                             const Eigen::Ref<const Eigen::MatrixXd>& gain) {
  check_gain(problem, gain, "controller_performance");
  const control::StaticGainCost cost =
      control::static_gain_cost(problem.A, problem.B, problem.Q, problem.R, gain, problem.x0);
  ControllerPerformance performance;
  performance.stabilizing = cost.stabilizing;
  performance.J = cost.J;
  performance.lyapunov_relative_residual = cost.relative_residual;
  Eigen::Index slowest = 0;
  cost.closed_loop_poles.real().maxCoeff(&slowest);
  const std::complex<double> pole = cost.closed_loop_poles(slowest);
  performance.closed_loop_max_real = pole.real();
  performance.slowest_mode_frequency = std::abs(pole);
  performance.slowest_mode_damping = std::abs(pole) > 0.0 ? -pole.real() / std::abs(pole) : 0.0;
  return performance;
}

std::vector<ClosedLoopResponse> simulate_linear_responses(
    const BeamStudy& study, const Eigen::Ref<const Eigen::MatrixXd>& gain,
    const std::vector<ResponseOptions>& grids) {
  check_gain(study.problem, gain, "simulate_linear_response");
  std::vector<Eigen::VectorXd> times;
  for (const ResponseOptions& grid : grids)
    times.push_back(output_times(grid, "simulate_linear_response"));
  const sim::LinearPropagator propagator(study.problem.A - study.problem.B * gain);
  std::vector<ClosedLoopResponse> responses;
  for (std::size_t i = 0; i < grids.size(); ++i) {
    sim::Trajectory trajectory = propagator.propagate(study.problem.x0, times[i]);
    if (trajectory.info != ComputationInfo::Success) {
      throw NumericalError("simulate_linear_response: " + trajectory.message);
    }
    Eigen::MatrixXd inputs = -gain * trajectory.states;
    responses.push_back(summarise(study, std::move(trajectory), std::move(inputs), grids[i]));
  }
  return responses;
}

ClosedLoopResponse simulate_linear_response(const BeamStudy& study,
                                            const Eigen::Ref<const Eigen::MatrixXd>& gain,
                                            const ResponseOptions& options) {
  return std::move(simulate_linear_responses(study, gain, {options}).front());
}

ClosedLoopResponse simulate_ode_response(const BeamStudy& study,
                                         const Eigen::Ref<const Eigen::MatrixXd>& gain,
                                         const ResponseOptions& options, double saturation_limit,
                                         double absolute_tolerance, double relative_tolerance) {
  check_gain(study.problem, gain, "simulate_ode_response");
  require(saturation_limit > 0.0, "simulate_ode_response: saturation limit must be > 0, got " +
                                      std::to_string(saturation_limit));
  const Eigen::VectorXd times = output_times(options, "simulate_ode_response");
  const sim::ControlLaw law =
      std::isinf(saturation_limit)
          ? sim::linear_feedback(gain)
          : sim::saturated_linear_feedback(
                gain, Eigen::VectorXd::Constant(gain.rows(), saturation_limit));
  sim::OdeOptions ode_options;
  ode_options.method = sim::OdeMethod::RungeKuttaPrinceDormand8;
  ode_options.absolute_tolerance = absolute_tolerance;
  ode_options.relative_tolerance = relative_tolerance;
  sim::Trajectory trajectory = sim::integrate_ode(study.problem.A, study.problem.B, law,
                                                  study.problem.x0, times, ode_options);
  if (trajectory.info != ComputationInfo::Success) {
    throw NumericalError("simulate_ode_response: " + trajectory.message);
  }
  Eigen::MatrixXd inputs = sim::input_history(law, static_cast<int>(gain.rows()), trajectory);
  return summarise(study, std::move(trajectory), std::move(inputs), options);
}

std::vector<BandedGainResult> band_tradeoff(const BeamStudy& study,
                                            const Eigen::Ref<const Eigen::MatrixXd>& modal_gain,
                                            double lqr_cost, const std::vector<int>& half_widths) {
  check_gain(study.problem, modal_gain, "band_tradeoff");
  const NodalGains nodal = nodal_gains(modal_gain, study.modal, study.model.mass());
  const Eigen::VectorXd rows = input_node_positions(study);
  const Eigen::VectorXd columns = free_dof_node_positions(study.model);
  const analysis::GainLocality displacement(nodal.displacement, rows, columns);
  const analysis::GainLocality velocity(nodal.velocity, rows, columns);
  const double total = nodal.displacement.cwiseAbs().sum() + nodal.velocity.cwiseAbs().sum();
  std::vector<BandedGainResult> results;
  for (const int half_width : half_widths) {
    require(half_width >= 0,
            "band_tradeoff: half width must be >= 0, got " + std::to_string(half_width));
    NodalGains banded{displacement.banded(half_width), velocity.banded(half_width)};
    BandedGainResult result;
    result.half_width = half_width;
    result.performance =
        controller_performance(study.problem, modal_gain_from_nodal(banded, study.modal));
    result.cost_ratio = result.performance.J / lqr_cost;
    const auto performance_of = [&](const NodalGains& gains) {
      return controller_performance(study.problem, modal_gain_from_nodal(gains, study.modal));
    };
    const ControllerPerformance displacement_banded =
        performance_of({banded.displacement, nodal.velocity});
    const ControllerPerformance velocity_banded =
        performance_of({nodal.displacement, banded.velocity});
    result.displacement_banded_max_real = displacement_banded.closed_loop_max_real;
    result.velocity_banded_max_real = velocity_banded.closed_loop_max_real;
    result.displacement_banded_cost_ratio = displacement_banded.J / lqr_cost;
    result.velocity_banded_cost_ratio = velocity_banded.J / lqr_cost;
    result.kept_fraction =
        total > 0.0
            ? (banded.displacement.cwiseAbs().sum() + banded.velocity.cwiseAbs().sum()) / total
            : 1.0;
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace beamlqr::studies
