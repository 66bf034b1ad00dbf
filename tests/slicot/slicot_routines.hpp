#pragma once
// The two SLICOT routines the cross-check calls, through their Fortran ABI (gfortran on
// x86-64: every argument by address, LOGICAL as a 4-byte integer, and one hidden length per
// CHARACTER argument appended after the others). Matrices are column-major, as Eigen's.
#include <cstddef>

extern "C" {

// SB02OD: the continuous (DICO = 'C') algebraic Riccati equation Q + A'X + XA - X B R^-1 B' X = 0
// by the method of deflating subspaces (generalised Schur form of the extended pencil).
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo, const char* jobl, const char* sort,
             const int* n, const int* m, const int* p, const double* a, const int* lda, const double* b, const int* ldb,
             const double* q, const int* ldq, const double* r, const int* ldr, const double* l, const int* ldl, double* rcond,
             double* x, const int* ldx, double* alfar, double* alfai, double* beta, double* s, const int* lds, double* t,
             const int* ldt, double* u, const int* ldu, const double* tol, int* iwork, double* dwork, const int* ldwork,
             int* bwork, int* info, std::size_t dico_length, std::size_t jobb_length, std::size_t fact_length,
             std::size_t uplo_length, std::size_t jobl_length, std::size_t sort_length);

// SB10ID: the positive-feedback central controller of the McFarlane-Glover loop-shaping design
// procedure for the shaped plant (A, B, C, D), at gamma = FACTOR * gamma_min.
void sb10id_(const int* n, const int* m, const int* np, const double* a, const int* lda, const double* b, const int* ldb,
             const double* c, const int* ldc, const double* d, const int* ldd, const double* factor, int* nk, double* ak,
             const int* ldak, double* bk, const int* ldbk, double* ck, const int* ldck, double* dk, const int* lddk,
             double* rcond, int* iwork, double* dwork, const int* ldwork, int* bwork, int* info);
}
