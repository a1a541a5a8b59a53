// The library's name tables as one dict, so that a test can hold the type stub's Literal
// names against them: every name a Python option accepts comes from the library.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <string>
#include <vector>

#include "beamlqr/analytic/feedback_kernel.hpp"
#include "beamlqr/analytic/locality_law.hpp"
#include "beamlqr/analytic/modal_riccati_gains.hpp"
#include "beamlqr/control/care.hpp"
#include "beamlqr/core/mode_normalization.hpp"
#include "beamlqr/core/name_table.hpp"
#include "beamlqr/fem/boundary_condition.hpp"
#include "beamlqr/fem/consistent_cost.hpp"
#include "beamlqr/studies/actuator_layout.hpp"
#include "beamlqr/studies/locality_law_study.hpp"
#include "beamlqr/studies/lqr_study.hpp"
#include "beamlqr/studies/study_cost.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace beamlqr::python {

void bind_name_tables(py::module_& module) {
  module.def(
      "name_tables",
      [] {
        // Keyed by the type stub's alias of each table (beamlqr.pyi).
        return std::map<std::string, std::vector<std::string>>{
            {"CareMethodName", names_of(control::kCareMethods)},
            {"KernelName", names_of(analytic::kFeedbackKernels)},
            {"CostName", names_of(analytic::kCostWeightings)},
            {"ModeNormalizationName", names_of(kModeNormalizations)},
            {"FieldCostName", names_of(fem::kFieldCosts)},
            {"InitialStatesName", names_of(analytic::kInitialStates)},
            {"UniformLawName", names_of(studies::kUniformLawKinds)},
            {"BoundaryConditionName", names_of(fem::kBoundaryConditions)},
            {"LayoutName", alternative_names<studies::ActuatorLayout>()},
            {"StudyCostName", studies::study_cost_names()},
            {"ControllerName", alternative_names<studies::StudyController>()}};
      },
      "The library's name table of every option: {stub alias: [names]}, e.g. "
      "name_tables()['LayoutName'] == ['nodal', 'field', 'point']. Each option of this module "
      "accepts exactly these names, in this order of the library's enumerators.");
}

}  // namespace beamlqr::python
