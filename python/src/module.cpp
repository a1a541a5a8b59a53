// The `beamlqr` Python module: the library's Riccati and Lyapunov solvers, the analytic and
// finite element beam and the studies, with NumPy arrays in and out.
//
// Errors keep the library's convention: std::invalid_argument (bad input) becomes ValueError
// with the same message (pybind11's translation), beamlqr::NumericalError (no numerical
// answer) becomes beamlqr.NumericalError, a subclass of ArithmeticError.

#include <pybind11/pybind11.h>

#include "beamlqr/core/error.hpp"
#include "bindings.hpp"

PYBIND11_MODULE(beamlqr, module) {
  module.doc() =
      "LQR control of the clamped-clamped Euler-Bernoulli beam: the CARE solver solve_care "
      "(stiff problems solved to round-off), lqr in python-control's conventions, Lyapunov "
      "equations, the analytic beam (roots, modes, feedback kernels, Green's function), the "
      "finite element beam and the paper's studies. Arrays are NumPy float64; bad input "
      "raises ValueError or TypeError naming the argument, a problem without a numerical "
      "answer raises beamlqr.NumericalError (an ArithmeticError).";
  module.attr("__version__") = BEAMLQR_VERSION;
  auto& numerical_error = pybind11::register_exception<beamlqr::NumericalError>(
      module, "NumericalError", PyExc_ArithmeticError);
  numerical_error.attr("__doc__") =
      "A well-posed request without a numerical answer (beamlqr::NumericalError): no "
      "stabilizing Riccati solution, a singular Lyapunov operator, a root finder or "
      "quadrature that failed. The message names the test that showed it.";
  beamlqr::python::bind_care(module);
  beamlqr::python::bind_lyapunov(module);
  beamlqr::python::bind_analytic(module);
  beamlqr::python::bind_fem(module);
  beamlqr::python::bind_damping(module);
  beamlqr::python::bind_studies(module);
  beamlqr::python::bind_locality_law(module);
}
