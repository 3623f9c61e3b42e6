// ATLAS's C LAPACK entry points over the generic LAPACK, for linking Debian's libghmm1 (the GHMM
// differential test, tests/laban/test_hmm_ghmm.cpp, and bench_hmm_ghmm).
// Debian's libghmm1 references ATLAS's C LAPACK (clapack_dgetrf, clapack_dgetri, clapack_dpotrf:
// the inverse, determinant and Cholesky factor of re-estimated covariances) while linking the generic
// liblapack.so.3, which only has the Fortran routines. These are those three entry points over the
// Fortran ones. A row-major matrix is its transpose in column-major: the LU factors of Aᵀ give the
// same determinant and, through dgetri, A⁻¹ in row-major; the row-major lower Cholesky factor is the
// column-major upper one. ATLAS's pivots are 0-based, Fortran's 1-based.
#include <algorithm>
#include <vector>

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetri_(const int* n, double* a, const int* lda, const int* ipiv, double* work, const int* lwork, int* info);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);

int clapack_dgetrf(int /*order*/, int m, int n, double* a, int lda, int* ipiv) {
    int info = 0;
    dgetrf_(&m, &n, a, &lda, ipiv, &info);
    for (int i = 0; i < std::min(m, n); ++i)
        --ipiv[i];
    return info;
}
int clapack_dgetri(int /*order*/, int n, double* a, int lda, const int* ipiv) {
    std::vector<int> pivots(ipiv, ipiv + n);
    for (int& p : pivots)
        ++p;
    int info = 0, lwork = std::max(1, n * 64);
    std::vector<double> work(static_cast<std::size_t>(lwork));
    dgetri_(&n, a, &lda, pivots.data(), work.data(), &lwork, &info);
    return info;
}
int clapack_dpotrf(int order, int uplo, int n, double* a, int lda) {
    constexpr int row_major = 101, upper = 121;
    const bool col_upper = (uplo == upper) == (order != row_major);
    const char u = col_upper ? 'U' : 'L';
    int info = 0;
    dpotrf_(&u, &n, a, &lda, &info);
    return info;
}
}
