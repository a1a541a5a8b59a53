#pragma once
// Checked conversion of Python arguments to Eigen matrices and float64 NumPy arrays.
//
// What is accepted, and why: a float64 or float32 array (or anything numpy.asarray makes one
// of, such as a nested list of floats), of any strides and writeable or not, since it is only
// read and is copied into the library's column-major storage; an integer array whose every
// entry is exactly representable as a double (|v| <= 2^53), converted exactly. Refused with a
// TypeError naming the argument: None, complex (dropping the imaginary part would change the
// answer), bool, object, string and extended-precision (float128) arrays. Refused with a
// ValueError naming the argument: a wrong number of dimensions or shape, and NaN or infinite
// entries. Refused with beamlqr.AllocationError (a MemoryError and a ValueError) naming the
// argument and its shape, before numpy or Eigen allocates: an array whose float64 copies
// exceed beamlqr::allocation_limit(); a copy numpy itself cannot allocate is a MemoryError
// naming the argument.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Dense>

namespace beamlqr::python {

/// A 2-D real matrix argument `name` (exact sizes when rows or cols >= 0).
/// @throws pybind11::type_error or pybind11::value_error naming `name`.
/// @throws beamlqr::AllocationError naming `name` if numpy's float64 conversion (none for a
///         C-contiguous float64 array) and the Eigen copy exceed the allocation limit.
[[nodiscard]] Eigen::MatrixXd matrix_argument(pybind11::handle value, const char* name,
                                              Eigen::Index rows = -1, Eigen::Index cols = -1);

/// A 1-D real vector argument `name` (exact size when size >= 0).
[[nodiscard]] Eigen::VectorXd vector_argument(pybind11::handle value, const char* name,
                                              Eigen::Index size = -1);

/// A real array of any shape (a Python scalar becomes a 0-d array), as a C-contiguous float64
/// array with finite entries, for the element-wise functions: the allocation check counts the
/// conversion and one result of the same shape.
[[nodiscard]] pybind11::array_t<double> real_array_argument(pybind11::handle value,
                                                            const char* name);

}  // namespace beamlqr::python
