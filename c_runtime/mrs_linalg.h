/* Small dense linear algebra for the generated solvers: row-major, sizes given at run time,
 * memory given by the caller. Nothing here allocates. */
#ifndef MRS_LINALG_H
#define MRS_LINALG_H

/* Status codes shared by every generated solver. */
enum {
    MRS_OK = 0,
    MRS_NOT_POSITIVE_DEFINITE = 10,
    MRS_NOT_FINITE = 11
};

/* C = A B with A m x k, B k x n. */
void mrs_mat_mul(int m, int k, int n, const double *A, const double *B, double *C);
/* C = A B' with A m x k, B n x k. */
void mrs_mat_mul_nt(int m, int k, int n, const double *A, const double *B, double *C);
/* A = (A + A') / 2 for A n x n: keeps covariances symmetric against rounding. */
void mrs_symmetrize(int n, double *A);
/* In-place Cholesky A = L L' (lower triangle of A overwritten by L); MRS_NOT_POSITIVE_DEFINITE if not. */
int mrs_cholesky(int n, double *A);
/* Solves L L' x = b in place (b becomes x), L from mrs_cholesky. */
void mrs_cholesky_solve(int n, const double *L, double *b);
/* 1 when all n entries are finite. */
int mrs_all_finite(int n, const double *x);
/* Angle to (-pi, pi]. */
double mrs_wrap_angle(double a);

#endif
