#pragma once
// A list of the library's result records (one struct per row) as a dict of 1-D NumPy arrays,
// one column per field: the tables the command line writes as CSV, for NumPy and pandas.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

namespace beamlqr::python {

template <class Record>
class RecordTable {
 public:
  explicit RecordTable(const std::vector<Record>& records) : records_(records) {}

  /// A float64 column `key` of value(record).
  template <class Value>
  RecordTable& real(const char* key, const Value& value) {
    return column<double>(key, value);
  }
  /// An int64 column.
  template <class Value>
  RecordTable& integer(const char* key, const Value& value) {
    return column<std::int64_t>(key, value);
  }
  /// A bool column.
  template <class Value>
  RecordTable& flag(const char* key, const Value& value) {
    return column<bool>(key, value);
  }
  /// A str column (NumPy's fixed-width unicode).
  template <class Value>
  RecordTable& text(const char* key, const Value& value) {
    pybind11::list values;
    for (const Record& record : records_) values.append(pybind11::str(std::string(value(record))));
    table_[key] =
        pybind11::module_::import("numpy").attr("array")(values, pybind11::arg("dtype") = "str");
    return *this;
  }

  [[nodiscard]] pybind11::dict dict() const { return table_; }

 private:
  template <class Scalar, class Value>
  RecordTable& column(const char* key, const Value& value) {
    pybind11::array_t<Scalar> values(static_cast<pybind11::ssize_t>(records_.size()));
    auto view = values.template mutable_unchecked<1>();
    for (std::size_t i = 0; i < records_.size(); ++i)
      view(static_cast<pybind11::ssize_t>(i)) = static_cast<Scalar>(value(records_[i]));
    table_[key] = values;
    return *this;
  }

  const std::vector<Record>& records_;
  pybind11::dict table_;
};

}  // namespace beamlqr::python
