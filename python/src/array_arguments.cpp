#include "array_arguments.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>

#include "beamlqr/core/allocation_budget.hpp"

namespace py = pybind11;

namespace beamlqr::python {
namespace {

// Integers up to 2^53 in magnitude are doubles exactly; above, neighbours round together.
constexpr std::int64_t kLargestExactInteger = std::int64_t{1} << 53;

std::string shape_text(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    text += std::to_string(array.shape(d));
    if (array.ndim() == 1 || d + 1 < array.ndim()) text += d + 1 < array.ndim() ? ", " : ",";
  }
  return text + ")";
}

[[noreturn]] void refuse_type(const char* name, const std::string& what) {
  throw py::type_error(std::string(name) + " must be a real (float or integer) array, got " + what);
}

constexpr int kConverted = py::array::c_style | py::array::forcecast;

// The C-contiguous copy of `array` as T (a view when it is one already). numpy's own failure
// to allocate it becomes a MemoryError naming the argument; pybind11's ensure() would drop it
// and leave a null array ("cannot create a pybind11::array_t from a nullptr").
template <class T>
py::array_t<T, kConverted> converted(const py::array& array, const char* name) {
  try {
    return py::array_t<T, kConverted>(array);
  } catch (py::error_already_set& error) {
    if (!error.matches(PyExc_MemoryError)) throw;
    const std::string message = std::string(name) + ": an array of shape " + shape_text(array) +
                                " could not be copied (" + error.what() + ")";
    PyErr_SetString(PyExc_MemoryError, message.c_str());
    throw py::error_already_set();
  }
}

// Refuses, before anything is copied, `copies` float64 arrays the size of `array`.
void require_copies(const py::array& array, const char* name, std::int64_t copies) {
  if (copies == 0) return;
  require_allocation(std::string(name) + ": an array of shape " + shape_text(array) + ", " +
                         std::to_string(array.size()) + " entries, as " + std::to_string(copies) +
                         " float64 cop" + (copies == 1 ? "y" : "ies"),
                     ByteCount::doubles(array.size()) * static_cast<std::uint64_t>(copies));
}

// Whether numpy must copy `array` to make it C-contiguous T (no copy: a view).
template <class T>
std::int64_t conversion_copies(const py::array& array) {
  return py::isinstance<py::array_t<T, py::array::c_style>>(array) ? 0 : 1;
}

// Checks that every integer is exactly a double, then converts.
template <class Integer>
py::array_t<double> exact_integer_conversion(const py::array& array, const char* name) {
  const auto integers = converted<Integer>(array, name);
  const Integer* data = integers.data();
  for (py::ssize_t i = 0; i < integers.size(); ++i) {
    // Compared as integers: converted first, 2^53 + 1 would round to 2^53 and pass.
    const Integer value = data[i];
    bool exact = value <= static_cast<Integer>(kLargestExactInteger);
    if constexpr (std::is_signed_v<Integer>) {
      exact = exact && value >= -static_cast<Integer>(kLargestExactInteger);
    }
    if (!exact) {
      throw py::value_error(std::string(name) + " has the integer entry " + std::to_string(value) +
                            ", which is not exactly a double (|value| > 2^53)");
    }
  }
  return converted<double>(integers, name);
}

// The float64, C-contiguous copy or view of `value`, with the dtype rules of the header, after
// checking that its conversion and `copies` more float64 copies of it fit the allocation limit.
py::array_t<double> as_float64(py::handle value, const char* name, std::int64_t copies) {
  if (value.is_none()) refuse_type(name, "None");
  py::array array;
  try {
    array = py::array::ensure(value);
  } catch (const py::error_already_set&) {
    array = py::array();
  }
  if (!array)
    refuse_type(name, std::string("an object of type ") +
                          py::str(value.get_type().attr("__name__")).cast<std::string>());
  const py::dtype dtype = array.dtype();
  const char kind = dtype.kind();
  const std::string dtype_name = dtype.attr("name").cast<std::string>();
  switch (kind) {
    case 'f':
      if (dtype.itemsize() > 8) {
        refuse_type(name, dtype_name + " (extended precision would be rounded to double)");
      }
      require_copies(array, name, conversion_copies<double>(array) + copies);
      return converted<double>(array, name);
    case 'i':
      require_copies(array, name, conversion_copies<std::int64_t>(array) + 1 + copies);
      return exact_integer_conversion<std::int64_t>(array, name);
    case 'u':
      require_copies(array, name, conversion_copies<std::uint64_t>(array) + 1 + copies);
      return exact_integer_conversion<std::uint64_t>(array, name);
    case 'c':
      refuse_type(name, dtype_name + " (the imaginary part would be dropped)");
    default:
      refuse_type(name, "dtype " + dtype_name);
  }
}

void require_finite(const py::array_t<double>& array, const char* name) {
  const double* data = array.data();
  for (py::ssize_t i = 0; i < array.size(); ++i) {
    if (!std::isfinite(data[i])) {
      throw py::value_error(std::string(name) + " has a non-finite entry (" +
                            std::to_string(data[i]) + " at flat index " + std::to_string(i) + ")");
    }
  }
}

void require_ndim(const py::array& array, const char* name, py::ssize_t ndim) {
  if (array.ndim() != ndim) {
    throw py::value_error(std::string(name) + " must be a " + std::to_string(ndim) +
                          "-D array, got shape " + shape_text(array));
  }
}

void require_extent(const py::array& array, const char* name, py::ssize_t axis, Eigen::Index wanted,
                    const char* what) {
  if (wanted >= 0 && array.shape(axis) != wanted) {
    throw py::value_error(std::string(name) + " must have " + std::to_string(wanted) + " " + what +
                          ", got shape " + shape_text(array));
  }
}

}  // namespace

py::array_t<double> real_array_argument(py::handle value, const char* name) {
  py::array_t<double> array = as_float64(value, name, 1);  // and the result of its shape
  require_finite(array, name);
  return array;
}

Eigen::MatrixXd matrix_argument(py::handle value, const char* name, Eigen::Index rows,
                                Eigen::Index cols) {
  const py::array_t<double> array = as_float64(value, name, 1);  // and the Eigen copy
  require_ndim(array, name, 2);
  require_extent(array, name, 0, rows, "rows");
  require_extent(array, name, 1, cols, "columns");
  require_finite(array, name);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(array.data(), array.shape(0), array.shape(1));
}

Eigen::VectorXd vector_argument(py::handle value, const char* name, Eigen::Index size) {
  const py::array_t<double> array = as_float64(value, name, 1);  // and the Eigen copy
  require_ndim(array, name, 1);
  require_extent(array, name, 0, size, "entries");
  require_finite(array, name);
  return Eigen::Map<const Eigen::VectorXd>(array.data(), array.shape(0));
}

}  // namespace beamlqr::python
