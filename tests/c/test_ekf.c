/* Unit test of c_runtime/mrs_ekf.inc: instantiated for a linear toy model (relative position
 * and speed of a robot, its acceleration command u and the observer's speed xi as odometry,
 * two linear measurements of which the second is flagged as an angle), the EKF must equal a
 * textbook Kalman filter step by step; its covariance stays symmetric and positive definite; a
 * measurement turned by a full circle changes nothing; NaN and inf inputs give MRS_NOT_FINITE
 * with the state unchanged; a singular innovation gives MRS_NOT_POSITIVE_DEFINITE. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "mrs_status.h"
#include "refmath.h"

#define NX 2
#define NU 1
#define NXI 1
#define NY 2
#define NW (NU + NXI)
#define DT 0.1
#define DAMP 0.95
#define STEPS 40

/* ---- the model the EKF is instantiated with (hand-written, linear) */

static void ekf_step(const double *x, const double *u, const double *xi, double *xn, double *F,
                     double *G)
{
    xn[0] = x[0] + DT * x[1] + 0.5 * DT * DT * u[0] - DT * xi[0];
    xn[1] = DAMP * x[1] + DT * u[0];
    F[0] = 1.0;  F[1] = DT;
    F[2] = 0.0;  F[3] = DAMP;
    G[0] = 0.5 * DT * DT;  G[1] = -DT;
    G[2] = DT;             G[3] = 0.0;
}

static void ekf_measure(const double *x, double *h, double *H)
{
    h[0] = x[0];
    h[1] = 0.5 * x[0] + x[1];
    H[0] = 1.0;  H[1] = 0.0;
    H[2] = 0.5;  H[3] = 1.0;
}

static void ekf_initial_guess(const double *y, double *x)
{
    x[0] = y[0];
    x[1] = y[1] - 0.5 * y[0];
}

static const double odometry_sigma_default[NW] = {0.3, 0.05};
static const double measurement_sigma_default[NY] = {0.05, 0.1};
static const double initial_sigma_default[NX] = {0.5, 1.0};
static const int angle_row[NY] = {0, 1};
static const double speed_box[NW] = {10.0, 10.0};
static const double hold_sigma[NW] = {0.0, 0.0};   /* no floor: held sigmas HOLD_SIGMA_FACTOR times */
static const double state_box[NX] = {100.0, 100.0};
#define MIN_RANGE 0.01
#define MAX_RANGE 50.0
#define GATE_THRESHOLD 18.420680743952364 /* chi2 2 dof, 0.9999 */
#define HOLD_SIGMA_FACTOR 3.0

/* ---- the instantiation (what a generated robot header and source do) */

typedef struct test_ekf test_ekf;
#define MRS_WS_TYPE test_ekf
#define MRS_WS_NX NX
#define MRS_WS_NY NY
#define MRS_WS_NW NW
#include "mrs_ekf_workspace.inc"

#define EKF test_ekf
#define EKF_FN(name) test_ekf_##name
size_t test_ekf_sizeof(void);
void test_ekf_init(test_ekf *e);
int test_ekf_set_noise(test_ekf *e, const double *odometry_sigma, const double *measurement_sigma);
int test_ekf_start(test_ekf *e, const double *y);
int test_ekf_set_state(test_ekf *e, const double *x, const double *P);
int test_ekf_predict(test_ekf *e, const double *u, const double *xi);
int test_ekf_update(test_ekf *e, const double *y);
void test_ekf_get(test_ekf const *e, double *x, double *P);
double test_ekf_solve_time(test_ekf const *e);
int test_ekf_gated(test_ekf const *e);
int test_ekf_held(test_ekf const *e);
int test_ekf_reacquired(test_ekf const *e);
#include "mrs_ekf.inc"

/* ---- the textbook Kalman filter */

typedef struct {
    double x[NX], P[NX * NX];
} kf;

