#pragma once
// The SLICOT routines the benchmarks call (Debian libslicot-dev), declared once: bench_care
// (SB02OD, SB02MD, MB03XD + MB03ZD) and bench_carex (SB02MD, SB02RD). Fortran calling
// convention of gfortran: every argument by pointer, LOGICAL as int, and after the listed
// arguments the hidden lengths of the CHARACTER ones, in order. Declaring them needs nothing;
// a binary that calls them links the SLICOT library (benchmarks/CMakeLists.txt).
#include <cstddef>

extern "C" {
// SB02OD: the CARE by the generalized Schur method on the extended (2n + m) pencil.
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             const double* a, const int* lda, const double* b, const int* ldb, const double* q,
             const int* ldq, const double* r, const int* ldr, const double* l, const int* ldl,
             double* rcond, double* x, const int* ldx, double* alfar, double* alfai, double* beta,
             double* s, const int* lds, double* t, const int* ldt, double* u, const int* ldu,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork, int* info,
             std::size_t, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);
// SB02MD: the CARE by the Schur method on the Hamiltonian (Laub 1979).
void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal,
             const char* sort, const int* n, double* a, const int* lda, double* g, const int* ldg,
             double* q, const int* ldq, double* rcond, double* wr, double* wi, double* s,
             const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info, std::size_t, std::size_t, std::size_t,
             std::size_t, std::size_t);
// SB02RD: SB02MD's solution with its condition and forward error estimates (JOB = 'A').
void sb02rd_(const char* job, const char* dico, const char* hinv, const char* trana,
             const char* uplo, const char* scal, const char* sort, const char* fact,
             const char* lyapun, const int* n, double* a, const int* lda, double* t, const int* ldt,
             double* v, const int* ldv, double* g, const int* ldg, double* q, const int* ldq,
             double* x, const int* ldx, double* sep, double* rcond, double* ferr, double* wr,
             double* wi, double* s, const int* lds, int* iwork, double* dwork, const int* ldwork,
             int* bwork, int* info, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t,
             std::size_t, std::size_t, std::size_t, std::size_t);
// MB03XD + MB03ZD (SLICOT's versions of HAPACK's DHAESU, DHASUB): the structure-preserving
// symplectic URV / periodic Schur method for the stable invariant subspace (Benner,
// Mehrmann & Xu 1997, 1998).
void mb03xd_(const char* balanc, const char* job, const char* jobu, const char* jobv, const int* n,
             double* a, const int* lda, double* qg, const int* ldqg, double* t, const int* ldt,
             double* u1, const int* ldu1, double* u2, const int* ldu2, double* v1, const int* ldv1,
             double* v2, const int* ldv2, double* wr, double* wi, int* ilo, double* scale,
             double* dwork, const int* ldwork, int* info, std::size_t balanc_length,
             std::size_t job_length, std::size_t jobu_length, std::size_t jobv_length);
void mb03zd_(const char* which, const char* meth, const char* stab, const char* balanc,
             const char* ortbal, const int* select, const int* n, const int* mm, const int* ilo,
             const double* scale, double* s, const int* lds, double* t, const int* ldt, double* g,
             const int* ldg, double* u1, const int* ldu1, double* u2, const int* ldu2, double* v1,
             const int* ldv1, double* v2, const int* ldv2, int* m, double* wr, double* wi,
             double* us, const int* ldus, double* uu, const int* lduu, int* lwork, int* iwork,
             double* dwork, const int* ldwork, int* info, std::size_t which_length,
             std::size_t meth_length, std::size_t stab_length, std::size_t balanc_length,
             std::size_t ortbal_length);
}
