#include "memory_estimate.hpp"

#include <vector>

#include "beamlqr/io/csv_table.hpp"

namespace beamlqr::cli {
namespace {

constexpr double kCsvTextBytes = 25.0;  // a shortest round-trip double and its comma

}  // namespace

double csv_table_bytes(double rows, double columns) {
  const double cells = rows * (sizeof(std::vector<io::CsvCell>) + columns * sizeof(io::CsvCell));
  return cells + 2.0 * kCsvTextBytes * rows * columns;
}

double dense_matrices_bytes(double count, double order) {
  return count * sizeof(double) * order * order;
}

double dense_modal_solve_bytes(double dofs) {
  constexpr double kModalSolveMatrices = 6.0;
  return dense_matrices_bytes(kModalSolveMatrices, dofs);
}

}  // namespace beamlqr::cli
