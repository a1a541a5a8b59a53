#pragma once
// Conversions the study bindings share (study_setup_bindings.cpp defines them).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "beamlqr/studies/closed_loop_study.hpp"

namespace beamlqr::python {

/// Binds `run(spec)` as the function `name(spec=defaults)`: the spec is copied first (Python
/// may change it while the study runs) and the GIL is released for the run.
template <class Spec, class Run>
void def_study_run(pybind11::module_& module, const char* name, Run run, const char* doc,
                   const Spec& defaults) {
  module.def(
      name,
      [run](const Spec& spec) {
        const Spec copy = spec;
        const pybind11::gil_scoped_release release;
        return run(copy);
      },
      doc, pybind11::arg("spec") = defaults);
}

/// A copy of `values` as a 1-D float64 array.
[[nodiscard]] pybind11::array_t<double> array_of(const std::vector<double>& values);

/// A band trade-off as a dict of 1-D arrays, one entry per half width (the columns of the
/// command line's band_tradeoff.csv).
[[nodiscard]] pybind11::dict band_table(const std::vector<studies::BandedGainResult>& bands);

}  // namespace beamlqr::python
