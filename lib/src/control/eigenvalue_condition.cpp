#include "eigenvalue_condition.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>

#include "beamlqr/core/error.hpp"

extern "C" {
// LAPACK (Fortran): LOGICAL is a default INTEGER in gfortran; hidden string lengths follow
// the character arguments.
void dtrevc3_(const char* side, const char* howmny, int* select, const int* n, const double* t,
              const int* ldt, double* vl, const int* ldvl, double* vr, const int* ldvr,
              const int* mm, int* m, double* work, const int* lwork, int* info,
              std::size_t side_length, std::size_t howmny_length);
void dtrsna_(const char* job, const char* howmny, const int* select, const int* n, const double* t,
             const int* ldt, const double* vl, const int* ldvl, const double* vr, const int* ldvr,
             double* s, double* sep, const int* mm, int* m, double* work, const int* ldwork,
             int* iwork, int* info, std::size_t job_length, std::size_t howmny_length);
}

namespace beamlqr::control::detail {

Eigen::VectorXd eigenvalue_reciprocal_conditions(const Eigen::MatrixXd& T,
                                                 const std::vector<bool>& selected) {
  const int n = static_cast<int>(T.rows());
  Eigen::VectorXd conditions =
      Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  // The selection by diagonal block: a 2 x 2 block (T(k + 1, k) != 0) is selected whole.
  std::vector<int> select(static_cast<std::size_t>(n), 0);
  int count = 0;
  for (int k = 0; k < n; ++k) {
    const bool pair = k + 1 < n && T(k + 1, k) != 0.0;
    const int width = pair ? 2 : 1;
    if (selected[static_cast<std::size_t>(k)] ||
        (pair && selected[static_cast<std::size_t>(k + 1)])) {
      select[static_cast<std::size_t>(k)] = 1;
      count += width;
    }
    k += width - 1;
  }
  if (count == 0) return conditions;
  Eigen::MatrixXd left(n, count), right(n, count);
  int columns = 0, info = 0, lwork = -1;
  double optimal_lwork = 0.0;
  std::vector<int> vector_select = select;  // dtrevc3 may rewrite the selection of a pair
  dtrevc3_("B", "S", vector_select.data(), &n, T.data(), &n, left.data(), &n, right.data(), &n,
           &count, &columns, &optimal_lwork, &lwork, &info, 1, 1);
  lwork = std::max(static_cast<int>(optimal_lwork), 3 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dtrevc3_("B", "S", vector_select.data(), &n, T.data(), &n, left.data(), &n, right.data(), &n,
           &count, &columns, work.data(), &lwork, &info, 1, 1);
  if (info != 0 || columns != count) {
    throw NumericalError("eigenvalue_reciprocal_conditions: LAPACK dtrevc3 failed (INFO = " +
                         std::to_string(info) + ")");
  }
  std::vector<double> s(static_cast<std::size_t>(count));
  double unused_sep = 0.0, unused_work = 0.0;
  int unused_iwork = 0;
  const int ldwork = 1;
  dtrsna_("E", "S", select.data(), &n, T.data(), &n, left.data(), &n, right.data(), &n, s.data(),
          &unused_sep, &count, &columns, &unused_work, &ldwork, &unused_iwork, &info, 1, 1);
  if (info != 0 || columns != count) {
    throw NumericalError("eigenvalue_reciprocal_conditions: LAPACK dtrsna failed (INFO = " +
                         std::to_string(info) + ")");
  }
  // dtrsna stores the selected blocks' numbers consecutively, twice for a pair.
  std::size_t next = 0;
  for (int k = 0; k < n; ++k) {
    const bool pair = k + 1 < n && T(k + 1, k) != 0.0;
    const int width = pair ? 2 : 1;
    if (select[static_cast<std::size_t>(k)] != 0) {
      for (int j = 0; j < width; ++j) conditions(k + j) = s[next++];
    }
    k += width - 1;
  }
  return conditions;
}

}  // namespace beamlqr::control::detail
