#pragma once
// Conversions the study bindings share (study_setup_bindings.cpp defines them).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "beamlqr/studies/closed_loop_study.hpp"

namespace beamlqr::python {

/// A copy of `values` as a 1-D float64 array.
[[nodiscard]] pybind11::array_t<double> array_of(const std::vector<double>& values);

/// A band trade-off as a dict of 1-D arrays, one entry per half width (the columns of the
/// command line's band_tradeoff.csv).
[[nodiscard]] pybind11::dict band_table(const std::vector<studies::BandedGainResult>& bands);

}  // namespace beamlqr::python
