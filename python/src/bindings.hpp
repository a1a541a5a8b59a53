#pragma once
// The parts of the `beamlqr` Python module, one per library area; module.cpp calls each once.

#include <pybind11/pybind11.h>

namespace beamlqr::python {

void bind_care(pybind11::module_& module);            // solve_care, lqr, CareResult, residuals
void bind_kalman(pybind11::module_& module);          // kalman_filter, lqe, lqg, results
void bind_lyapunov(pybind11::module_& module);        // solve_lyapunov, static_gain_cost
void bind_analytic(pybind11::module_& module);        // roots, modes, kernels, Green's function
void bind_fem(pybind11::module_& module);             // BeamParameters, BeamModel, ModalModel
void bind_damping(pybind11::module_& module);         // DampingKind, DampingModel, their text form
void bind_studies(pybind11::module_& module);         // LQR problems of the paper, kernel study
void bind_study_setup(pybind11::module_& module);     // layouts, costs, controllers, BeamStudy
void bind_lqr_study(pybind11::module_& module);       // the control study of Section 3.4
void bind_locality_study(pybind11::module_& module);  // banded and decentralized feedback
void bind_convergence(pybind11::module_& module);     // FEM kernels against the PDE kernels
void bind_fem_validation(pybind11::module_& module);  // FEM frequencies and shapes
void bind_name_tables(pybind11::module_& module);     // every option's library names
void bind_locality_law(pybind11::module_& module);    // locality-law sweep, decay-rate calibration

}  // namespace beamlqr::python