static void kf_predict(kf *f, double u, double xi)
{
    const double A[NX * NX] = {1.0, DT, 0.0, DAMP};
    const double Gm[NX * NW] = {0.5 * DT * DT, -DT, DT, 0.0};
    double Q[NX * NX], AP[NX * NX], At[NX * NX], Gt[NW * NX], GW[NX * NW], x[NX];
    int i, j;
    x[0] = f->x[0] + DT * f->x[1] + 0.5 * DT * DT * u - DT * xi;
    x[1] = DAMP * f->x[1] + DT * u;
    memcpy(f->x, x, sizeof(x));
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NW; ++j) {
            GW[i * NW + j] = Gm[i * NW + j] * odometry_sigma_default[j] * odometry_sigma_default[j];
        }
    }
    ref_transpose(NX, NW, Gm, Gt);
    ref_mul(NX, NW, NX, GW, Gt, Q);
    ref_mul(NX, NX, NX, A, f->P, AP);
    ref_transpose(NX, NX, A, At);
    ref_mul(NX, NX, NX, AP, At, f->P);
    for (i = 0; i < NX * NX; ++i) f->P[i] += Q[i];
}

static void kf_update(kf *f, const double *y)
{
    const double H[NY * NX] = {1.0, 0.0, 0.5, 1.0};
    double Ht[NX * NY], PHt[NX * NY], S[NY * NY], KT[NY * NX], K[NX * NY], HP[NY * NX];
    double KH[NX * NX], IKH[NX * NX], P[NX * NX], r[NY];
    int i;
    ref_transpose(NY, NX, H, Ht);
    ref_mul(NX, NX, NY, f->P, Ht, PHt);
    ref_mul(NY, NX, NY, H, PHt, S);
    for (i = 0; i < NY; ++i) S[i * NY + i] += measurement_sigma_default[i] * measurement_sigma_default[i];
    ref_mul(NY, NX, NX, H, f->P, HP);
    memcpy(KT, HP, sizeof(HP));          /* S K' = H P */
    CHECK(ref_solve(NY, NX, S, KT));
    ref_transpose(NY, NX, KT, K);
    for (i = 0; i < NY; ++i) r[i] = y[i] - (i == 0 ? f->x[0] : 0.5 * f->x[0] + f->x[1]);
    for (i = 0; i < NX; ++i) f->x[i] += K[i * NY + 0] * r[0] + K[i * NY + 1] * r[1];
    ref_mul(NX, NY, NX, K, H, KH);
    for (i = 0; i < NX * NX; ++i) IKH[i] = (i % (NX + 1) == 0 ? 1.0 : 0.0) - KH[i];
    ref_mul(NX, NX, NX, IKH, f->P, P);
    memcpy(f->P, P, sizeof(P));
}

static void check_same(const test_ekf *e, const kf *f, const char *when)
{
    double x[NX], P[NX * NX];
    char what[64];
    test_ekf_get(e, x, P);
    snprintf(what, sizeof(what), "x %s", when);
    CHECK_ARRAY_NEAR(NX, x, f->x, 1e-12, what);
    snprintf(what, sizeof(what), "P %s", when);
    CHECK_ARRAY_NEAR(NX * NX, P, f->P, 1e-12, what);
    CHECK(ref_symmetric(NX, P));
    CHECK(ref_positive_definite(NX, P));
}

/* 1 when the filter's estimate and covariance are bitwise those given */
static int unchanged(const test_ekf *e, const double *x, const double *P)
{
    return memcmp(e->x, x, sizeof(e->x)) == 0 && memcmp(e->P, P, sizeof(e->P)) == 0;
}

