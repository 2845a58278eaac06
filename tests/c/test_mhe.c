/* Unit test of c_runtime/mrs_mhe.inc and mrs_mhe_converged.inc, instantiated for a
 * linear-Gaussian toy model (affine dynamics in the state x and the speeds w = [u; xi], two
 * linear measurements, no angles, no bounds). For such a model one Gauss-Newton step is exact
 * and the arrival cost (an EKF step) is the exact prior, so at every sample:
 *   - x_q and its covariance equal a Kalman filter's (same prior and noise), also after the
 *     window shifts and with samples without a measurement (feedback with y = NULL), which the
 *     filter skips;
 *   - the arrival prior of the window equals the filter's prediction of its first sample;
 *   - the whole window (states and speeds, the RTS smoother's part) and the covariance of x_q
 *     equal the least-squares problem of the window solved densely;
 *   - the objective at the solution equals the GN model's minimum; more iterations change
 *     nothing.
 * And the status codes of call-order errors and of inputs that are not finite. */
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
#define NE 4
#define NS (NE + 1)
#define DT 0.1
#define SAMPLES 30
#define TOL_KF 1e-10

/* ---- the model (hand-written): x+ = A x + B [u; xi] + c, y = C x */

static const double Am[NX * NX] = {1.0, DT, -0.1 * DT, 0.98};
static const double Bm[NX * NW] = {0.5 * DT * DT, -DT, DT, 0.1};
static const double cm[NX] = {0.01, -0.02};
static const double Cm[NY * NX] = {1.0, 0.0, 1.0, -1.0};

static void model_step(const double *x, const double *v, double *xn)
{
    int i, j;
    for (i = 0; i < NX; ++i) {
        double s = cm[i];
        for (j = 0; j < NX; ++j) s += Am[i * NX + j] * x[j];
        for (j = 0; j < NW; ++j) s += Bm[i * NW + j] * v[j];
        xn[i] = s;
    }
}

static void mhe_dynamics(const double *x, const double *v, double *xn, double *F, double *G)
{
    model_step(x, v, xn);
    memcpy(F, Am, sizeof(Am));
    memcpy(G, Bm, sizeof(Bm));
}

static void mhe_measure(const double *x, double *h, double *H)
{
    h[0] = x[0];
    h[1] = x[0] - x[1];
    memcpy(H, Cm, sizeof(Cm));
}

static void mhe_initial_guess(const double *y, double *x)
{
    x[0] = y[0];
    x[1] = y[0] - y[1];
}

static const double odometry_sigma[NW] = {0.2, 0.1};
static const double measurement_sigma[NY] = {0.05, 0.1};
static const double odometry_weight_default[NW] = {25.0, 100.0};        /* 1 / sigma^2 */
static const double measurement_weight_default[NY] = {400.0, 100.0};
static const double initial_sigma_default[NX] = {0.5, 0.8};
static const double w_lower[NW] = {-1e20, -1e20};
static const double w_upper[NW] = {1e20, 1e20};
static const int bounded[NW] = {0, 0};
static const int angle_row[NY] = {0, 1};  /* row 0 a range (positive), row 1 an angle */
static const double speed_box[NW] = {10.0, 10.0};
static const double hold_sigma[NW] = {0.0, 0.0};   /* no floor: held sigmas HOLD_SIGMA_FACTOR times */
static const double state_box[NX] = {100.0, 100.0};

/* ---- the instantiation (what a generated robot header and source do) */

typedef struct test_mhe test_mhe;
#define MRS_WS_TYPE test_mhe
#define MRS_WS_NX NX
#define MRS_WS_NY NY
#define MRS_WS_NW NW
#define MRS_WS_NE NE
#define MRS_WS_STATE_BOUNDS 0
#include "mrs_mhe_workspace.inc"

