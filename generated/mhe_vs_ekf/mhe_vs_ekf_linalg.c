#include "mhe_vs_ekf_linalg.h"

#include <math.h>

void mhe_vs_ekf_mat_mul(int m, int k, int n, const double *A, const double *B, double *C)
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

void mhe_vs_ekf_mat_mul_nt(int m, int k, int n, const double *A, const double *B, double *C)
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

void mhe_vs_ekf_symmetrize(int n, double *A)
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

int mhe_vs_ekf_cholesky(int n, double *A)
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

void mhe_vs_ekf_cholesky_solve(int n, const double *L, double *b)
{
    int i, l;
    for (i = 0; i < n; ++i) {
        double s = b[i];
        for (l = 0; l < i; ++l) s -= L[i * n + l] * b[l];
        b[i] = s / L[i * n + i];
    }
    for (i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (l = i + 1; l < n; ++l) s -= L[l * n + i] * b[l];
        b[i] = s / L[i * n + i];
    }
}

int mhe_vs_ekf_all_finite(int n, const double *x)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!(x[i] - x[i] == 0.0)) return 0;
    }
    return 1;
}

double mhe_vs_ekf_wrap_angle(double a)
{
    return atan2(sin(a), cos(a));
}
