// The locality law and matched performance as values, spec -> run -> result
// (beamlqr/studies/locality_law_study.hpp, decay_rate_calibration.hpp). Costs, initial states
// and laws are the library's text names ("l2", "equal-amplitude", "stiffness-damping"), as the
// `beamlqr law` subcommand writes them; damping models are DampingModel values.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/studies/decay_rate_calibration.hpp"
#include "beamlqr/studies/locality_law_study.hpp"
#include "bindings.hpp"
#include "option_names.hpp"
#include "study_bindings_common.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace beamlqr::python {
namespace {

using analytic::InitialStates;
using analytic::UniformLaw;
using studies::DecayRateCalibration;
using studies::DecayRateCalibrationSpec;
using studies::LawEvaluation;
using studies::LocalityLawPoint;
using studies::LocalityLawResult;
using studies::LocalityLawSpec;
using studies::LocalityThreshold;
using studies::MatchedLaw;

InitialStates parse_initial_states(const std::string& text) {
  return parse_named(text, "initial_states", analytic::kInitialStates);
}

std::vector<std::string> cost_names(const std::vector<fem::FieldCost>& costs) {
  std::vector<std::string> names;
  for (const fem::FieldCost cost : costs) names.emplace_back(fem::to_string(cost));
  return names;
}

std::vector<fem::FieldCost> parse_costs(const std::vector<std::string>& names) {
  std::vector<fem::FieldCost> costs;
  for (const std::string& name : names) costs.push_back(fem::parse_field_cost(name));
  return costs;
}

std::vector<std::string> initial_states_names(const std::vector<InitialStates>& states) {
  std::vector<std::string> names;
  for (const InitialStates value : states) names.emplace_back(analytic::to_string(value));
  return names;
}

std::vector<InitialStates> parse_initial_states_list(const std::vector<std::string>& names) {
  std::vector<InitialStates> states;
  for (const std::string& name : names) states.push_back(parse_initial_states(name));
  return states;
}

// The points as columns: the names and order of the `beamlqr law` subcommand's
// law_points.csv, with each prediction's J* added.
py::dict points_table(const LocalityLawResult& result) {
  const std::vector<LocalityLawPoint>& points = result.points;
  const auto n = static_cast<Eigen::Index>(points.size());
  const py::object numpy_array = py::module_::import("numpy").attr("array");
  py::dict table;
  const auto text_column = [&](const char* key, const auto& text) {
    py::list values;
    for (const LocalityLawPoint& p : points) values.append(py::str(text(p)));
    table[key] = numpy_array(values, "dtype"_a = "str");
  };
  const auto column = [&](const std::string& key, const auto& value) {
    Eigen::VectorXd values(n);
    for (Eigen::Index i = 0; i < n; ++i) values(i) = value(points[static_cast<std::size_t>(i)]);
    table[py::str(key)] = py::cast(std::move(values));
  };
  text_column("cost", [](const LocalityLawPoint& p) { return fem::to_string(p.cost); });
  text_column("damping", [](const LocalityLawPoint& p) { return to_string(p.damping); });
  text_column("initial_states",
              [](const LocalityLawPoint& p) { return analytic::to_string(p.initial_states); });
  column("lambda", [](const LocalityLawPoint& p) { return p.locality_number; });
  column("lambda_energy", [](const LocalityLawPoint& p) { return p.energy_locality_number; });
  column("control_weight", [](const LocalityLawPoint& p) { return p.control_weight; });
  column("width_m", [](const LocalityLawPoint& p) { return p.width_m; });
  py::array_t<int> elements(static_cast<py::ssize_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    elements.mutable_at(i) = points[static_cast<std::size_t>(i)].elements;
  table["elements"] = elements;
  const std::pair<const char*, LawEvaluation LocalityLawPoint::*> evaluations[] = {
      {"fem", &LocalityLawPoint::fem},
      {"refined", &LocalityLawPoint::refined},
      {"analytic", &LocalityLawPoint::analytic},
      {"infinite", &LocalityLawPoint::infinite}};
  for (const auto& [prefix, member] : evaluations) {
    const std::string name = prefix;
    const auto of = [member = member](const LocalityLawPoint& p) -> const LawEvaluation& {
      return p.*member;
    };
    column(name + "_damping_excess",
           [&](const LocalityLawPoint& p) { return of(p).damping_excess(); });
    column(name + "_stiffness_damping_excess",
           [&](const LocalityLawPoint& p) { return of(p).stiffness_damping_excess(); });
    column(name + "_damping_d",
           [&](const LocalityLawPoint& p) { return of(p).damping.velocity_gain; });
    column(name + "_stiffness_damping_d",
           [&](const LocalityLawPoint& p) { return of(p).stiffness_damping.velocity_gain; });
    column(name + "_stiffness_damping_k",
           [&](const LocalityLawPoint& p) { return of(p).stiffness_damping.position_gain; });
    column(name + "_optimal_cost", [&](const LocalityLawPoint& p) { return of(p).optimal_cost; });
  }
  column("optimal_decay_rate", [](const LocalityLawPoint& p) { return p.optimal_decay_rate; });
  column("damping_decay_rate", [](const LocalityLawPoint& p) { return p.damping_decay_rate; });
  column("stiffness_damping_decay_rate",
         [](const LocalityLawPoint& p) { return p.stiffness_damping_decay_rate; });
  column("analytic_optimal_decay_rate",
         [](const LocalityLawPoint& p) { return p.analytic_optimal_decay_rate; });
  return table;
}

constexpr const char* kLocalityLawSpecDoc =
    R"doc(What the locality-law sweep computes; the defaults are the C++ LocalityLawSpec's.

beam: Table 1 with damping_ratio 0 (damping is damping_models); locality_numbers: Lambda,
strictly ascending (33 points from 1 to 100); costs: 'l2' and 'energy'; damping_models: by
default (None) default_law_damping_models(beam); initial_states: 'equal-amplitude' (the
paper's x0) and 'equal-energy'; a, b the cost's weights per unit mass (SI); m excited modes;
thresholds of J / J* - 1 for Lambda*; target_decay_rate (1/s) for the matched comparison.)doc";

constexpr const char* kRunLocalityLawDoc =
    R"doc(Runs the locality-law sweep: J / J* - 1 of the best u = -d w_t and u = -(k w + d w_t) over Lambda.

For every cost x damping model x initial states x Lambda: the FEM beam (a mesh resolving the
width 3.27 L / Lambda and the mesh twice as fine), the analytic clamped-clamped modes and the
infinite beam's prediction; the Lambda* where each law crosses each threshold; and every
cost x damping model at matched performance. One dense eigenproblem per distinct mesh, then
closed forms per point. The `beamlqr law` subcommand writes this result.
Raises ValueError when spec.validate() does; beamlqr.NumericalError if a law search cannot
bracket its minimum.)doc";

constexpr const char* kCalibrateDecayRateDoc =
    R"doc(The largest control weight c whose LQR reaches the target slowest decay rate (matched performance).

A scan of Lambda from spec.min_locality_number to spec.max_locality_number (32 points per
decade) on the spec.elements mesh, every mode counted, then TOMS748 on log Lambda at the first
crossing. Raises ValueError on a target that is not finite and > 0, an empty or reversed
Lambda range, or as spec.law.validate(); beamlqr.NumericalError if no Lambda in the range
reaches the target, naming the best decay rate reached.)doc";