static void test_against_kalman(void)
{
    test_ekf e;
    kf f;
    double truth[NX] = {5.2, -0.3}, y[NY], x0[NX];  /* row 0 is a range: positive */
    int k, i, status;
    test_ekf_init(&e);
    CHECK_INT(test_ekf_sizeof(), sizeof(test_ekf));
    for (i = 0; i < NX; ++i) {
        CHECK_NEAR(e.x[i], 0.0, 0.0);
        CHECK_NEAR(e.P[i * NX + i], initial_sigma_default[i] * initial_sigma_default[i], 1e-16);
    }
    CHECK_NEAR(e.odometry_var[0], 0.09, 1e-15);
    CHECK_NEAR(e.measurement_var[1], 0.01, 1e-15);
    y[0] = truth[0] + 0.05 * ref_rand();
    y[1] = 0.5 * truth[0] + truth[1] + 0.1 * ref_rand();
    CHECK_INT(test_ekf_start(&e, y), MRS_OK);
    ekf_initial_guess(y, f.x);
    memset(f.P, 0, sizeof(f.P));
    for (i = 0; i < NX; ++i) f.P[i * NX + i] = initial_sigma_default[i] * initial_sigma_default[i];
    check_same(&e, &f, "after start");
    for (k = 1; k <= STEPS; ++k) {
        const double u = 0.8 * sin(0.3 * k), xi = 0.2 + 0.1 * cos(0.2 * k);
        const double un = u + 0.3 * ref_rand(), xin = xi + 0.05 * ref_rand();
        char when[32];
        truth[0] += DT * truth[1] + 0.5 * DT * DT * u - DT * xi;
        truth[1] = DAMP * truth[1] + DT * u;
        status = test_ekf_predict(&e, &un, &xin);
        CHECK_INT(status, MRS_OK);
        kf_predict(&f, un, xin);
        snprintf(when, sizeof(when), "predict %d", k);
        check_same(&e, &f, when);
        CHECK(test_ekf_solve_time(&e) >= 0.0);
        if (k % 7 == 3) continue;  /* no measurement this sample */
        y[0] = truth[0] + 0.05 * ref_rand();
        y[1] = 0.5 * truth[0] + truth[1] + 0.1 * ref_rand();
        if (k % 5 == 0) {
            /* the angle row: a measurement a full turn away gives the same update */
            test_ekf turned = e;
            double yt[NY], xa[NX], Pa[NX * NX], xb[NX], Pb[NX * NX];
            yt[0] = y[0];
            yt[1] = y[1] + (k % 10 == 0 ? MRS_TWO_PI : -2.0 * MRS_TWO_PI);
            CHECK_INT(test_ekf_update(&turned, yt), MRS_OK);
            CHECK_INT(test_ekf_update(&e, y), MRS_OK);
            test_ekf_get(&turned, xa, Pa);
            test_ekf_get(&e, xb, Pb);
            CHECK_ARRAY_NEAR(NX, xa, xb, 1e-12, "x after a measurement turned by 2 pi");
            CHECK_ARRAY_NEAR(NX * NX, Pa, Pb, 0.0, "P after a measurement turned by 2 pi");
        } else {
            CHECK_INT(test_ekf_update(&e, y), MRS_OK);
        }
        kf_update(&f, y);
        snprintf(when, sizeof(when), "update %d", k);
        check_same(&e, &f, when);
    }
    /* the filter converged near the truth (a loose sanity bound) */
    test_ekf_get(&e, x0, NULL);
    CHECK(fabs(x0[0] - truth[0]) < 0.5 && fabs(x0[1] - truth[1]) < 0.5);
}

