/* Small dense linear algebra for the generated solvers: row-major, memory given by the caller,
 * nothing allocated. The kernels are static inline: every call site in a solver passes
 * compile-time sizes, so the compiler specialises and unrolls them there.
 *
 * Usage:
 *     double S[3 * 3], B[3 * 4];
 *     if (mhe_vs_ekf_cholesky(3, S) != MHE_VS_EKF_OK) return MHE_VS_EKF_NOT_POSITIVE_DEFINITE;
 *     mhe_vs_ekf_cholesky_solve(3, 4, S, B);        (B <- S^-1 B)
 */
#ifndef MHE_VS_EKF_LINALG_H
#define MHE_VS_EKF_LINALG_H

#include <math.h>

#include "mhe_vs_ekf_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MHE_VS_EKF_PI 3.14159265358979323846
#define MHE_VS_EKF_TWO_PI 6.28318530717958647692

/* C = A B with A m x k, B k x n. */
static inline void mhe_vs_ekf_mat_mul(int m, int k, int n, const double *A, const double *B, double *C)
{
    int i, j, l;
    for (i = 0; i < m; ++i) {
        for (j = 0; j < n; ++j) C[i * n + j] = 0.0;
        for (l = 0; l < k; ++l) {
            const double a = A[i * k + l];
            for (j = 0; j < n; ++j) C[i * n + j] += a * B[l * n + j];
        }
    }
}

/* C = A B' with A m x k, B n x k. */
static inline void mhe_vs_ekf_mat_mul_nt(int m, int k, int n, const double *A, const double *B,
                                  double *C)
{
    int i, j, l;
    for (i = 0; i < m; ++i) {
        for (j = 0; j < n; ++j) {
            double s = 0.0;
            for (l = 0; l < k; ++l) s += A[i * k + l] * B[j * k + l];
            C[i * n + j] = s;
        }
    }
}

/* A = (A + A') / 2 for A n x n: keeps covariances symmetric against rounding. */
static inline void mhe_vs_ekf_symmetrize(int n, double *A)
{
    int i, j;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < i; ++j) {
            const double s = 0.5 * (A[i * n + j] + A[j * n + i]);
            A[i * n + j] = s;
            A[j * n + i] = s;
        }
    }
}

/* In-place Cholesky A = L L' (lower triangle of A overwritten by L); MHE_VS_EKF_NOT_POSITIVE_DEFINITE
 * when a pivot is not positive (or not a number). */
static inline int mhe_vs_ekf_cholesky(int n, double *A)
{
    int i, j, l;
    for (j = 0; j < n; ++j) {
        double d = A[j * n + j];
        for (l = 0; l < j; ++l) d -= A[j * n + l] * A[j * n + l];
        if (!(d > 0.0)) return MHE_VS_EKF_NOT_POSITIVE_DEFINITE;
        d = sqrt(d);
        A[j * n + j] = d;
        for (i = j + 1; i < n; ++i) {
            double s = A[i * n + j];
            for (l = 0; l < j; ++l) s -= A[i * n + l] * A[j * n + l];
            A[i * n + j] = s / d;
        }
    }
    return MHE_VS_EKF_OK;
}

/* B <- (L L')^-1 B for L n x n from mhe_vs_ekf_cholesky and B n x m (all m columns at once). */
static inline void mhe_vs_ekf_cholesky_solve(int n, int m, const double *L, double *B)
{
    int i, j, l;
    for (i = 0; i < n; ++i) {
        const double inv = 1.0 / L[i * n + i];
        for (l = 0; l < i; ++l) {
            const double a = L[i * n + l];
            for (j = 0; j < m; ++j) B[i * m + j] -= a * B[l * m + j];
        }
        for (j = 0; j < m; ++j) B[i * m + j] *= inv;
    }
    for (i = n - 1; i >= 0; --i) {
        const double inv = 1.0 / L[i * n + i];
        for (l = i + 1; l < n; ++l) {
            const double a = L[l * n + i];
            for (j = 0; j < m; ++j) B[i * m + j] -= a * B[l * m + j];
        }
        for (j = 0; j < m; ++j) B[i * m + j] *= inv;
    }
}

/* v' (L L')^-1 v for L n x n from mhe_vs_ekf_cholesky; z (n) is scratch, left holding (L L')^-1 v. */
static inline double mhe_vs_ekf_mahalanobis2(int n, const double *L, const double *v, double *z)
{
    double m2 = 0.0;
    int i;
    for (i = 0; i < n; ++i) z[i] = v[i];
    mhe_vs_ekf_cholesky_solve(n, 1, L, z);
    for (i = 0; i < n; ++i) m2 += v[i] * z[i];
    return m2;
}

/* Covariance through a linear step: Pn = F P F' + G diag(q) G' (symmetrised), F n x n, G n x m;
 * also gives FP = F P and GQ = G diag(q), which smoothers reuse. */
