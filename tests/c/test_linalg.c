/* Unit test of c_runtime/mrs_linalg.h and mrs_status.c: the dense kernels against plain loops
 * and Gaussian elimination (the solve, the squared Mahalanobis distance), wrap_angle's range
 * and periodicity, all_finite on NaN and inf, cholesky refusing matrices that are not positive
 * definite, and the status strings. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "mrs_linalg.h"
#include "mrs_status.h"
#include "refmath.h"

#define NN 6  /* size of the SPD test system */
#define NR 3  /* right-hand sides */

static void test_cholesky_solve(void)
{
    double Mx[NN * NN], A[NN * NN], L[NN * NN], B[NN * NR], X[NN * NR], AX[NN * NR];
    double Ag[NN * NN], Xg[NN * NR], LLt[NN * NN];
    int i, j, l;
    for (i = 0; i < NN * NN; ++i) Mx[i] = ref_rand();
    for (i = 0; i < NN * NR; ++i) B[i] = 3.0 * ref_rand();
    /* A = Mx Mx' + 0.5 I: symmetric positive definite */
    for (i = 0; i < NN; ++i) {
        for (j = 0; j < NN; ++j) {
            double s = i == j ? 0.5 : 0.0;
            for (l = 0; l < NN; ++l) s += Mx[i * NN + l] * Mx[j * NN + l];
            A[i * NN + j] = s;
        }
    }
    memcpy(L, A, sizeof(A));
    CHECK_INT(mrs_cholesky(NN, L), MRS_OK);
    /* the lower triangle is L with L L' = A, a positive diagonal */
    for (i = 0; i < NN; ++i) {
        CHECK(L[i * NN + i] > 0.0);
        for (j = 0; j < NN; ++j) {
            double s = 0.0;
            for (l = 0; l <= (i < j ? i : j); ++l) s += L[i * NN + l] * L[j * NN + l];
            LLt[i * NN + j] = s;
        }
    }
    CHECK_ARRAY_NEAR(NN * NN, LLt, A, 1e-13, "L L' = A");
    memcpy(X, B, sizeof(B));
    mrs_cholesky_solve(NN, NR, L, X);
    ref_mul(NN, NN, NR, A, X, AX);
    CHECK_ARRAY_NEAR(NN * NR, AX, B, 1e-12, "A (cholesky_solve B) = B");
    memcpy(Ag, A, sizeof(A));
    memcpy(Xg, B, sizeof(B));
    CHECK(ref_solve(NN, NR, Ag, Xg));
    CHECK_ARRAY_NEAR(NN * NR, X, Xg, 1e-10, "cholesky_solve = Gaussian elimination");
    /* one column at a time gives the same */
    for (j = 0; j < NR; ++j) {
        double b[NN];
        for (i = 0; i < NN; ++i) b[i] = B[i * NR + j];
        mrs_cholesky_solve(NN, 1, L, b);
        for (i = 0; i < NN; ++i) CHECK_NEAR(b[i], X[i * NR + j], 1e-14);
    }
    /* the squared Mahalanobis distance: b' A^-1 b from the Gaussian elimination's solution */
    {
        double b[NN], z[NN], ref = 0.0;
        for (i = 0; i < NN; ++i) b[i] = B[i * NR];
        for (i = 0; i < NN; ++i) ref += b[i] * Xg[i * NR];
        CHECK_NEAR(mrs_mahalanobis2(NN, L, b, z), ref, 1e-10 * fabs(ref));
        for (i = 0; i < NN; ++i) CHECK_NEAR(z[i], Xg[i * NR], 1e-10);
    }
    /* 1 x 1 */
    {
        double a = 4.0, b = 6.0;
        CHECK_INT(mrs_cholesky(1, &a), MRS_OK);
        CHECK_NEAR(a, 2.0, 0.0);
        mrs_cholesky_solve(1, 1, &a, &b);
        CHECK_NEAR(b, 1.5, 1e-16);
    }
}

