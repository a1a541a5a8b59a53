#pragma once
// The options the study specs share, read from Python: the Riccati method, the modal
// normalisation, and the studies' actuator layout, cost and controller (beamlqr/studies/),
// each given as its value class (PointForces([...]), FieldCostSpec(...), ...) or as the
// library's name of it ("point", "l2", "collocated").

#include <pybind11/pybind11.h>

#include <array>
#include <string>

#include "beamlqr/control/care.hpp"
#include "beamlqr/core/mode_normalization.hpp"
#include "beamlqr/studies/actuator_layout.hpp"
#include "beamlqr/studies/lqr_study.hpp"
#include "beamlqr/studies/study_cost.hpp"

namespace beamlqr::python {

/// The CareMethod named `text` by control::to_string.
/// @throws pybind11::value_error naming `method` and the accepted names.
[[nodiscard]] control::CareMethod parse_care_method(const std::string& text);

/// The ModeNormalization named `text` by beamlqr::to_string ("mass", "unit-max", "paper"),
/// shared by the analytic modes, compute_modal_model and ModalWeightCost (each refuses, with
/// the library's ValueError, the one its beam has no meaning for).
/// @throws pybind11::value_error naming `normalization` and the accepted names.
[[nodiscard]] ModeNormalization mode_normalization_argument(const std::string& text);

/// A layout object (NodalLoads, ControlField, PointForces) or a name of
/// studies::parse_actuator_layout. @throws pybind11::value_error on an unknown name,
/// pybind11::type_error on any other object, both naming `field`.
[[nodiscard]] studies::ActuatorLayout layout_argument(pybind11::handle value, const char* field);

/// A cost object (ModalWeightCost, FieldCostSpec) or a name of studies::parse_study_cost (with
/// that cost's default weights). @throws as layout_argument.
[[nodiscard]] studies::StudyCost cost_argument(pybind11::handle value, const char* field);

/// A controller object (LqrController, CollocatedController, BandedLqrController) or the
/// studies::to_string name of one, with its default settings. @throws as layout_argument.
[[nodiscard]] studies::StudyController controller_argument(pybind11::handle value,
                                                           const char* field);

}  // namespace beamlqr::python