void bind_law_values(py::module_& module) {
  py::class_<UniformLaw>(module, "UniformLaw", "A uniform law u = -(k w + d w_t) and its cost J.")
      .def_readonly("position_gain", &UniformLaw::position_gain, "k (0 for u = -d w_t).")
      .def_readonly("velocity_gain", &UniformLaw::velocity_gain, "d.")
      .def_readonly("cost", &UniformLaw::cost, "J.");

  py::class_<LawEvaluation>(module, "LawEvaluation",
                            "J* and the best uniform laws of one set of modes.")
      .def_readonly("optimal_cost", &LawEvaluation::optimal_cost, "J*.")
      .def_readonly("damping", &LawEvaluation::damping, "The best u = -d w_t.")
      .def_readonly("stiffness_damping", &LawEvaluation::stiffness_damping,
                    "The best u = -(k w + d w_t), k >= 0.")
      .def_property_readonly("damping_excess", &LawEvaluation::damping_excess,
                             "J / J* - 1 of the best u = -d w_t.")
      .def_property_readonly("stiffness_damping_excess", &LawEvaluation::stiffness_damping_excess,
                             "J / J* - 1 of the best u = -(k w + d w_t).");

  py::class_<LocalityLawPoint>(module, "LocalityLawPoint",
                               "One cost x damping model x initial states x Lambda.")
      .def_property_readonly(
          "cost", [](const LocalityLawPoint& p) { return std::string(fem::to_string(p.cost)); },
          "'l2' or 'energy'.")
      .def_readonly("damping", &LocalityLawPoint::damping)
      .def_property_readonly(
          "initial_states",
          [](const LocalityLawPoint& p) {
            return std::string(analytic::to_string(p.initial_states));
          },
          "'equal-amplitude' or 'equal-energy'.")
      .def_readonly("locality_number", &LocalityLawPoint::locality_number, "Lambda.")
      .def_readonly("energy_locality_number", &LocalityLawPoint::energy_locality_number,
                    "Lambda_E = L (a/c)^(1/4) (rho A/EI)^(1/4).")
      .def_readonly("control_weight", &LocalityLawPoint::control_weight,
                    "c = a L^8 (rho A/EI)^2 / Lambda^8, SI.")
      .def_readonly("width_m", &LocalityLawPoint::width_m, "3.27 L / Lambda, m.")
      .def_readonly("elements", &LocalityLawPoint::elements,
                    "The FEM mesh; `refined` has twice as many.")
      .def_readonly("fem", &LocalityLawPoint::fem, "Gains in SI (k in 1/s^2, d in 1/s).")
      .def_readonly("refined", &LocalityLawPoint::refined, "The mesh twice as fine.")
      .def_readonly("analytic", &LocalityLawPoint::analytic,
                    "Clamped-beam modes; gains converted to SI.")
      .def_readonly("infinite", &LocalityLawPoint::infinite,
                    "The infinite beam's prediction; gains in SI.")
      .def_readonly("optimal_decay_rate", &LocalityLawPoint::optimal_decay_rate,
                    "The LQR's slowest decay rate on the FEM mesh, every mode, 1/s.")
      .def_readonly("damping_decay_rate", &LocalityLawPoint::damping_decay_rate,
                    "Of the best u = -d w_t, 1/s.")
      .def_readonly("stiffness_damping_decay_rate", &LocalityLawPoint::stiffness_damping_decay_rate,
                    "Of the best u = -(k w + d w_t), 1/s.")
      .def_readonly("analytic_optimal_decay_rate", &LocalityLawPoint::analytic_optimal_decay_rate,
                    "The LQR's over the first analytic_modes clamped-beam modes, 1/s.");

  py::class_<LocalityThreshold>(
      module, "LocalityThreshold",
      "Where J / J* - 1 of a law crosses a threshold: the near-optimal window [lower, upper] "
      "(upper is Lambda*; NaN where the sweep does not reach that end).")
      .def_property_readonly(
          "cost", [](const LocalityThreshold& t) { return std::string(fem::to_string(t.cost)); },
          "'l2' or 'energy'.")
      .def_readonly("damping", &LocalityThreshold::damping)
      .def_property_readonly(
          "initial_states",
          [](const LocalityThreshold& t) {
            return std::string(analytic::to_string(t.initial_states));
          },
          "'equal-amplitude' or 'equal-energy'.")
      .def_property_readonly(
          "law", [](const LocalityThreshold& t) { return std::string(studies::to_string(t.law)); },
          "'damping' (u = -d w_t) or 'stiffness-damping' (u = -(k w + d w_t)).")
      .def_readonly("threshold", &LocalityThreshold::threshold, "Of J / J* - 1.")
      .def_readonly("analytic_lower", &LocalityThreshold::analytic_lower)
      .def_readonly("analytic_upper", &LocalityThreshold::analytic_upper)
      .def_readonly("infinite_lower", &LocalityThreshold::infinite_lower)
      .def_readonly("infinite_upper", &LocalityThreshold::infinite_upper)
      .def_readonly("fem_lower", &LocalityThreshold::fem_lower,
                    "Interpolated in log Lambda and log excess between grid points.")
      .def_readonly("fem_upper", &LocalityThreshold::fem_upper);

  py::class_<MatchedLaw>(module, "MatchedLaw",
                         "One cost x damping model at the c whose LQR decays at the spec's "
                         "target rate (min_elements mesh, the paper's x0).")
      .def_property_readonly(
          "cost", [](const MatchedLaw& m) { return std::string(fem::to_string(m.cost)); },
          "'l2' or 'energy'.")
      .def_readonly("damping", &MatchedLaw::damping)
      .def_readonly("reachable", &MatchedLaw::reachable,
                    "False: no c reaches the target (the fields below are NaN).")
      .def_readonly("best_decay_rate", &MatchedLaw::best_decay_rate,
                    "When unreachable: the best the Lambda range reached, 1/s.")
      .def_readonly("control_weight", &MatchedLaw::control_weight, "c, SI.")
      .def_readonly("locality_number", &MatchedLaw::locality_number, "Lambda.")
      .def_readonly("law", &MatchedLaw::law, "J* and both uniform laws (paper's x0).")
      .def_readonly("equal_energy", &MatchedLaw::equal_energy,
                    "The same at the equal-energy covariance.")
      .def_readonly("optimal_decay_rate", &MatchedLaw::optimal_decay_rate,
                    "1/s (the target to 1e-6).")
      .def_readonly("damping_decay_rate", &MatchedLaw::damping_decay_rate,
                    "Of the best u = -d w_t, 1/s.")
      .def_readonly("optimal_settling_time", &MatchedLaw::optimal_settling_time,
                    "1 % energy settling time of the LQR, s.")
      .def_readonly("damping_settling_time", &MatchedLaw::damping_settling_time,
                    "Of the best u = -d w_t, s.")
      .def_readonly("optimal_peak_effort", &MatchedLaw::optimal_peak_effort,
                    "Peak sqrt(int u^2 dx / L) of the LQR, m/s^2.")
      .def_readonly("damping_peak_effort", &MatchedLaw::damping_peak_effort,
                    "Of the best u = -d w_t, m/s^2.");
}

}  // namespace