static inline void mhe_vs_ekf_propagate_covariance(int n, int m, const double *F, const double *P,
                                            const double *G, const double *q, double *FP,
                                            double *GQ, double *Pn)
{
    int i, j;
    mhe_vs_ekf_mat_mul(n, n, n, F, P, FP);
    mhe_vs_ekf_mat_mul_nt(n, n, n, FP, F, Pn);
    for (i = 0; i < n; ++i) {
        for (j = 0; j < m; ++j) GQ[i * m + j] = G[i * m + j] * q[j];
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            int l;
            double s = 0.0;
            for (l = 0; l < m; ++l) s += GQ[i * m + l] * G[j * m + l];
            Pn[i * n + j] += s;
        }
    }
    mhe_vs_ekf_symmetrize(n, Pn);
}

/* 1 when all n entries are finite (x - x is 0 exactly then; NaN and inf give NaN). */
static inline int mhe_vs_ekf_all_finite(int n, const double *x)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!(x[i] - x[i] == 0.0)) return 0;
    }
    return 1;
}

/* A value's box check: MHE_VS_EKF_OK when all n entries are finite and |x[i]| <= box[i];
 * MHE_VS_EKF_NOT_FINITE, MHE_VS_EKF_OUT_OF_RANGE otherwise (odometry speeds, states). */
static inline int mhe_vs_ekf_check_box(int n, const double *x, const double *box)
{
    int i;
    if (!mhe_vs_ekf_all_finite(n, x)) return MHE_VS_EKF_NOT_FINITE;
    for (i = 0; i < n; ++i) {
        if (!(fabs(x[i]) <= box[i])) return MHE_VS_EKF_OUT_OF_RANGE;
    }
    return MHE_VS_EKF_OK;
}

/* A measurement [range, angles...]: finite (MHE_VS_EKF_NOT_FINITE) and every range row (angle_row 0)
 * in [min_range, max_range] (MHE_VS_EKF_OUT_OF_RANGE); angles may be any finite value (wrapped where
 * compared). */
static inline int mhe_vs_ekf_check_measurement(int n, const double *y, const int *angle_row,
                                        double min_range, double max_range)
{
    int i;
    if (!mhe_vs_ekf_all_finite(n, y)) return MHE_VS_EKF_NOT_FINITE;
    for (i = 0; i < n; ++i) {
        if (!angle_row[i] && !(y[i] >= min_range && y[i] <= max_range)) return MHE_VS_EKF_OUT_OF_RANGE;
    }
    return MHE_VS_EKF_OK;
}

/* The odometry w = [u; xi] of one sample (nu robot speeds, nw in all): a NULL part held at
 * last's values (held[i] 1); w within box (mhe_vs_ekf_check_box). */
static inline int mhe_vs_ekf_held_odometry(int nu, int nw, const double *last, const double *u,
                                    const double *xi, const double *box, double *w, int *held)
{
    int i;
    for (i = 0; i < nw; ++i) {
        const double *part = i < nu ? u : xi;
        held[i] = part == NULL;
        w[i] = part ? part[i < nu ? i : i - nu] : last[i];
    }
    return mhe_vs_ekf_check_box(nw, w, box);
}

/* The variance of a held (missing) speed: its own inflated by factor^2, at least floor^2. */
static inline double mhe_vs_ekf_held_variance(double var, double factor, double floor)
{
    const double v = var * factor * factor;
    return v > floor * floor ? v : floor * floor;
}

/* A sigma below this fraction of its box is refused: its weight would overflow the solvers. */
#define MHE_VS_EKF_SIGMA_FLOOR 1e-9

/* Noise sigmas against the box of what they are sigmas of: finite (MHE_VS_EKF_NOT_FINITE), positive
 * (MHE_VS_EKF_BAD_ARGUMENT) and within [MHE_VS_EKF_SIGMA_FLOOR box, box] (MHE_VS_EKF_OUT_OF_RANGE): a sigma wider
 * than anything the box holds says nothing, and makes an estimator's covariance meaningless. */
static inline int mhe_vs_ekf_check_sigmas(int n, const double *sigma, const double *box)
{
    int i;
    if (!mhe_vs_ekf_all_finite(n, sigma)) return MHE_VS_EKF_NOT_FINITE;
    for (i = 0; i < n; ++i) {
        if (!(sigma[i] > 0.0)) return MHE_VS_EKF_BAD_ARGUMENT;
        if (!(sigma[i] <= box[i] && sigma[i] >= MHE_VS_EKF_SIGMA_FLOOR * box[i])) return MHE_VS_EKF_OUT_OF_RANGE;
    }
    return MHE_VS_EKF_OK;
}

/* Weights as inverse variances, checked as the sigmas 1 / sqrt(w) they stand for. */
static inline int mhe_vs_ekf_check_weights(int n, const double *w, const double *box)
{
    double sigma[16];
    int i;
    if (n > 16) return MHE_VS_EKF_BAD_ARGUMENT;
    if (!mhe_vs_ekf_all_finite(n, w)) return MHE_VS_EKF_NOT_FINITE;
    for (i = 0; i < n; ++i) sigma[i] = w[i] > 0.0 ? 1.0 / sqrt(w[i]) : w[i];
    return mhe_vs_ekf_check_sigmas(n, sigma, box);
}

