/* Small dense linear algebra for the generated solvers: row-major, sizes given at run time,
 * memory given by the caller. Nothing here allocates. */
#ifndef MHE_VS_EKF_LINALG_H
#define MHE_VS_EKF_LINALG_H

/* Status codes shared by every generated solver. */
enum {
    MHE_VS_EKF_OK = 0,
    MHE_VS_EKF_NOT_POSITIVE_DEFINITE = 10,
    MHE_VS_EKF_NOT_FINITE = 11
};

/* C = A B with A m x k, B k x n. */
void mhe_vs_ekf_mat_mul(int m, int k, int n, const double *A, const double *B, double *C);
/* C = A B' with A m x k, B n x k. */
void mhe_vs_ekf_mat_mul_nt(int m, int k, int n, const double *A, const double *B, double *C);
/* A = (A + A') / 2 for A n x n: keeps covariances symmetric against rounding. */
void mhe_vs_ekf_symmetrize(int n, double *A);
/* In-place Cholesky A = L L' (lower triangle of A overwritten by L); MHE_VS_EKF_NOT_POSITIVE_DEFINITE if not. */
int mhe_vs_ekf_cholesky(int n, double *A);
/* Solves L L' x = b in place (b becomes x), L from mhe_vs_ekf_cholesky. */
void mhe_vs_ekf_cholesky_solve(int n, const double *L, double *b);
/* 1 when all n entries are finite. */
int mhe_vs_ekf_all_finite(int n, const double *x);
/* Angle to (-pi, pi]. */
double mhe_vs_ekf_wrap_angle(double a);

#endif
