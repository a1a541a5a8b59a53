#pragma once
/// @file
/// Private: the BLACS, PBLAS and ScaLAPACK entry points the distributed module calls
/// (Blackford et al. 1997, ScaLAPACK Users' Guide), declared here because Debian ships no
/// C header for them. Fortran routines take 1-based global indices and every argument by
/// pointer; trailing std::size_t arguments are the hidden lengths of character arguments.

#include <mpi.h>

#include <cstddef>

extern "C" {
// BLACS (C interface).
int Csys2blacs_handle(MPI_Comm comm);
void Cfree_blacs_system_handle(int handle);
void Cblacs_gridinit(int* context, const char* order, int process_rows, int process_cols);
void Cblacs_gridinfo(int context, int* process_rows, int* process_cols, int* my_row, int* my_col);
void Cblacs_gridexit(int context);

// Tools.
int numroc_(const int* n, const int* block, const int* process, const int* source_process,
            const int* processes);
void descinit_(int* descriptor, const int* m, const int* n, const int* mb, const int* nb,
               const int* row_source, const int* col_source, const int* context, const int* lld,
               int* info);

// PBLAS.
void pdgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
             const double* alpha, const double* a, const int* ia, const int* ja, const int* desca,
             const double* b, const int* ib, const int* jb, const int* descb, const double* beta,
             double* c, const int* ic, const int* jc, const int* descc, std::size_t, std::size_t);
void pdgeadd_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
              const int* ia, const int* ja, const int* desca, const double* beta, double* c,
              const int* ic, const int* jc, const int* descc, std::size_t);
void pdtran_(const int* m, const int* n, const double* alpha, const double* a, const int* ia,
             const int* ja, const int* desca, const double* beta, double* c, const int* ic,
             const int* jc, const int* descc);

// ScaLAPACK.
void pdgemr2d_(const int* m, const int* n, const double* a, const int* ia, const int* ja,
               const int* desca, double* b, const int* ib, const int* jb, const int* descb,
               const int* context);
void pdgetrf_(const int* m, const int* n, double* a, const int* ia, const int* ja, const int* desca,
              int* ipiv, int* info);
void pdgetri_(const int* n, double* a, const int* ia, const int* ja, const int* desca,
              const int* ipiv, double* work, const int* lwork, int* iwork, const int* liwork,
              int* info);
void pdgels_(const char* trans, const int* m, const int* n, const int* nrhs, double* a,
             const int* ia, const int* ja, const int* desca, double* b, const int* ib,
             const int* jb, const int* descb, double* work, const int* lwork, int* info,
             std::size_t);
void pdgehrd_(const int* n, const int* ilo, const int* ihi, double* a, const int* ia, const int* ja,
              const int* desca, double* tau, double* work, const int* lwork, int* info);
void pdlahqr_(const int* wantt, const int* wantz, const int* n, const int* ilo, const int* ihi,
              double* a, const int* desca, double* wr, double* wi, const int* iloz, const int* ihiz,
              double* z, const int* descz, double* work, const int* lwork, int* iwork,
              const int* ilwork, int* info);
double pdlange_(const char* norm, const int* m, const int* n, const double* a, const int* ia,
                const int* ja, const int* desca, double* work, std::size_t);
}
