#include "real_schur.hpp"

#include <cstddef>
#include <string>
#include <vector>

#include "beamlqr/core/error.hpp"

extern "C" {
// LAPACK dgees (Fortran). LOGICAL is a default INTEGER in gfortran; hidden string lengths
// follow the character arguments.
using beamlqr_lapack_select2 = int (*)(const double*, const double*);
void dgees_(const char* jobvs, const char* sort, beamlqr_lapack_select2 select, const int* n,
            double* a, const int* lda, int* sdim, double* wr, double* wi, double* vs,
            const int* ldvs, double* work, const int* lwork, int* bwork, int* info,
            std::size_t jobvs_length, std::size_t sort_length);
}

namespace beamlqr::control::detail {
namespace {

int select_open_left_half_plane(const double* real_part, const double* /*imag_part*/) {
  return *real_part < 0.0 ? 1 : 0;
}

}  // namespace

RealSchurForm real_schur(const Eigen::Ref<const Eigen::MatrixXd>& A, SchurOrdering ordering,
                         SchurVectors vectors) {
  const int n = static_cast<int>(A.rows());
  const bool with_vectors = vectors == SchurVectors::Compute;
  RealSchurForm result;
  result.schur_form = A;
  // Without vectors dgees does not reference VS, but LDVS >= 1 and a valid pointer.
  if (with_vectors) result.schur_vectors.resize(n, n);
  double unused_vector = 0.0;
  double* vectors_data = with_vectors ? result.schur_vectors.data() : &unused_vector;
  const int ldvs = with_vectors ? n : 1;
  std::vector<double> real_parts(static_cast<std::size_t>(n)), imag_parts(real_parts.size());
  std::vector<int> bwork(real_parts.size());
  const char jobvs = with_vectors ? 'V' : 'N';
  const char sort = ordering == SchurOrdering::StableFirst ? 'S' : 'N';
  int sdim = 0, info = 0, lwork = -1;
  double optimal_lwork = 0.0;
  dgees_(&jobvs, &sort, select_open_left_half_plane, &n, result.schur_form.data(), &n, &sdim,
         real_parts.data(), imag_parts.data(), vectors_data, &ldvs, &optimal_lwork, &lwork,
         bwork.data(), &info, 1, 1);
  lwork = static_cast<int>(optimal_lwork);
  std::vector<double> work(static_cast<std::size_t>(lwork > 1 ? lwork : 1));
  dgees_(&jobvs, &sort, select_open_left_half_plane, &n, result.schur_form.data(), &n, &sdim,
         real_parts.data(), imag_parts.data(), vectors_data, &ldvs, work.data(), &lwork,
         bwork.data(), &info, 1, 1);
  if (info < 0 || (info > 0 && info <= n)) {
    throw NumericalError("real_schur: LAPACK dgees failed (INFO = " + std::to_string(info) +
                         ") on a " + std::to_string(n) + " x " + std::to_string(n) + " matrix");
  }
  result.reordering_ill_conditioned = info > n;
  result.leading_selected = sdim;
  result.eigenvalues.resize(n);
  for (int k = 0; k < n; ++k) {
    result.eigenvalues(k) = {real_parts[static_cast<std::size_t>(k)],
                             imag_parts[static_cast<std::size_t>(k)]};
  }
  return result;
}

}  // namespace beamlqr::control::detail
