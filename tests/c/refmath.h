/* Reference computations of the C runtime's unit tests, written independently of
 * c_runtime/mrs_linalg.h: plain loops and Gaussian elimination with partial pivoting.
 * Row-major, sizes given by the caller, no heap. */
#ifndef REFMATH_H
#define REFMATH_H

#include <math.h>

/* Deterministic pseudo-random numbers in [-1, 1) (a 64-bit LCG; same sequence every run). */
static unsigned long long ref_rand_state_ = 0x2545F4914F6CDD1DULL;

static inline double ref_rand(void)
{
    ref_rand_state_ = ref_rand_state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(ref_rand_state_ >> 11) / 4503599627370496.0 - 1.0; /* 2^52 */
}

/* C = A B (A m x k, B k x n); C must not alias A or B. */
static inline void ref_mul(int m, int k, int n, const double *A, const double *B, double *C)
{
    int i, j, l;
    for (i = 0; i < m; ++i) {
        for (j = 0; j < n; ++j) {
            double s = 0.0;
            for (l = 0; l < k; ++l) s += A[i * k + l] * B[l * n + j];
            C[i * n + j] = s;
        }
    }
}

/* T = A' (A m x n, T n x m). */
static inline void ref_transpose(int m, int n, const double *A, double *T)
{
    int i, j;
    for (i = 0; i < m; ++i) {
        for (j = 0; j < n; ++j) T[j * m + i] = A[i * n + j];
    }
}

/* B <- A^-1 B for A n x n (destroyed) and B n x m, by Gaussian elimination with partial
 * pivoting. Returns 0 when A is (numerically) singular, 1 otherwise. */
static inline int ref_solve(int n, int m, double *A, double *B)
{
    int i, j, k, p;
    for (k = 0; k < n; ++k) {
        double best = fabs(A[k * n + k]);
        p = k;
        for (i = k + 1; i < n; ++i) {
            if (fabs(A[i * n + k]) > best) {
                best = fabs(A[i * n + k]);
                p = i;
            }
        }
        if (!(best > 0.0)) return 0;
        if (p != k) {
            for (j = 0; j < n; ++j) {
                const double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
            for (j = 0; j < m; ++j) {
                const double t = B[k * m + j];
                B[k * m + j] = B[p * m + j];
                B[p * m + j] = t;
            }
        }
        for (i = k + 1; i < n; ++i) {
            const double f = A[i * n + k] / A[k * n + k];
            if (f == 0.0) continue;
            for (j = k; j < n; ++j) A[i * n + j] -= f * A[k * n + j];
            for (j = 0; j < m; ++j) B[i * m + j] -= f * B[k * m + j];
        }
    }
    for (k = n - 1; k >= 0; --k) {
        for (j = 0; j < m; ++j) {
            double s = B[k * m + j];
            for (i = k + 1; i < n; ++i) s -= A[k * n + i] * B[i * m + j];
            B[k * m + j] = s / A[k * n + k];
        }
    }
    return 1;
}

/* 1 when the symmetric n x n matrix A is positive definite: every leading principal minor
 * positive (determinants by elimination without pivoting; n small). */
static inline int ref_positive_definite(int n, const double *A)
{
    double T[16 * 16];
    int i, j, k;
    if (n > 16) return 0;
    for (i = 0; i < n * n; ++i) T[i] = A[i];
    for (k = 0; k < n; ++k) {
        if (!(T[k * n + k] > 0.0)) return 0;
        for (i = k + 1; i < n; ++i) {
            const double f = T[i * n + k] / T[k * n + k];
            for (j = k; j < n; ++j) T[i * n + j] -= f * T[k * n + j];
        }
    }
    return 1;
}

/* 1 when the n x n matrix A equals its transpose exactly. */
static inline int ref_symmetric(int n, const double *A)
{
    int i, j;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < i; ++j) {
            if (A[i * n + j] != A[j * n + i]) return 0;
        }
    }
    return 1;
}

#endif