size_t test_mhe_sizeof(void);
void test_mhe_init(test_mhe *e);
int test_mhe_set_noise(test_mhe *e, const double *odometry_sigma, const double *measurement_sigma);
int test_mhe_set_weights(test_mhe *e, const double *odometry_weight, const double *measurement_weight);
int test_mhe_set_iterations(test_mhe *e, int iterations);
int test_mhe_start(test_mhe *e, const double *y);
int test_mhe_set_heading(test_mhe *e, double phi);
int test_mhe_rotate_heading(test_mhe *e, double delta);
int test_mhe_set_prior(test_mhe *e, const double *xbar, const double *P0);
int test_mhe_preparation(test_mhe *e);
int test_mhe_feedback(test_mhe *e, const double *y, const double *u, const double *xi);
int test_mhe_iterate(test_mhe *e, int max_iter, double tol);
void test_mhe_get(test_mhe const *e, double *x, double *P);
int test_mhe_get_window(test_mhe const *e, double *x, double *w, double *xbar, double *P0);
int test_mhe_get_data(test_mhe const *e, double *y, double *odometry);
double test_mhe_cost(test_mhe const *e);
double test_mhe_model_cost(test_mhe const *e);
int test_mhe_window(test_mhe const *e);
int test_mhe_active_bounds(test_mhe const *e);
int test_mhe_last_iterations(test_mhe const *e);
int test_mhe_gated(test_mhe const *e);
int test_mhe_held(test_mhe const *e);
double test_mhe_preparation_time(test_mhe const *e);
double test_mhe_feedback_time(test_mhe const *e);

#define MHE test_mhe
#define MHE_FN(name) test_mhe_##name
#define HEADING 1
#define WEIGHT_POWER 2
#define DEFAULT_ITERATIONS 1
#define TOLERANCE 1e-10
#define STATE_BOUNDS 0
#define MIN_RANGE 0.01
#define MAX_RANGE 50.0
#define GATE_THRESHOLD 0.0   /* no gate, quadratic loss: the exact Kalman / dense solutions */
#define HOLD_SIGMA_FACTOR 3.0
#define HUBER 0.0
#define ROBUST 0
#define MAX_ITERATIONS 10000
#include "mrs_mhe.inc"
#include "mrs_mhe_converged.inc"

/* ---- the Kalman filter of the same model */

typedef struct {
    double x[NX], P[NX * NX];
} kf;

static void kf_predict(kf *f, const double *v)
{
    double xn[NX], AP[NX * NX], At[NX * NX], Bt[NW * NX], BQ[NX * NW], Q[NX * NX];
    int i, j;
    model_step(f->x, v, xn);
    memcpy(f->x, xn, sizeof(xn));
    ref_mul(NX, NX, NX, Am, f->P, AP);
    ref_transpose(NX, NX, Am, At);
    ref_mul(NX, NX, NX, AP, At, f->P);
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NW; ++j) BQ[i * NW + j] = Bm[i * NW + j] / odometry_weight_default[j];
    }
    ref_transpose(NX, NW, Bm, Bt);
    ref_mul(NX, NW, NX, BQ, Bt, Q);
    for (i = 0; i < NX * NX; ++i) f->P[i] += Q[i];
}

static void kf_update(kf *f, const double *y)
{
    double Ct[NX * NY], PCt[NX * NY], S[NY * NY], KT[NY * NX], CP[NY * NX], r[NY], P[NX * NX];
    int i, j;
    ref_transpose(NY, NX, Cm, Ct);
    ref_mul(NX, NX, NY, f->P, Ct, PCt);
    ref_mul(NY, NX, NY, Cm, PCt, S);
    for (i = 0; i < NY; ++i) S[i * NY + i] += 1.0 / measurement_weight_default[i];
    ref_mul(NY, NX, NX, Cm, f->P, CP);
    memcpy(KT, CP, sizeof(CP));  /* S K' = C P */
    CHECK(ref_solve(NY, NX, S, KT));
    for (i = 0; i < NY; ++i) {
        r[i] = y[i];
        for (j = 0; j < NX; ++j) r[i] -= Cm[i * NX + j] * f->x[j];
    }
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NY; ++j) f->x[i] += KT[j * NX + i] * r[j];
    }
    ref_mul(NX, NY, NX, PCt, KT, P);  /* P - P C' S^-1 C P */
    for (i = 0; i < NX * NX; ++i) f->P[i] -= P[i];
}

/* ---- the window's least-squares problem, dense: z = [x_0; w_0 .. w_{n-2}] */

#define NZ_MAX (NX + NE * NW)

/* The states of the window as affine functions of z: x_k = T[k] z + t[k]. */
static void window_states(int n, int nz, double T[NS][NX * NZ_MAX], double t[NS][NX])
{
    double z[NZ_MAX], x[NS][NX];
    int j, k, i;
    for (j = -1; j < nz; ++j) {
        memset(z, 0, sizeof(z));
        if (j >= 0) z[j] = 1.0;
        memcpy(x[0], z, sizeof(x[0]));
        for (k = 0; k + 1 < n; ++k) model_step(x[k], z + NX + k * NW, x[k + 1]);
        for (k = 0; k < n; ++k) {
            for (i = 0; i < NX; ++i) {
                if (j < 0) t[k][i] = x[k][i];
                else T[k][i * nz + j] = x[k][i] - t[k][i];
            }
        }
    }
}