static void test_errors(void)
{
    test_ekf e;
    double y[NY] = {1.0, 0.2}, x[NX], P[NX * NX], u = 0.1, xi = 0.0, bad;
    const double zero_sigma[NY] = {0.0, 0.0};
    const double zeroP[NX * NX] = {0.0, 0.0, 0.0, 0.0};
    const double x1[NX] = {0.3, 0.4};
    double yb0[NY] = {1.0, 0.2};
    int i;
    test_ekf_init(&e);
    CHECK_INT(test_ekf_predict(&e, &u, &xi), MRS_NOT_STARTED);
    CHECK_INT(test_ekf_start(&e, y), MRS_OK);
    CHECK_INT(test_ekf_predict(&e, &u, &xi), MRS_OK);
    memcpy(x, e.x, sizeof(x));
    memcpy(P, e.P, sizeof(P));
    for (i = 0; i < 3; ++i) {
        double yb[NY];
        bad = i == 0 ? NAN : (i == 1 ? INFINITY : -INFINITY);
        CHECK_INT(test_ekf_predict(&e, &bad, &xi), MRS_NOT_FINITE);
        CHECK(unchanged(&e, x, P));
        CHECK_INT(test_ekf_predict(&e, &u, &bad), MRS_NOT_FINITE);
        CHECK(unchanged(&e, x, P));
        yb[0] = bad;
        yb[1] = 0.2;
        CHECK_INT(test_ekf_update(&e, yb), MRS_NOT_FINITE);
        CHECK(unchanged(&e, x, P));
        yb[0] = 1.0;
        yb[1] = bad;
        CHECK_INT(test_ekf_update(&e, yb), MRS_NOT_FINITE);
        CHECK(unchanged(&e, x, P));
        CHECK_INT(test_ekf_start(&e, yb), MRS_NOT_FINITE);
        CHECK(unchanged(&e, x, P));
    }
    /* refused arguments change nothing */
    CHECK_INT(test_ekf_set_noise(&e, odometry_sigma_default, zero_sigma), MRS_BAD_ARGUMENT);
    CHECK_INT(test_ekf_set_noise(&e, NULL, measurement_sigma_default), MRS_NULL_ARGUMENT);
    CHECK_INT(test_ekf_set_state(&e, x1, zeroP), MRS_NOT_POSITIVE_DEFINITE);
    CHECK_INT(test_ekf_update(NULL, y), MRS_NULL_ARGUMENT);
    CHECK_INT(test_ekf_start(&e, NULL), MRS_NULL_ARGUMENT);
    yb0[0] = 0.0;
    CHECK_INT(test_ekf_update(&e, yb0), MRS_OUT_OF_RANGE);
    yb0[0] = MAX_RANGE * 1.01;
    CHECK_INT(test_ekf_start(&e, yb0), MRS_OUT_OF_RANGE);
    bad = 11.0;
    CHECK_INT(test_ekf_predict(&e, &bad, &xi), MRS_OUT_OF_RANGE);
    CHECK(unchanged(&e, x, P));
    CHECK_INT(test_ekf_update(&e, NULL), MRS_OK); /* no measurement: nothing to do */
    CHECK(unchanged(&e, x, P));
    /* a filter that is certain and a noiseless measurement (set inside: the setters refuse
     * them): S = 0, the update cannot be made; the filter starts again from the measurement */
    memcpy(e.x, x1, sizeof(x1));
    memset(e.P, 0, sizeof(e.P));
    memset(e.measurement_var, 0, sizeof(e.measurement_var));
    CHECK_INT(test_ekf_update(&e, y), MRS_OK);
    CHECK_INT(test_ekf_reacquired(&e), 1);
    test_ekf_get(&e, x, P);
    CHECK(!unchanged(&e, x1, zeroP) && ref_positive_definite(NX, P));
    /* the filter still works afterwards */
    CHECK_INT(test_ekf_set_noise(&e, odometry_sigma_default, measurement_sigma_default), MRS_OK);
    CHECK_INT(test_ekf_predict(&e, &u, &xi), MRS_OK);
    CHECK_INT(test_ekf_update(&e, y), MRS_OK);
    test_ekf_get(&e, x, P);
    CHECK(mrs_all_finite(NX, x) && ref_positive_definite(NX, P));
    /* an outlier is gated (nothing changes, counted); missing odometry is held, inflated */
    memcpy(x, e.x, sizeof(x));
    memcpy(P, e.P, sizeof(P));
    yb0[0] = y[0] + 10.0;
    yb0[1] = y[1];
    i = test_ekf_gated(&e);
    CHECK_INT(test_ekf_update(&e, yb0), MRS_OK);
    CHECK(unchanged(&e, x, P));
    CHECK_INT(test_ekf_gated(&e), i + 1);
    {
        test_ekf given = e;
        double Pg[NX * NX];
        CHECK_INT(test_ekf_predict(&given, &u, &xi), MRS_OK);
        CHECK_INT(test_ekf_predict(&e, NULL, &xi), MRS_OK);
        CHECK_INT(test_ekf_held(&e), 1);
        CHECK_ARRAY_NEAR(NX, e.x, given.x, 1e-15, "held odometry: the last sample's");
        test_ekf_get(&given, NULL, Pg);
        CHECK(e.P[0] > Pg[0]);
    }
}

int main(void)
{
    test_against_kalman();
    test_errors();
    return check_report("test_ekf");
}
