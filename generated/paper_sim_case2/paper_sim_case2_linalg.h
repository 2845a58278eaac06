/* Small dense linear algebra for the generated solvers: row-major, sizes given at run time,
 * memory given by the caller. Nothing here allocates. */
#ifndef PAPER_SIM_CASE2_LINALG_H
#define PAPER_SIM_CASE2_LINALG_H

/* Status codes shared by every generated solver. */
enum {
    PAPER_SIM_CASE2_OK = 0,
    PAPER_SIM_CASE2_NOT_POSITIVE_DEFINITE = 10,
    PAPER_SIM_CASE2_NOT_FINITE = 11
};

/* C = A B with A m x k, B k x n. */
void paper_sim_case2_mat_mul(int m, int k, int n, const double *A, const double *B, double *C);
/* C = A B' with A m x k, B n x k. */
void paper_sim_case2_mat_mul_nt(int m, int k, int n, const double *A, const double *B, double *C);
/* A = (A + A') / 2 for A n x n: keeps covariances symmetric against rounding. */
void paper_sim_case2_symmetrize(int n, double *A);
/* In-place Cholesky A = L L' (lower triangle of A overwritten by L); PAPER_SIM_CASE2_NOT_POSITIVE_DEFINITE if not. */
int paper_sim_case2_cholesky(int n, double *A);
/* Solves L L' x = b in place (b becomes x), L from paper_sim_case2_cholesky. */
void paper_sim_case2_cholesky_solve(int n, const double *L, double *b);
/* 1 when all n entries are finite. */
int paper_sim_case2_all_finite(int n, const double *x);
/* Angle to (-pi, pi]. */
double paper_sim_case2_wrap_angle(double a);

#endif