/* Minimises ||x_0 - xbar||^2_{P0^-1} + sum_k valid ||y_k - C x_k||^2_V + sum_k ||w_k - odo_k||^2_W;
 * the window's states xs, speeds ws and the covariance Pn of its newest state. */
static void window_solve(int n, const double *xbar, const double *P0, double y[][NY],
                         const int *valid, double odo[][NW], double xs[][NX], double wsol[][NW],
                         double *Pn)
{
    const int nz = NX + (n - 1) * NW;
    static double T[NS][NX * NZ_MAX];
    double t[NS][NX], Nm[NZ_MAX * NZ_MAX], rhs[NZ_MAX], P0i[NX * NX], Pc[NX * NX];
    double Ninv[NZ_MAX * NZ_MAX], Nc[NZ_MAX * NZ_MAX], TN[NX * NZ_MAX];
    int i, j, k, a, b;
    window_states(n, nz, T, t);
    memset(Nm, 0, sizeof(Nm));
    memset(rhs, 0, sizeof(rhs));
    /* the prior: P0^-1 */
    memcpy(Pc, P0, sizeof(Pc));
    memset(P0i, 0, sizeof(P0i));
    for (i = 0; i < NX; ++i) P0i[i * NX + i] = 1.0;
    CHECK(ref_solve(NX, NX, Pc, P0i));
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) {
            Nm[i * nz + j] += P0i[i * NX + j];
            rhs[i] += P0i[i * NX + j] * xbar[j];
        }
    }
    /* the odometry */
    for (k = 0; k + 1 < n; ++k) {
        for (i = 0; i < NW; ++i) {
            const int v = NX + k * NW + i;
            Nm[v * nz + v] += odometry_weight_default[i];
            rhs[v] += odometry_weight_default[i] * odo[k][i];
        }
    }
    /* the measurements: rows C T_k with residual y_k - C t_k */
    for (k = 0; k < n; ++k) {
        double CT[NY * NZ_MAX], r[NY];
        if (!valid[k]) continue;
        for (i = 0; i < NY; ++i) {
            r[i] = y[k][i];
            for (a = 0; a < NX; ++a) r[i] -= Cm[i * NX + a] * t[k][a];
            for (j = 0; j < nz; ++j) {
                double s = 0.0;
                for (a = 0; a < NX; ++a) s += Cm[i * NX + a] * T[k][a * nz + j];
                CT[i * nz + j] = s;
            }
        }
        for (i = 0; i < NY; ++i) {
            for (a = 0; a < nz; ++a) {
                rhs[a] += CT[i * nz + a] * measurement_weight_default[i] * r[i];
                for (b = 0; b < nz; ++b) {
                    Nm[a * nz + b] += CT[i * nz + a] * measurement_weight_default[i] * CT[i * nz + b];
                }
            }
        }
    }
    memcpy(Nc, Nm, sizeof(Nm));
    CHECK(ref_solve(nz, 1, Nc, rhs));
    for (k = 0; k < n; ++k) {
        for (i = 0; i < NX; ++i) {
            double s = t[k][i];
            for (j = 0; j < nz; ++j) s += T[k][i * nz + j] * rhs[j];
            xs[k][i] = s;
        }
    }
    for (k = 0; k + 1 < n; ++k) {
        for (i = 0; i < NW; ++i) wsol[k][i] = rhs[NX + k * NW + i];
    }
    /* covariance of x_{n-1}: T N^-1 T' */
    memset(Ninv, 0, sizeof(Ninv));
    for (i = 0; i < nz; ++i) Ninv[i * nz + i] = 1.0;
    memcpy(Nc, Nm, sizeof(Nm));
    CHECK(ref_solve(nz, nz, Nc, Ninv));
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < nz; ++j) {
            double s = 0.0;
            for (a = 0; a < nz; ++a) s += T[n - 1][i * nz + a] * Ninv[a * nz + j];
            TN[i * nz + j] = s;
        }
    }
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) {
            double s = 0.0;
            for (a = 0; a < nz; ++a) s += TN[i * nz + a] * T[n - 1][j * nz + a];
            Pn[i * NX + j] = s;
        }
    }
}

