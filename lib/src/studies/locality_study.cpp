#include "beamlqr/studies/locality_study.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/core/overloaded.hpp"
#include "beamlqr/studies/collocated_controller.hpp"
#include "beamlqr/studies/nodal_gains.hpp"
#include "proven_solution.hpp"

namespace beamlqr::studies {
namespace {

void validate(const LocalityStudySpec& spec) {
  require(!spec.cases.empty(), "run_locality_study: no cases");
  require(!spec.elements.empty(), "run_locality_study: no meshes");
  for (const int elements : spec.elements)
    require(elements >= 2,
            "run_locality_study: a mesh needs >= 2 elements, got " + std::to_string(elements));
  for (const int k : spec.half_widths)
    require(k >= 0, "run_locality_study: half width must be >= 0, got " + std::to_string(k));
  require(std::isfinite(spec.damping_min_scale) && std::isfinite(spec.damping_max_scale) &&
              0.0 < spec.damping_min_scale && spec.damping_min_scale < spec.damping_max_scale &&
              spec.damping_grid_points >= 3 && spec.damping_relative_tolerance > 0.0,
          "run_locality_study: damping range needs 0 < min < max and >= 3 grid points, got [" +
              std::to_string(spec.damping_min_scale) + ", " +
              std::to_string(spec.damping_max_scale) + "] with " +
              std::to_string(spec.damping_grid_points));
}

// Decay rate from the poles, settling time and peak effort from the exact response.
ControllerSpeed controller_speed(const BeamStudy& study, const Eigen::MatrixXd& gain,
                                 const LocalityStudySpec& spec) {
  ControllerSpeed speed;
  speed.slowest_decay_rate = -controller_performance(study.problem, gain).closed_loop_max_real;
  const ClosedLoopResponse response = simulate_linear_response(study, gain, spec.response);
  speed.settling_time_s = response.settling_time_s;
  speed.peak_control_effort = response.peak_control_effort;
  return speed;
}

const LocalitySummary& named(const GainMaps& maps, const char* name) {
  for (const LocalitySummary& summary : maps.locality)
    if (summary.name == name) return summary;
  throw std::logic_error(std::string("run_locality_study: no gain map ") + name);
}

DecentralizedDamping decentralized_damping(const BeamStudy& study, const control::CareResult& lqr,
                                           double J_lqr, const LocalityStudySpec& spec) {
  const LqrProblem& problem = study.problem;
  const NodalGains rate_only{
      Eigen::MatrixXd::Zero(study.nodal_input.cols(), study.model.free_dofs()),
      decentralized_rate_gain(study)};
  const Eigen::MatrixXd unit = modal_gain_from_nodal(rate_only, study.modal);
  const Eigen::Index modes = study.modal.frequencies.size();
  const double reference = lqr.gain.rightCols(modes).norm() / unit.rightCols(modes).norm();  // c_0
  const Eigen::MatrixXd base = reference * unit;
  const GainScaleSearch search = gain_scale_search(
      problem.A, problem.B, problem.Q, problem.R, base, problem.x0, spec.damping_min_scale,
      spec.damping_max_scale, spec.damping_grid_points, spec.damping_relative_tolerance);
  DecentralizedDamping result;
  result.best_damping = search.best_scale * reference;
  result.cost_ratio = search.best_cost / J_lqr;
  result.closed_loop_max_real =
      controller_performance(problem, search.best_scale * base).closed_loop_max_real;
  result.speed = controller_speed(study, search.best_scale * base, spec);
  return result;
}

LocalityRow run_case(const LocalityCase& locality_case, int elements,
                     const LocalityStudySpec& spec) {
  BeamStudyOptions setup = locality_case.setup;
  setup.parameters.elements = elements;
  const BeamStudy study = make_beam_study(setup);
  const LqrProblem& problem = study.problem;
  const control::CareResult lqr =
      control::lqr(problem.A, problem.B, problem.Q, problem.R, spec.care);
  detail::require_proven(lqr, "locality study");
  LocalityRow row;
  row.case_name = locality_case.name;
  row.elements = elements;
  row.node_spacing_m = study.model.parameters().element_length();
  row.care_relative_residual = lqr.relative_residual;
  row.J_lqr = problem.x0.dot(lqr.P * problem.x0);
  row.lqr_speed = controller_speed(study, lqr.gain, spec);
  row.bands = band_tradeoff(study, lqr.gain, row.J_lqr, spec.half_widths);
  const NodalGains nodal = nodal_gains(lqr.gain, study.modal, study.model.mass());
  const GainMaps maps = gain_maps(study, nodal);
  row.displacement = named(maps, "f_1z");
  row.velocity = named(maps, "f_2z");
  const Eigen::MatrixXd& F1 = nodal.displacement;
  row.displacement_asymmetry = F1.rows() == F1.cols() ? (F1 - F1.transpose()).norm() / F1.norm()
                                                      : std::numeric_limits<double>::quiet_NaN();
  row.decentralized = decentralized_damping(study, lqr, row.J_lqr, spec);
  return row;
}

}  // namespace

std::vector<LocalityCase> default_locality_cases() {
  BeamStudyOptions paper_nodal = paper_study_options(NodalLoads{});
  BeamStudyOptions paper_point = paper_study_options(PointForces{});
  std::vector<LocalityCase> cases{{"paper/nodal", paper_nodal}, {"paper/point", paper_point}};
  for (const fem::FieldCost kind : {fem::FieldCost::L2, fem::FieldCost::Energy}) {
    FieldCostSpec cost;
    cost.kind = kind;
    for (const ActuatorLayout& layout :
         {ActuatorLayout{NodalLoads{}}, ActuatorLayout{ControlField{}}}) {
      BeamStudyOptions setup;
      setup.layout = layout;
      setup.cost = cost;
      cases.push_back({std::string(fem::to_string(kind)) + "/" + to_string(layout), setup});
    }
  }
  return cases;
}

Eigen::MatrixXd decentralized_rate_gain(const BeamStudy& study) {
  return std::visit(
      Overloaded{
          [&](const NodalLoads&) -> Eigen::MatrixXd { return Eigen::MatrixXd(study.model.mass()); },
          [&](const ControlField&) -> Eigen::MatrixXd {
            return Eigen::MatrixXd::Identity(study.model.free_dofs(), study.model.free_dofs());
          },
          [&](const PointForces&) -> Eigen::MatrixXd { return study.nodal_input.transpose(); }},
      study.layout);
}

std::vector<LocalityRow> run_locality_study(const LocalityStudySpec& spec) {
  validate(spec);
  std::vector<LocalityRow> rows;
  for (const LocalityCase& locality_case : spec.cases)
    for (const int elements : spec.elements)
      rows.push_back(run_case(locality_case, elements, spec));
  return rows;
}

}  // namespace beamlqr::studies