/* The box of a measurement's rows: ranges up to max_range, angles up to pi. */
static inline void mhe_vs_ekf_measurement_box(int n, const int *angle_row, double max_range, double *box)
{
    int i;
    for (i = 0; i < n; ++i) box[i] = angle_row[i] ? MHE_VS_EKF_PI : max_range;
}

/* Caps every variance at box_i^2 by the congruence D P D (D diagonal, entries <= 1): P stays
 * symmetric positive definite; a variance beyond the box's carries no information, and left to
 * grow (a heading nothing measures) it would overflow. */
static inline void mhe_vs_ekf_cap_covariance(int n, double *P, const double *box)
{
    double d[16];
    int i, j;
    if (n > 16) return;
    for (i = 0; i < n; ++i) {
        const double v = P[i * n + i], cap = box[i] * box[i];
        d[i] = v > cap ? sqrt(cap / v) : 1.0;
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) P[i * n + j] *= d[i] * d[j];
    }
}

/* A covariance P (n x n): finite (MHE_VS_EKF_NOT_FINITE), symmetric to rounding (MHE_VS_EKF_BAD_ARGUMENT) and
 * positive definite (MHE_VS_EKF_NOT_POSITIVE_DEFINITE, by a Cholesky factorisation in scratch, n x n). */
static inline int mhe_vs_ekf_check_covariance(int n, const double *P, double *scratch)
{
    int i, j;
    if (!mhe_vs_ekf_all_finite(n * n, P)) return MHE_VS_EKF_NOT_FINITE;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < i; ++j) {
            const double a = P[i * n + j], b = P[j * n + i];
            if (fabs(a - b) > 1e-9 * (fabs(a) + fabs(b)) + 1e-300) return MHE_VS_EKF_BAD_ARGUMENT;
        }
    }
    for (i = 0; i < n * n; ++i) scratch[i] = P[i];
    return mhe_vs_ekf_cholesky(n, scratch);
}

/* A state's covariance: a covariance (mhe_vs_ekf_check_covariance) whose variances are within the
 * state box's squares (MHE_VS_EKF_OUT_OF_RANGE): a wider one is no information, only overflow. */
static inline int mhe_vs_ekf_check_state_covariance(int n, const double *P, const double *box,
                                             double *scratch)
{
    int i;
    const int status = mhe_vs_ekf_check_covariance(n, P, scratch);
    if (status != MHE_VS_EKF_OK) return status;
    for (i = 0; i < n; ++i) {
        if (!(P[i * n + i] <= box[i] * box[i])) return MHE_VS_EKF_OUT_OF_RANGE;
    }
    return MHE_VS_EKF_OK;
}

/* The Huber loss's IRLS weight of a residual of z sigmas: 1 within c sigmas, c / |z| outside. */
static inline double mhe_vs_ekf_huber_weight(double z, double c)
{
    const double a = fabs(z);
    return a > c ? c / a : 1.0;
}

/* Angle to (-pi, pi]; exact for angles already inside (the common case, a fast path). */
static inline double mhe_vs_ekf_wrap_angle(double a)
{
    if (a > MHE_VS_EKF_PI || a <= -MHE_VS_EKF_PI) {
        a = fmod(a + MHE_VS_EKF_PI, MHE_VS_EKF_TWO_PI);
        if (a <= 0.0) a += MHE_VS_EKF_TWO_PI;
        a -= MHE_VS_EKF_PI;
    }
    return a;
}

/* Up to this many turns mhe_vs_ekf_wrap_turns subtracts whole turns one at a time. */
#define MHE_VS_EKF_WRAP_TURNS_MAX 8

/* Angle to (-pi, pi] by whole turns, a turn at a time: exact where mhe_vs_ekf_wrap_angle rounds a + pi
 * (a - 2 pi has no rounding for a within two turns), for what a sensor reports; the example
 * program's sensors use it and loop/sensors.py does the same operations, so their measurements
 * agree to the bit. Bounded: beyond MHE_VS_EKF_WRAP_TURNS_MAX turns, mhe_vs_ekf_wrap_angle; not finite: a. */
static inline double mhe_vs_ekf_wrap_turns(double a)
{
    if (!(fabs(a) <= MHE_VS_EKF_WRAP_TURNS_MAX * MHE_VS_EKF_TWO_PI)) return isfinite(a) ? mhe_vs_ekf_wrap_angle(a) : a;
    while (a > MHE_VS_EKF_PI) a -= MHE_VS_EKF_TWO_PI;
    while (a <= -MHE_VS_EKF_PI) a += MHE_VS_EKF_TWO_PI;
    return a;
}

#ifdef __cplusplus
}
#endif

#endif