/* ---- the tests */

static void truth_measurement(const double *x, double *y)
{
    y[0] = x[0] + measurement_sigma[0] * ref_rand();
    y[1] = x[0] - x[1] + measurement_sigma[1] * ref_rand();
}

static int has_measurement(int q)
{
    return !(q == 7 || q == 8 || q == 13 || q == 21);
}

static void test_against_kalman(void)
{
    static test_mhe e, e3;  /* real-time (1 GN iteration) and 3 iterations per sample */
    kf f;
    kf prior[SAMPLES + 1];  /* the filter's prediction of each sample (before its update) */
    double truth[NX] = {5.4, 0.7};  /* row 0 is a range: positive */
    double ys[SAMPLES + 1][NY], odos[SAMPLES + 1][NW];
    int valid[SAMPLES + 1];
    double x[NX], P[NX * NX], x3[NX];
    int q, i;

    test_mhe_init(&e);
    test_mhe_init(&e3);
    test_mhe_set_iterations(&e3, 3);
    CHECK_INT(test_mhe_sizeof(), sizeof(test_mhe));
    CHECK_NEAR(e.odometry_weight[1], 100.0, 0.0);
    /* set_noise with the sigmas the weights were made of gives the same weights */
    test_mhe_set_noise(&e3, odometry_sigma, measurement_sigma);
    CHECK_ARRAY_NEAR(NW, e3.odometry_weight, odometry_weight_default, 1e-14, "weights of set_noise");
    CHECK_ARRAY_NEAR(NY, e3.measurement_weight, measurement_weight_default, 1e-14,
                     "weights of set_noise");

    truth_measurement(truth, ys[0]);
    valid[0] = 1;
    CHECK_INT(test_mhe_start(&e, ys[0]), MRS_OK);
    CHECK_INT(test_mhe_start(&e3, ys[0]), MRS_OK);
    mhe_initial_guess(ys[0], f.x);
    memset(f.P, 0, sizeof(f.P));
    for (i = 0; i < NX; ++i) f.P[i * NX + i] = initial_sigma_default[i] * initial_sigma_default[i];
    prior[0] = f;
    kf_update(&f, ys[0]);
    test_mhe_get(&e, x, P);
    CHECK_ARRAY_NEAR(NX, x, f.x, TOL_KF, "x after start");
    CHECK_ARRAY_NEAR(NX * NX, P, f.P, TOL_KF, "P after start");
    CHECK_INT(test_mhe_window(&e), 1);

    for (q = 1; q <= SAMPLES; ++q) {
        const double u = 0.5 * sin(0.4 * q), xi = 0.3 * cos(0.25 * q);
        const double v[NW] = {u, xi};
        double wx[NS][NX], ww[NE][NW], xbar[NX], P0[NX * NX];
        double bx[NS][NX], bw[NE][NW], bP[NX * NX];
        char what[64];
        int n, k, status;
        model_step(truth, v, x);
        memcpy(truth, x, sizeof(x));
        odos[q][0] = u + odometry_sigma[0] * ref_rand();
        odos[q][1] = xi + odometry_sigma[1] * ref_rand();
        valid[q] = has_measurement(q);
        truth_measurement(truth, ys[q]);

        CHECK_INT(test_mhe_preparation(&e), MRS_OK);
        if (q == 10) CHECK_INT(test_mhe_preparation(&e), MRS_OK);  /* a repeat only relinearises */
        CHECK_INT(test_mhe_preparation(&e3), MRS_OK);
        status = test_mhe_feedback(&e, valid[q] ? ys[q] : NULL, &odos[q][0], &odos[q][1]);
        CHECK_INT(status, MRS_OK);
        status = test_mhe_feedback(&e3, valid[q] ? ys[q] : NULL, &odos[q][0], &odos[q][1]);
        CHECK_INT(status, MRS_OK);
        CHECK(test_mhe_preparation_time(&e) >= 0.0 && test_mhe_feedback_time(&e) >= 0.0);
        CHECK_INT(test_mhe_last_iterations(&e), 1);
        CHECK_INT(test_mhe_active_bounds(&e), 0);

        kf_predict(&f, odos[q]);
        prior[q] = f;
        if (valid[q]) kf_update(&f, ys[q]);

        test_mhe_get(&e, x, P);
        snprintf(what, sizeof(what), "x_q = Kalman filter's at sample %d", q);
        CHECK_ARRAY_NEAR(NX, x, f.x, TOL_KF, what);
        snprintf(what, sizeof(what), "P_q = Kalman filter's at sample %d", q);
        CHECK_ARRAY_NEAR(NX * NX, P, f.P, TOL_KF, what);
        CHECK(ref_symmetric(NX, P) && ref_positive_definite(NX, P));
        test_mhe_get(&e3, x3, NULL);
        snprintf(what, sizeof(what), "x_q of 3 GN iterations at sample %d", q);
        CHECK_ARRAY_NEAR(NX, x3, x, 1e-10, what);

        /* the window and its arrival prior */
        n = test_mhe_get_window(&e, &wx[0][0], &ww[0][0], xbar, P0);
        CHECK_INT(n, q + 1 < NS ? q + 1 : NS);
        CHECK_INT(test_mhe_window(&e), n);
        snprintf(what, sizeof(what), "arrival mean at sample %d", q);
        CHECK_ARRAY_NEAR(NX, xbar, prior[q + 1 - n].x, TOL_KF, what);
        snprintf(what, sizeof(what), "arrival covariance at sample %d", q);
        CHECK_ARRAY_NEAR(NX * NX, P0, prior[q + 1 - n].P, TOL_KF, what);
        {
            double yw[NS][NY], ow[NE][NW];
            int vw[NS];
            for (k = 0; k < n; ++k) {
                memcpy(yw[k], ys[q + 1 - n + k], sizeof(yw[k]));
                vw[k] = valid[q + 1 - n + k];
                if (k + 1 < n) memcpy(ow[k], odos[q + 2 - n + k], sizeof(ow[k]));
            }
            window_solve(n, xbar, P0, yw, vw, ow, bx, bw, bP);
        }
        snprintf(what, sizeof(what), "window states = dense solution at sample %d", q);
        CHECK_ARRAY_NEAR(n * NX, &wx[0][0], &bx[0][0], 1e-9, what);
        snprintf(what, sizeof(what), "window speeds = dense solution at sample %d", q);
        CHECK_ARRAY_NEAR((n - 1) * NW, &ww[0][0], &bw[0][0], 1e-9, what);
        snprintf(what, sizeof(what), "P_q = dense covariance at sample %d", q);
        CHECK_ARRAY_NEAR(NX * NX, P, bP, 1e-9, what);
        /* the window's data as given */
        {
            double yd[NS][NY], od[NE][NW];
            CHECK_INT(test_mhe_get_data(&e, &yd[0][0], &od[0][0]), n);
            if (valid[q]) CHECK_ARRAY_NEAR(NY, yd[n - 1], ys[q], 0.0, "newest measurement");
            CHECK_ARRAY_NEAR(NW, od[n - 2], odos[q], 0.0, "newest odometry");
        }
        /* linear model: the objective at the solution is the GN model's minimum */
        snprintf(what, sizeof(what), "cost = model cost at sample %d", q);
        {
            const double cost = test_mhe_cost(&e), model = test_mhe_model_cost(&e);
            CHECK_ARRAY_NEAR(1, &cost, &model, 1e-9, what);
        }
        if (q == 12) {
            /* converged already: further iterations stop at once and change nothing */
            double xi2[NX];
            CHECK_INT(test_mhe_iterate(&e, 5, 1e-8), MRS_OK);
            test_mhe_get(&e, xi2, NULL);
            CHECK_ARRAY_NEAR(NX, xi2, x, 1e-10, "x_q after iterate");
            CHECK(test_mhe_last_iterations(&e) <= 1);
        }
    }
}

