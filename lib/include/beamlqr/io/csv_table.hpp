#pragma once
/// @file
/// A numeric CSV table with a header row; numbers are written round-trip exact.

#include <string>
#include <variant>
#include <vector>

namespace beamlqr::io {

/// One cell: a number (written with format_double) or a text label.
using CsvCell = std::variant<double, std::string>;

/// Column-named table, serialised as RFC 4180 CSV with a header row.
/// @code
///   CsvTable table({"n", "k_n"});
///   table.add_row({1.0, 4.730040744862704});
///   output.write("roots.csv", table.to_string());
/// @endcode
class CsvTable {
 public:
  /// @throws std::invalid_argument on an empty header.
  explicit CsvTable(std::vector<std::string> header);

  /// @throws std::invalid_argument when the row's width differs from the header's.
  void add_row(std::vector<CsvCell> row);

  [[nodiscard]] std::size_t rows() const noexcept { return rows_.size(); }
  [[nodiscard]] std::size_t columns() const noexcept { return header_.size(); }
  [[nodiscard]] std::string to_string() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<CsvCell>> rows_;
};

}  // namespace beamlqr::io