void bind_locality_law(py::module_& module) {
  bind_law_values(module);

  module.def("default_law_damping_models", &studies::default_law_damping_models,
             "The damping models the sweep compares by default on `beam`: none; modal 5e-5; "
             "external and kelvin_voigt with that ratio at the first mode; rayleigh with that "
             "ratio at modes 1 and 15.\n\nRaises ValueError on invalid beam parameters.",
             "beam"_a);

  const LocalityLawSpec defaults;
  py::class_<LocalityLawSpec>(module, "LocalityLawSpec", kLocalityLawSpecDoc)
      .def(py::init([](const fem::BeamParameters& beam, std::vector<double> locality_numbers,
                       const std::vector<std::string>& costs,
                       std::optional<std::vector<DampingModel>> damping_models,
                       const std::vector<std::string>& initial_states, double displacement_weight,
                       double velocity_weight, int excited_modes, int elements_per_width,
                       int min_elements, int max_elements, int analytic_modes,
                       std::vector<double> thresholds, double target_decay_rate) {
             LocalityLawSpec spec;
             spec.beam = beam;
             spec.locality_numbers = std::move(locality_numbers);
             spec.costs = parse_costs(costs);
             spec.damping_models = damping_models ? std::move(*damping_models)
                                                  : studies::default_law_damping_models(beam);
             spec.initial_states = parse_initial_states_list(initial_states);
             spec.displacement_weight = displacement_weight;
             spec.velocity_weight = velocity_weight;
             spec.excited_modes = excited_modes;
             spec.elements_per_width = elements_per_width;
             spec.min_elements = min_elements;
             spec.max_elements = max_elements;
             spec.analytic_modes = analytic_modes;
             spec.thresholds = std::move(thresholds);
             spec.target_decay_rate = target_decay_rate;
             return spec;
           }),
           py::kw_only(), "beam"_a = defaults.beam,
           "locality_numbers"_a = defaults.locality_numbers, "costs"_a = cost_names(defaults.costs),
           "damping_models"_a = py::none(),
           "initial_states"_a = initial_states_names(defaults.initial_states),
           "displacement_weight"_a = defaults.displacement_weight,
           "velocity_weight"_a = defaults.velocity_weight,
           "excited_modes"_a = defaults.excited_modes,
           "elements_per_width"_a = defaults.elements_per_width,
           "min_elements"_a = defaults.min_elements, "max_elements"_a = defaults.max_elements,
           "analytic_modes"_a = defaults.analytic_modes, "thresholds"_a = defaults.thresholds,
           "target_decay_rate"_a = defaults.target_decay_rate)
      .def_readwrite("beam", &LocalityLawSpec::beam,
                     "Geometry and material; damping_ratio must be 0.")
      .def_readwrite("locality_numbers", &LocalityLawSpec::locality_numbers,
                     "Lambda, strictly ascending.")
      .def_property(
          "costs", [](const LocalityLawSpec& spec) { return cost_names(spec.costs); },
          [](LocalityLawSpec& spec, const std::vector<std::string>& costs) {
            spec.costs = parse_costs(costs);
          },
          "'l2' and/or 'energy'.")
      .def_readwrite("damping_models", &LocalityLawSpec::damping_models)
      .def_property(
          "initial_states",
          [](const LocalityLawSpec& spec) { return initial_states_names(spec.initial_states); },
          [](LocalityLawSpec& spec, const std::vector<std::string>& states) {
            spec.initial_states = parse_initial_states_list(states);
          },
          "'equal-amplitude' and/or 'equal-energy'.")
      .def_readwrite("displacement_weight", &LocalityLawSpec::displacement_weight,
                     "a (per unit mass, SI).")
      .def_readwrite("velocity_weight", &LocalityLawSpec::velocity_weight, "b (per unit mass, SI).")
      .def_readwrite("excited_modes", &LocalityLawSpec::excited_modes,
                     "m: the paper's x0, and the equal-energy covariance.")
      .def_readwrite("elements_per_width", &LocalityLawSpec::elements_per_width,
                     "Elements across the width 3.27 L / Lambda.")
      .def_readwrite("min_elements", &LocalityLawSpec::min_elements,
                     "The paper's mesh, the coarsest one used.")
      .def_readwrite("max_elements", &LocalityLawSpec::max_elements,
                     "The finest (refined) mesh allowed.")
      .def_readwrite("analytic_modes", &LocalityLawSpec::analytic_modes,
                     "Clamped-beam modes in the analytic decay rates.")
      .def_readwrite("thresholds", &LocalityLawSpec::thresholds, "Of J / J* - 1, for Lambda*.")
      .def_readwrite("target_decay_rate", &LocalityLawSpec::target_decay_rate,
                     "1/s, of the matched comparison.")
      .def("validate", &LocalityLawSpec::validate,
           "Raises ValueError naming the first bad field and its value.");

  module.def("locality_law_elements", &studies::locality_law_elements,
             "The FEM mesh the sweep uses at Lambda: max(min_elements, ceil(elements_per_width "
             "Lambda / 3.27)), rounded up to a multiple of 10.",
             "spec"_a, "locality_number"_a);
  module.def("normalised_time_unit", &studies::normalised_time_unit,
             "T = L^2 sqrt(rho A / EI), s: the time unit of the normalised beam.", "beam"_a);

  py::class_<LocalityLawResult>(module, "LocalityLawResult", "Every number the sweep reports.")
      .def_readonly("matched", &LocalityLawResult::matched, "Cost x damping model.")
      .def_readonly("points", &LocalityLawResult::points,
                    "Ordered by cost, damping model, initial states, then Lambda (the fastest).")
      .def_readonly("thresholds", &LocalityLawResult::thresholds)
      .def_readonly("max_refinement_change", &LocalityLawResult::max_refinement_change,
                    "max over points and laws of |excess(FEM) - excess(refined)| / (1 + "
                    "excess): the mesh-convergence check.")
      .def("points_table", &points_table,
           "The points as a dict of 1-D NumPy arrays, one entry per point: 'cost', 'damping' "
           "(text form), 'initial_states' (str); 'lambda', 'lambda_energy', 'control_weight', "
           "'width_m', 'elements' (int); for each of 'fem', 'refined', 'analytic', "
           "'infinite': <p>_damping_excess, <p>_stiffness_damping_excess, <p>_damping_d, "
           "<p>_stiffness_damping_d, <p>_stiffness_damping_k, <p>_optimal_cost; "
           "'optimal_decay_rate', 'damping_decay_rate', 'stiffness_damping_decay_rate', "
           "'analytic_optimal_decay_rate'. The columns of law_points.csv, plus J*.");

  def_study_run(module, "run_locality_law", &studies::run_locality_law, kRunLocalityLawDoc,
                defaults);

  const DecayRateCalibrationSpec calibration_defaults;
  py::class_<DecayRateCalibrationSpec>(module, "DecayRateCalibrationSpec",
                                       "What calibrate_decay_rate searches; the defaults are "
                                       "the C++ DecayRateCalibrationSpec's.")
      .def(py::init([](const LocalityLawSpec& law, const std::string& cost,
                       const DampingModel& damping, double target_decay_rate, int elements,
                       double min_locality_number, double max_locality_number) {
             DecayRateCalibrationSpec spec;
             spec.law = law;
             spec.cost = fem::parse_field_cost(cost);
             spec.damping = damping;
             spec.target_decay_rate = target_decay_rate;
             spec.elements = elements;
             spec.min_locality_number = min_locality_number;
             spec.max_locality_number = max_locality_number;
             return spec;
           }),
           py::kw_only(), "law"_a = calibration_defaults.law,
           "cost"_a = std::string(fem::to_string(calibration_defaults.cost)),
           "damping"_a = calibration_defaults.damping,
           "target_decay_rate"_a = calibration_defaults.target_decay_rate,
           "elements"_a = calibration_defaults.elements,
           "min_locality_number"_a = calibration_defaults.min_locality_number,
           "max_locality_number"_a = calibration_defaults.max_locality_number)
      .def_readwrite("law", &DecayRateCalibrationSpec::law,
                     "Beam, a, b, m (its Lambda and damping lists are not used).")
      .def_property(
          "cost",
          [](const DecayRateCalibrationSpec& spec) {
            return std::string(fem::to_string(spec.cost));
          },
          [](DecayRateCalibrationSpec& spec, const std::string& cost) {
            spec.cost = fem::parse_field_cost(cost);
          },
          "'l2' or 'energy'.")
      .def_readwrite("damping", &DecayRateCalibrationSpec::damping)
      .def_readwrite("target_decay_rate", &DecayRateCalibrationSpec::target_decay_rate,
                     "sigma, 1/s.")
      .def_readwrite("elements", &DecayRateCalibrationSpec::elements,
                     "The FEM mesh whose every mode counts.")
      .def_readwrite("min_locality_number", &DecayRateCalibrationSpec::min_locality_number)
      .def_readwrite("max_locality_number", &DecayRateCalibrationSpec::max_locality_number);

  py::class_<DecayRateCalibration>(module, "DecayRateCalibration",
                                   "The control weight of matched performance.")
      .def_readonly("control_weight", &DecayRateCalibration::control_weight, "c, SI.")
      .def_readonly("locality_number", &DecayRateCalibration::locality_number, "Lambda at c.")
      .def_readonly("decay_rate", &DecayRateCalibration::decay_rate,
                    "The LQR's slowest decay rate at c, 1/s.")
      .def_readonly("relative_error", &DecayRateCalibration::relative_error,
                    "|decay_rate - target| / target.");

  def_study_run(module, "calibrate_decay_rate", &studies::calibrate_decay_rate,
                kCalibrateDecayRateDoc, calibration_defaults);
}

}  // namespace beamlqr::python