static void test_call_order(void)
{
    static test_mhe e;
    const double y[NY] = {0.5, 0.1}, u = 0.1, xi = -0.2;
    double bad = NAN, ybad[NY] = {0.5, 0.1}, x[NX], xs[NX];
    test_mhe_init(&e);
    CHECK_INT(test_mhe_preparation(&e), MRS_NOT_STARTED);
    CHECK_INT(test_mhe_feedback(&e, y, &u, &xi), MRS_NOT_STARTED);
    CHECK_INT(test_mhe_iterate(&e, 3, 1e-10), MRS_NOT_STARTED);
    CHECK_NEAR(test_mhe_cost(&e), 0.0, 0.0);
    ybad[1] = NAN;
    CHECK_INT(test_mhe_start(&e, ybad), MRS_NOT_FINITE);
    CHECK_INT(test_mhe_preparation(&e), MRS_NOT_STARTED);
    CHECK_INT(test_mhe_start(&e, y), MRS_OK);
    CHECK_INT(test_mhe_feedback(&e, y, &u, &xi), MRS_NOT_PREPARED);
    CHECK_INT(test_mhe_preparation(&e), MRS_OK);
    CHECK_INT(test_mhe_iterate(&e, 3, 1e-10), MRS_NOT_PREPARED);  /* newest sample has no data */
    test_mhe_get(&e, xs, NULL);
    /* inputs that are not finite: refused, the sample stays prepared */
    CHECK_INT(test_mhe_feedback(&e, ybad, &u, &xi), MRS_NOT_FINITE);
    CHECK_INT(test_mhe_feedback(&e, y, &bad, &xi), MRS_NOT_FINITE);
    bad = INFINITY;
    CHECK_INT(test_mhe_feedback(&e, y, &u, &bad), MRS_NOT_FINITE);
    test_mhe_get(&e, x, NULL);
    CHECK_ARRAY_NEAR(NX, x, xs, 0.0, "x_q unchanged by refused feedback");
    CHECK_INT(test_mhe_feedback(&e, y, &u, &xi), MRS_OK);
    CHECK_INT(test_mhe_feedback(&e, y, &u, &xi), MRS_NOT_PREPARED);  /* twice */
    CHECK_INT(test_mhe_feedback(&e, NULL, &u, &xi), MRS_NOT_PREPARED);
    CHECK_INT(test_mhe_iterate(&e, 3, 1e-10), MRS_OK);
    CHECK_INT(test_mhe_preparation(&e), MRS_OK);
    CHECK_INT(test_mhe_feedback(&e, NULL, &u, &xi), MRS_OK);
    CHECK_INT(test_mhe_window(&e), 3);
    /* refused arguments: statuses, nothing changed */
    {
        static test_mhe before;
        const double zero[NW] = {0.0, 1.0}, P0bad[NX * NX] = {1.0, 2.0, 2.0, 1.0};
        double yr[NY] = {0.0, 0.1};
        memcpy(&before, &e, sizeof(e));
        CHECK_INT(test_mhe_iterate(&e, 0, 1e-10), MRS_BAD_ARGUMENT);
        CHECK_INT(test_mhe_iterate(&e, MAX_ITERATIONS + 1, 1e-10), MRS_BAD_ARGUMENT);
        CHECK_INT(test_mhe_iterate(&e, 3, NAN), MRS_BAD_ARGUMENT);
        CHECK_INT(test_mhe_iterate(&e, 3, 0.0), MRS_BAD_ARGUMENT);
        CHECK_INT(test_mhe_set_iterations(&e, 0), MRS_BAD_ARGUMENT);
        CHECK_INT(test_mhe_set_noise(&e, zero, measurement_sigma), MRS_BAD_ARGUMENT);
        CHECK_INT(test_mhe_set_weights(&e, odometry_weight_default, NULL), MRS_NULL_ARGUMENT);
        CHECK_INT(test_mhe_set_heading(&e, INFINITY), MRS_NOT_FINITE);
        CHECK_INT(test_mhe_rotate_heading(&e, 1e3), MRS_OUT_OF_RANGE);
        CHECK_INT(test_mhe_set_prior(&e, xs, P0bad), MRS_NOT_POSITIVE_DEFINITE);
        CHECK_INT(test_mhe_start(&e, yr), MRS_OUT_OF_RANGE);
        CHECK_INT(test_mhe_preparation(NULL), MRS_NULL_ARGUMENT);
        CHECK_INT(test_mhe_preparation(&e), MRS_OK);
        memcpy(&before, &e, sizeof(e));
        CHECK_INT(test_mhe_feedback(&e, yr, &u, &xi), MRS_OUT_OF_RANGE);
        bad = 11.0;
        CHECK_INT(test_mhe_feedback(&e, y, &bad, &xi), MRS_OUT_OF_RANGE);
        CHECK(memcmp(&before, &e, sizeof(e)) == 0);
        /* missing odometry: held, counted */
        CHECK_INT(test_mhe_feedback(&e, y, NULL, &xi), MRS_OK);
        CHECK_INT(test_mhe_held(&e), 1);
    }
}

int main(void)
{
    test_against_kalman();
    test_call_order();
    return check_report("test_mhe");
}