static void test_cholesky_refuses(void)
{
    double indefinite[4] = {1.0, 2.0, 2.0, 1.0};   /* eigenvalues 3, -1 */
    double singular[9] = {1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    double negative[4] = {-1.0, 0.0, 0.0, 1.0};
    double zero[4] = {0.0, 0.0, 0.0, 0.0};
    double nan_diag[4] = {1.0, 0.0, 0.0, 0.0};
    double inf_off[4] = {1.0, 0.0, 0.0, 1.0};
    nan_diag[3] = NAN;
    inf_off[2] = INFINITY;
    CHECK_INT(mrs_cholesky(2, indefinite), MRS_NOT_POSITIVE_DEFINITE);
    CHECK_INT(mrs_cholesky(3, singular), MRS_NOT_POSITIVE_DEFINITE);
    CHECK_INT(mrs_cholesky(2, negative), MRS_NOT_POSITIVE_DEFINITE);
    CHECK_INT(mrs_cholesky(2, zero), MRS_NOT_POSITIVE_DEFINITE);
    CHECK_INT(mrs_cholesky(2, nan_diag), MRS_NOT_POSITIVE_DEFINITE);
    CHECK_INT(mrs_cholesky(2, inf_off), MRS_NOT_POSITIVE_DEFINITE);
}

static void test_mat_mul(void)
{
    enum { MM = 3, KK = 4, NC = 5 };
    double A[MM * KK], B[KK * NC], Bt[NC * KK], C[MM * NC], Cnt[MM * NC], R[MM * NC];
    int i, j, l;
    for (i = 0; i < MM * KK; ++i) A[i] = ref_rand();
    for (i = 0; i < KK * NC; ++i) B[i] = ref_rand();
    for (i = 0; i < KK; ++i) {
        for (j = 0; j < NC; ++j) Bt[j * KK + i] = B[i * NC + j];
    }
    for (i = 0; i < MM * NC; ++i) C[i] = Cnt[i] = 1e300; /* overwritten, not accumulated */
    mrs_mat_mul(MM, KK, NC, A, B, C);
    mrs_mat_mul_nt(MM, KK, NC, A, Bt, Cnt);
    for (i = 0; i < MM; ++i) {
        for (j = 0; j < NC; ++j) {
            double s = 0.0;
            for (l = 0; l < KK; ++l) s += A[i * KK + l] * B[l * NC + j];
            R[i * NC + j] = s;
        }
    }
    CHECK_ARRAY_NEAR(MM * NC, C, R, 1e-15, "mat_mul");
    CHECK_ARRAY_NEAR(MM * NC, Cnt, R, 1e-15, "mat_mul_nt");
    /* a known product: [1 2; 3 4] [5 6; 7 8] = [19 22; 43 50] */
    {
        const double a[4] = {1, 2, 3, 4}, b[4] = {5, 6, 7, 8}, bt[4] = {5, 7, 6, 8};
        const double want[4] = {19, 22, 43, 50};
        double c[4];
        mrs_mat_mul(2, 2, 2, a, b, c);
        CHECK_ARRAY_NEAR(4, c, want, 0.0, "mat_mul 2x2");
        mrs_mat_mul_nt(2, 2, 2, a, bt, c);
        CHECK_ARRAY_NEAR(4, c, want, 0.0, "mat_mul_nt 2x2");
    }
}

static void test_symmetrize(void)
{
    double A[16], S[16];
    int i, j;
    for (i = 0; i < 16; ++i) A[i] = S[i] = ref_rand();
    mrs_symmetrize(4, S);
    CHECK(ref_symmetric(4, S));
    for (i = 0; i < 4; ++i) {
        CHECK_NEAR(S[i * 4 + i], A[i * 4 + i], 0.0);
        for (j = 0; j < 4; ++j) CHECK_NEAR(S[i * 4 + j], 0.5 * (A[i * 4 + j] + A[j * 4 + i]), 1e-16);
    }
}

static void test_wrap_angle(void)
{
    int i;
    CHECK_NEAR(mrs_wrap_angle(0.0), 0.0, 0.0);
    CHECK(mrs_wrap_angle(MRS_PI) == MRS_PI);        /* the upper end belongs to the range */
    CHECK(mrs_wrap_angle(-MRS_PI) == MRS_PI);       /* the lower end does not */
    CHECK_NEAR(mrs_wrap_angle(3.0 * MRS_PI), MRS_PI, 1e-15);
    CHECK_NEAR(mrs_wrap_angle(-3.0 * MRS_PI), MRS_PI, 1e-15);
    CHECK_NEAR(mrs_wrap_angle(MRS_TWO_PI), 0.0, 1e-15);
    CHECK_NEAR(mrs_wrap_angle(7.0), 7.0 - MRS_TWO_PI, 1e-15);
    CHECK_NEAR(mrs_wrap_angle(-7.0), -7.0 + MRS_TWO_PI, 1e-15);
    for (i = -2000; i <= 2000; ++i) {
        const double a = 0.01 * i + 0.001 * ref_rand(); /* [-20, 20] */
        const double w = mrs_wrap_angle(a);
        const double turns = (a - w) / MRS_TWO_PI;
        CHECK(w > -MRS_PI && w <= MRS_PI);
        CHECK_NEAR(turns, floor(turns + 0.5), 1e-12);  /* a whole number of turns removed */
        if (a > -MRS_PI && a <= MRS_PI) CHECK(w == a); /* exact inside */
        /* periodic (away from the discontinuity at +-pi) */
        if (fabs(fabs(w) - MRS_PI) > 1e-9) {
            CHECK_NEAR(mrs_wrap_angle(a + MRS_TWO_PI), w, 1e-12);
            CHECK_NEAR(mrs_wrap_angle(a - 3.0 * MRS_TWO_PI), w, 1e-12);
        }
        CHECK_NEAR(mrs_wrap_angle(w), w, 0.0);          /* idempotent */
    }
}

static void test_wrap_turns(void)
{
    CHECK(mrs_wrap_turns(3.5) == 3.5 - MRS_TWO_PI);       /* exact: no rounding of a + pi */
    CHECK(mrs_wrap_turns(-3.5) == -3.5 + MRS_TWO_PI);
    CHECK(mrs_wrap_turns(MRS_PI) == MRS_PI && mrs_wrap_turns(-MRS_PI) == MRS_PI);
    CHECK(mrs_wrap_turns(1.25) == 1.25);
    CHECK(mrs_wrap_turns(20.0) == 20.0 - MRS_TWO_PI - MRS_TWO_PI - MRS_TWO_PI);
    CHECK_NEAR(mrs_wrap_turns(1e300), mrs_wrap_angle(1e300), 0.0);   /* bounded work */
    CHECK(isinf(mrs_wrap_turns(HUGE_VAL)) && isnan(mrs_wrap_turns(NAN)));
}

static void test_all_finite(void)
{
    double x[5] = {0.0, -1.0, 1e308, -1e-308, 3.0};
    int i;
    CHECK(mrs_all_finite(5, x));
    CHECK(mrs_all_finite(0, x));
    for (i = 0; i < 5; ++i) {
        const double keep = x[i];
        x[i] = NAN;
        CHECK(!mrs_all_finite(5, x));
        CHECK(mrs_all_finite(i, x));    /* only the first i entries are read */
        x[i] = INFINITY;
        CHECK(!mrs_all_finite(5, x));
        x[i] = -INFINITY;
        CHECK(!mrs_all_finite(5, x));
        x[i] = keep;
    }
    CHECK(mrs_all_finite(5, x));
}

static void test_status_strings(void)
{
    static const int codes[] = {
        MRS_OK, MRS_QP_INFEASIBLE, MRS_QP_MAX_ITER, MRS_QP_NOT_CONVEX, MRS_QP_BAD_INPUT,
        MRS_NOT_POSITIVE_DEFINITE, MRS_NOT_FINITE, MRS_NOT_PREPARED, MRS_NOT_CONVERGED,
        MRS_NOT_STARTED, MRS_BAD_ARGUMENT
    };
    const int n = (int)(sizeof(codes) / sizeof(codes[0]));
    const char *unknown = mrs_status_string(-1);
    int i, j;
    CHECK(unknown != NULL && unknown[0] != '\0');
    CHECK(strcmp(mrs_status_string(9999), unknown) == 0);
    CHECK(strcmp(mrs_status_string(5), unknown) == 0);
    CHECK_INT(MRS_OK, 0);
    for (i = 0; i < n; ++i) {
        const char *s = mrs_status_string(codes[i]);
        CHECK(s != NULL && s[0] != '\0');
        if (s == NULL) continue;
        CHECK(strcmp(s, unknown) != 0);
        for (j = 0; j < i; ++j) {
            CHECK(codes[i] != codes[j]);
            CHECK(strcmp(s, mrs_status_string(codes[j])) != 0);
        }
    }
}

int main(void)
{
    test_cholesky_solve();
    test_cholesky_refuses();
    test_mat_mul();
    test_symmetrize();
    test_wrap_angle();
    test_wrap_turns();
    test_all_finite();
    test_status_strings();
    return check_report("test_linalg");
}
