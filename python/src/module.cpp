// The `beamlqr` Python module: the library's Riccati and Lyapunov solvers, the analytic and
// finite element beam and the studies, with NumPy arrays in and out.
//
// Errors keep the library's convention: std::invalid_argument (bad input) becomes ValueError
// with the same message (pybind11's translation), beamlqr::NumericalError (no numerical
// answer) becomes beamlqr.NumericalError, a subclass of ArithmeticError, and
// beamlqr::AllocationError (a request above the allocation limit, refused before it is
// allocated) becomes beamlqr.AllocationError, a MemoryError and a ValueError.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>

#include "beamlqr/core/allocation_budget.hpp"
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
  // Both bases: `except MemoryError` catches it as the memory error it prevents, and
  // `except ValueError` as the refused request it is in C++ (an std::invalid_argument).
  auto& allocation_error = pybind11::register_exception<beamlqr::AllocationError>(
      module, "AllocationError",
      pybind11::make_tuple(pybind11::handle(PyExc_MemoryError),
                           pybind11::handle(PyExc_ValueError)));
  allocation_error.attr("__doc__") =
      "A request refused before it was allocated (beamlqr::AllocationError): its estimated "
      "memory exceeds allocation_limit(). The message names the request or the argument, "
      "its size, the estimate and the limit in GiB. A MemoryError and a ValueError.";
  module.def(
      "allocation_limit", [] { return beamlqr::allocation_limit().bytes; },
      "The memory limit every request is checked against before it is allocated, bytes: the "
      "value of set_allocation_limit, else the memory this process can be given at all (the "
      "smallest of the physical memory, RLIMIT_AS, RLIMIT_DATA and the memory cgroup's "
      "limit).");
  module.def(
      "set_allocation_limit",
      [](std::optional<std::uint64_t> bytes) {
        if (bytes) {
          beamlqr::set_allocation_limit(*bytes);
        } else {
          beamlqr::reset_allocation_limit();
        }
      },
      "Sets the process-wide allocation limit to `bytes` (> 0), or back to the machine's with "
      "None.\n\nRaises ValueError if bytes is 0.",
      pybind11::arg("bytes"));
  beamlqr::python::bind_care(module);
  beamlqr::python::bind_kalman(module);
  beamlqr::python::bind_lyapunov(module);
  beamlqr::python::bind_analytic(module);
  beamlqr::python::bind_fem(module);
  beamlqr::python::bind_damping(module);
  beamlqr::python::bind_studies(module);
  beamlqr::python::bind_study_setup(module);  // before the specs that default to its values
  beamlqr::python::bind_lqr_study(module);
  beamlqr::python::bind_locality_study(module);
  beamlqr::python::bind_convergence(module);
  beamlqr::python::bind_fem_validation(module);
  beamlqr::python::bind_locality_law(module);
  beamlqr::python::bind_name_tables(module);
}
