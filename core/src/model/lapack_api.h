// Internal: the few LAPACK routines the dense solver calls (Fortran ABI, column-major; the
// trailing std::size_t arguments are the hidden lengths of the character arguments that
// gfortran-built LAPACKs such as OpenBLAS and the reference LAPACK expect). Linked at
// build time (find_package(LAPACK), FIELDCAL_HAVE_LAPACK); a build without LAPACK
// (-DFIELDCAL_USE_LAPACK=OFF) solves with Eigen alone.
#pragma once

#include <cstddef>

#if FIELDCAL_HAVE_LAPACK
inline constexpr bool kBuiltWithLapack = true;

extern "C" {
// BLAS: C = alpha A B + beta C with A symmetric (lower), and the symmetric rank-2k update
// C = alpha (A B^T + B A^T) + beta C (lower).
void dsymm_(const char* side, const char* uplo, const int* m, const int* n, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta,
            double* c, const int* ldc, std::size_t, std::size_t);
void dsyr2k_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
             const double* a, const int* lda, const double* b, const int* ldb, const double* beta,
             double* c, const int* ldc, std::size_t, std::size_t);
// Cholesky A = L L^T of a symmetric positive definite matrix, and its inverse from L.
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             double* b, const int* ldb, int* info, std::size_t);
void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t);
// Bunch-Kaufman A = L D L^T of a symmetric indefinite matrix.
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info, std::size_t);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t);
void dsytri_(const char* uplo, const int* n, double* a, const int* lda, const int* ipiv,
             double* work, int* info, std::size_t);
// Symmetric eigendecomposition (divide and conquer).
void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda,
             double* w, double* work, const int* lwork, int* iwork, const int* liwork, int* info,
             std::size_t, std::size_t);
}
#else
// Without LAPACK the same names exist, so the solver compiles one code path; they are
// never called (lapackAvailable() is false) and abort if they were.
#include <cstdlib>
inline constexpr bool kBuiltWithLapack = false;
#define FIELDCAL_NO_LAPACK_STUB(name) \
  template <class... Args>            \
  [[noreturn]] inline void name(Args...) { std::abort(); }
FIELDCAL_NO_LAPACK_STUB(dsymm_)
FIELDCAL_NO_LAPACK_STUB(dsyr2k_)
FIELDCAL_NO_LAPACK_STUB(dpotrf_)
FIELDCAL_NO_LAPACK_STUB(dpotrs_)
FIELDCAL_NO_LAPACK_STUB(dpotri_)
FIELDCAL_NO_LAPACK_STUB(dsytrf_)
FIELDCAL_NO_LAPACK_STUB(dsytrs_)
FIELDCAL_NO_LAPACK_STUB(dsytri_)
FIELDCAL_NO_LAPACK_STUB(dsyevd_)
#undef FIELDCAL_NO_LAPACK_STUB
#endif
