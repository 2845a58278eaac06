/* Unit test of c_runtime/mrs_estimator.inc, the policy layer over a robot's MHE and EKF. It is
 * instantiated over mock estimators written here, whose behaviour is known exactly: the mock
 * MHE's cost has two basins in the heading (the true one at cost 0, a wrong one at cost
 * WRONG_COST), a feedback moves the heading half-way to its basin's centre and iterate() all
 * the way. Checked: the call order it imposes (NOT_STARTED, BAD_ARGUMENT), eq. 14 per
 * hypothesis with the heading prior flattened, the reported estimate is the lowest-cost
 * hypothesis' and its covariance the Gaussian mixture computed here, the reduction at
 * KEEP_UNTIL samples (both hypotheses start in the wrong basin, on either side of +-pi: only a
 * turned restart finds the true heading), the single MHE iterated beyond its feedback only on
 * a sample whose step was not settled (the mock's step: the heading's move over a sigma of 0.05),
 * and the EKF mode
 * (predict, update unless y is NULL, status passed on). */
#include <math.h>
#include <string.h>

#include "check.h"
#include "mrs_linalg.h"
#include "mrs_modes.h"
#include "mrs_status.h"
#include "refmath.h"

#define NX 3
#define HEADING 2
#define TRUE_HEADING 2.0
#define WRONG_HEADING 3.0
#define WRONG_COST 0.5

/* ---- the mock MHE */

typedef struct {
    double x[NX], P[NX * NX], xbar[NX], P0[NX * NX];
    double odometry_sigma0, measurement_sigma0, step;
    int started, prepared, feedbacks, preparations, iterations, held;
    int linearised;   /* a real MHE's: the estimator clears it when it shares the scratch */
    double F[1];      /* a real MHE's scratch starts at F: not kept per hypothesis */
} mock_mhe;

static double basin(double phi)
{
    return fabs(mrs_wrap_angle(phi - TRUE_HEADING)) <= fabs(mrs_wrap_angle(phi - WRONG_HEADING))
        ? TRUE_HEADING : WRONG_HEADING;
}

static void mock_mhe_init(mock_mhe *m) { memset(m, 0, sizeof(*m)); }

static int mock_mhe_set_noise(mock_mhe *m, const double *odometry_sigma,
                              const double *measurement_sigma)
{
    if (!(odometry_sigma[0] > 0.0)) return MRS_BAD_ARGUMENT;
    m->odometry_sigma0 = odometry_sigma[0];
    m->measurement_sigma0 = measurement_sigma[0];
    return MRS_OK;
}

/* The mock gates no measurement; odometry it is not given counts as held. */
static int mock_mhe_gated(mock_mhe const *m) { (void)m; return 0; }
static int mock_mhe_held(mock_mhe const *m) { return m->held; }
static int mock_mhe_reacquired(mock_mhe const *m) { (void)m; return 0; }

static int mock_mhe_start(mock_mhe *m, const double *y)
{
    int i;
    if (!mrs_all_finite(2, y)) return MRS_NOT_FINITE;
    memset(m->P, 0, sizeof(m->P));
    memset(m->P0, 0, sizeof(m->P0));
    m->x[0] = y[0];
    m->x[1] = y[1];
    m->x[2] = 0.0;
    for (i = 0; i < NX; ++i) {
        m->P[i * NX + i] = 0.01 * (i + 1);
        m->P0[i * NX + i] = 1.0 + i;
    }
    m->P[0 * NX + 2] = m->P[2 * NX + 0] = 0.002;
    m->P0[0 * NX + 2] = m->P0[2 * NX + 0] = 0.3;  /* correlated with the heading: flattened */
    m->P0[0 * NX + 1] = m->P0[1 * NX + 0] = 0.2;  /* not: kept */
    memcpy(m->xbar, m->x, sizeof(m->x));
    m->started = 1;
    return MRS_OK;
}

static void mock_mhe_set_heading(mock_mhe *m, double phi)
{
    m->x[HEADING] = phi;
    m->xbar[HEADING] = phi;
}

static int mock_mhe_rotate_heading(mock_mhe *m, double delta)
{
    m->x[HEADING] += delta;
    return MRS_OK;
}

static int mock_mhe_get_window(mock_mhe const *m, double *x, double *w, double *xbar, double *P0)
{
    if (x) memcpy(x, m->x, sizeof(m->x));
    (void)w;
    if (xbar) memcpy(xbar, m->xbar, sizeof(m->xbar));
    if (P0) memcpy(P0, m->P0, sizeof(m->P0));
    return 1;
}

static void mock_mhe_set_prior(mock_mhe *m, const double *xbar, const double *P0)
{
    memcpy(m->xbar, xbar, sizeof(m->xbar));
    memcpy(m->P0, P0, sizeof(m->P0));
}

static int mock_mhe_preparation(mock_mhe *m)
{
    if (!m->started) return MRS_NOT_STARTED;
    m->prepared = 1;
    ++m->preparations;
    return MRS_OK;
}

static int mock_mhe_feedback(mock_mhe *m, const double *y, const double *u, const double *xi)
{
    (void)xi;
    if (!m->started) return MRS_NOT_STARTED;
    if (!m->prepared) return MRS_NOT_PREPARED;
    m->prepared = 0;
    ++m->feedbacks;
    if (y) m->x[0] = 0.5 * (m->x[0] + y[0]);
    if (u) m->x[1] += u[0];
    m->held += !u;
    m->step = 0.5 * mrs_wrap_angle(basin(m->x[HEADING]) - m->x[HEADING]);
    m->x[HEADING] += m->step;
    m->step = fabs(m->step);
    m->P[HEADING * NX + HEADING] *= 0.8;
    return MRS_OK;
}

static int mock_mhe_set_hold(mock_mhe *m, const double *u)
{
    (void)m;
    (void)u;
    return MRS_OK;
}

static int mock_mhe_iterate(mock_mhe *m, int max_iter, double tol)
{
    (void)max_iter;
    (void)tol;
    if (m->prepared) return MRS_NOT_PREPARED;
    ++m->iterations;
    m->x[HEADING] = basin(m->x[HEADING]);
    return MRS_OK;
}

static int mock_mhe_last_iterations(mock_mhe const *m)
{
    (void)m;
    return 1;   /* the mock's iterate converges at once */
}

static double mock_mhe_step_sigmas(mock_mhe const *m) { return m->step / 0.05; }

static double mock_mhe_cost(mock_mhe const *m)
{
    const double c = basin(m->x[HEADING]), d = mrs_wrap_angle(m->x[HEADING] - c);
    return d * d + (c == WRONG_HEADING ? WRONG_COST : 0.0);
}

static void mock_mhe_get(mock_mhe const *m, double *x, double *P)
{
    if (x) memcpy(x, m->x, sizeof(m->x));
    if (P) memcpy(P, m->P, sizeof(m->P));
}

/* ---- the mock EKF */

typedef struct {
    double x[NX], P[NX * NX];
    double odometry_sigma0, hold;
    int predicts, updates, gated;
} mock_ekf;

static void mock_ekf_init(mock_ekf *f) { memset(f, 0, sizeof(*f)); }

static int mock_ekf_set_noise(mock_ekf *f, const double *odometry_sigma,
                              const double *measurement_sigma)
{
    (void)measurement_sigma;
    if (!(odometry_sigma[0] > 0.0)) return MRS_BAD_ARGUMENT;
    f->odometry_sigma0 = odometry_sigma[0];
    return MRS_OK;
}

/* The mock EKF gates a measurement of a negative range; it counts no held odometry. */
static int mock_ekf_gated(mock_ekf const *f) { return f->gated; }
static int mock_ekf_held(mock_ekf const *f) { (void)f; return 0; }
static int mock_ekf_reacquired(mock_ekf const *f) { (void)f; return 0; }

static int mock_ekf_start(mock_ekf *f, const double *y)
{
    int i;
    if (!mrs_all_finite(2, y)) return MRS_NOT_FINITE;
    f->x[0] = y[0];
    f->x[1] = y[1];
    f->x[2] = 0.7;
    memset(f->P, 0, sizeof(f->P));
    for (i = 0; i < NX; ++i) f->P[i * NX + i] = 0.5;
    return MRS_OK;
}

/* Missing odometry (NULL) is held at set_hold's value (the observer's at 0). */
static int mock_ekf_set_hold(mock_ekf *f, const double *u)
{
    f->hold = u[0];
    return MRS_OK;
}

static int mock_ekf_predict(mock_ekf *f, const double *u, const double *xi)
{
    ++f->predicts;
    f->x[1] += (u ? u[0] : f->hold) - (xi ? xi[0] : 0.0);
    return MRS_OK;
}

static int mock_ekf_update(mock_ekf *f, const double *y)
{
    ++f->updates;
    f->gated += y[0] < 0.0;
    if (y[0] < 0.0) return MRS_NOT_POSITIVE_DEFINITE;
    f->x[0] = 0.5 * (f->x[0] + y[0]);
    return MRS_OK;
}

static void mock_ekf_get(mock_ekf const *f, double *x, double *P)
{
    if (x) memcpy(x, f->x, sizeof(f->x));
    if (P) memcpy(P, f->P, sizeof(f->P));
}

/* ---- the instantiation (what a generated robot estimator header and source do) */

#define HYPOTHESES 2
#define KEEP_UNTIL 5
#define RESTARTS 4
#define REFINE_ITERATIONS 30
#define REFINE_TOLERANCE 1e-9
#define STARTUP_ITERATIONS 1000   /* the whole reduction within the sample that starts it */
#define FLAT_HEADING_SIGMA 100.0
#define SAMPLE_ITERATIONS 3
#define SETTLED_SIGMAS 3.0
#define SAMPLE_TOLERANCE 1e-9
#define SAMPLE_RESTARTS 0
#define DEFAULT_KIND MRS_ESTIMATE_MHE

static const double hypothesis_heading[HYPOTHESES] = {2.9, -3.1};  /* across +-pi */
/* what the station's data are screened against: y = (range, bearing), one robot speed (u[0]
 * counts as the turn rate: no linear speed), one observer speed */
#define NY 2
#define NU 1
#define NXI 1
#define NW (NU + NXI)
#define DT 1.0
#define MIN_RANGE 0.01
#define MAX_RANGE 50.0
#define ROBOT_SPEED 1.0
#define JUMP_SIGMAS 5.0
static const int angle_row[NY] = {0, 1};
static const double speed_box[NW] = {10.0, 10.0};
static const int observer_axis[3] = {-1, -1, -1};   /* the observer only turns */
/* the jump gate's sigmas until set_noise: 0.5 for the robot's speed (counted as linear here),
 * none for the observer's; 0.1 in range, 0.05 in bearing */
static const int robot_linear[NU] = {1};
static const double initial_odometry_sigma[NW] = {0.5, 0.0};
static const double initial_measurement_sigma[NY] = {0.1, 0.05};

typedef struct test_estimator test_estimator;
#define MRS_WS_TYPE test_estimator
#define MRS_WS_MHE mock_mhe
#define MRS_WS_EKF mock_ekf
#define MRS_WS_NX NX
#define MRS_WS_HYPOTHESES HYPOTHESES
#define MRS_WS_NXI NXI
#include "mrs_estimator_workspace.inc"

size_t test_estimator_sizeof(void);
void test_estimator_init(test_estimator *e);
int test_estimator_set_kind(test_estimator *e, int kind);
int test_estimator_set_noise(test_estimator *e, const double *odometry_sigma,
                             const double *measurement_sigma);
int test_estimator_gated(test_estimator const *e);
int test_estimator_held(test_estimator const *e);
int test_estimator_reacquired(test_estimator const *e);
int test_estimator_start(test_estimator *e, const double *y);
int test_estimator_feedback(test_estimator *e, const double *y, const double *u, const double *xi);
int test_estimator_preparation(test_estimator *e);
int test_estimator_set_hold(test_estimator *e, const double *u);
void test_estimator_get(test_estimator const *e, double *x, double *P);
int test_estimator_status(test_estimator const *e);
int test_estimator_started(test_estimator const *e);
int test_estimator_hypotheses(test_estimator const *e);
int test_estimator_reductions(test_estimator const *e);
int test_estimator_sample_iterations(test_estimator const *e);
double test_estimator_cost(test_estimator const *e);
double test_estimator_feedback_time(test_estimator const *e);
double test_estimator_preparation_time(test_estimator const *e);

#define ESTIMATOR test_estimator
#define ESTIMATOR_FN(name) test_estimator_##name
#define MHE mock_mhe
#define MHE_CALL(name) mock_mhe_##name
#define EKF_CALL(name) mock_ekf_##name
#include "mrs_estimator.inc"

/* ---- the tests */

/* MHE p (of HYPOTHESES + 1) as it is: the resident one, or a copy of what it keeps. */
static const mock_mhe *mhe_state(const test_estimator *e, int p)
{
    static mock_mhe copy[HYPOTHESES + 1];
    if (p == e->resident) return &e->mhe;
    memcpy(&copy[p], e->kept[e->home[p]], KEPT_BYTES);
    return &copy[p];
}

static const mock_mhe *live_mhe(const test_estimator *e, int h)
{
    return mhe_state(e, e->slot[h]);
}

/* The reported estimate: the lowest-cost live hypothesis, covariance their Gaussian mixture. */
static void expected_report(const test_estimator *e, int live, double *x, double *P, double *cost)
{
    double J[HYPOTHESES], w[HYPOTHESES], sum = 0.0;
    int h, i, j, best = 0;
    for (h = 0; h < HYPOTHESES; ++h) J[h] = HUGE_VAL;
    for (h = 0; h < live && h < HYPOTHESES; ++h) {
        J[h] = mock_mhe_cost(live_mhe(e, h));
        if (J[h] < J[best]) best = h;
    }
    memcpy(x, live_mhe(e, best)->x, sizeof(double) * NX);
    *cost = J[best];
    if (live == 1) {
        memcpy(P, live_mhe(e, best)->P, sizeof(double) * NX * NX);
        return;
    }
    for (h = 0; h < live; ++h) {
        w[h] = exp(-0.5 * (J[h] - J[best]));
        sum += w[h];
    }
    memset(P, 0, sizeof(double) * NX * NX);
    for (h = 0; h < live; ++h) {
        const mock_mhe *m = live_mhe(e, h);
        double d[NX];
        for (i = 0; i < NX; ++i) d[i] = m->x[i] - x[i];
        d[HEADING] = mrs_wrap_angle(d[HEADING]);
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) P[i * NX + j] += w[h] / sum * (m->P[i * NX + j] + d[i] * d[j]);
        }
    }
}

static void test_mhe_mode(void)
{
    static test_estimator e;
    const double y0[2] = {1.0, 2.0};
    const double sig_o[2] = {0.3, 0.4}, sig_m[2] = {0.05, 0.06};
    double x[NX], P[NX * NX], xw[NX], Pw[NX * NX], cost, u = 0.1, xi = 0.0;
    int h, q, counts[HYPOTHESES + 1];
    test_estimator_init(&e);
    CHECK_INT(test_estimator_sizeof(), sizeof(test_estimator));
    CHECK_INT(test_estimator_started(&e), 0);
    CHECK_INT(test_estimator_hypotheses(&e), HYPOTHESES);
    CHECK_INT(test_estimator_feedback(&e, y0, &u, &xi), MRS_NOT_STARTED);
    CHECK_INT(test_estimator_preparation(&e), MRS_NOT_STARTED);
    CHECK_INT(test_estimator_set_kind(&e, 7), MRS_BAD_ARGUMENT);
    CHECK_INT(test_estimator_set_kind(&e, MRS_ESTIMATE_EXTERNAL), MRS_BAD_ARGUMENT);
    CHECK_INT(test_estimator_set_noise(&e, sig_o, sig_m), MRS_OK);
    {   /* a sigma every solver refuses: nothing changed */
        const double zero[2] = {0.0, 0.4};
        CHECK_INT(test_estimator_set_noise(&e, zero, sig_m), MRS_BAD_ARGUMENT);
    }
    for (h = 0; h <= HYPOTHESES; ++h) {
        CHECK_NEAR(mhe_state(&e, h)->odometry_sigma0, 0.3, 0.0);
        CHECK_NEAR(mhe_state(&e, h)->measurement_sigma0, 0.05, 0.0);
    }
    CHECK_NEAR(e.ekf.odometry_sigma0, 0.3, 0.0);

    {   /* a failed start leaves it not started: the next measurement starts it */
        const double ynan[2] = {NAN, 2.0};
        CHECK_INT(test_estimator_start(&e, ynan), MRS_NOT_FINITE);
        CHECK_INT(test_estimator_started(&e), 0);
    }
    CHECK_INT(test_estimator_start(&e, y0), MRS_OK);
    CHECK_INT(test_estimator_started(&e), 1);
    for (h = 0; h < HYPOTHESES; ++h) {
        const mock_mhe *m = live_mhe(&e, h);
        CHECK(m->started);
        CHECK_NEAR(m->x[HEADING], hypothesis_heading[h], 0.0);
        CHECK_NEAR(m->xbar[HEADING], hypothesis_heading[h], 0.0);
        /* the heading's prior is flat and uncorrelated; the rest kept */
        CHECK_NEAR(m->P0[HEADING * NX + HEADING], FLAT_HEADING_SIGMA * FLAT_HEADING_SIGMA, 0.0);
        CHECK_NEAR(m->P0[0 * NX + HEADING], 0.0, 0.0);
        CHECK_NEAR(m->P0[HEADING * NX + 0], 0.0, 0.0);
        CHECK_NEAR(m->P0[0 * NX + 1], 0.2, 0.0);
        CHECK_NEAR(m->P0[1 * NX + 1], 2.0, 0.0);
    }
    CHECK(!mhe_state(&e, e.slot[HYPOTHESES])->started);  /* the spare */
    test_estimator_get(&e, x, NULL);
    CHECK_ARRAY_NEAR(NX, x, live_mhe(&e, 0)->x, 0.0, "estimate after start");

    for (q = 1; q <= 8; ++q) {
        const double y[2] = {1.0 + 0.1 * q, 2.0};
        const int live = test_estimator_hypotheses(&e);
        char what[64];
        CHECK_INT(test_estimator_preparation(&e), MRS_OK);
        CHECK_INT(test_estimator_feedback(&e, q == 3 ? NULL : y, q == 4 ? NULL : &u, &xi),
                  MRS_OK);
        CHECK_INT(test_estimator_held(&e), q >= 4);  /* once, not once per hypothesis */
        CHECK_INT(test_estimator_status(&e), MRS_OK);
        CHECK(test_estimator_feedback_time(&e) >= 0.0 && test_estimator_preparation_time(&e) >= 0.0);
        if (q + 1 < KEEP_UNTIL) {
            CHECK_INT(test_estimator_hypotheses(&e), HYPOTHESES);
            CHECK_INT(test_estimator_reductions(&e), 0);
            expected_report(&e, live, xw, Pw, &cost);
            test_estimator_get(&e, x, P);
            snprintf(what, sizeof(what), "estimate of the best hypothesis at sample %d", q);
            CHECK_ARRAY_NEAR(NX, x, xw, 0.0, what);
            snprintf(what, sizeof(what), "mixture covariance at sample %d", q);
            CHECK_ARRAY_NEAR(NX * NX, P, Pw, 1e-14, what);
            CHECK_NEAR(test_estimator_cost(&e), cost, 0.0);
            CHECK(cost > WRONG_COST);  /* both hypotheses are in the wrong basin */
        } else {
            /* reduced: one hypothesis, turned into the true basin by a restart */
            CHECK_INT(test_estimator_hypotheses(&e), 1);
            CHECK_INT(test_estimator_reductions(&e), 1);
            test_estimator_get(&e, x, P);
            CHECK_NEAR(mrs_wrap_angle(x[HEADING] - TRUE_HEADING), 0.0, 1e-12);
            CHECK_NEAR(test_estimator_cost(&e), 0.0, 1e-12);
            CHECK_ARRAY_NEAR(NX, x, live_mhe(&e, 0)->x, 0.0, "estimate after the reduction");
            CHECK_ARRAY_NEAR(NX * NX, P, live_mhe(&e, 0)->P, 0.0, "covariance after the reduction");
            if (q + 1 == KEEP_UNTIL) {
                for (h = 0; h <= HYPOTHESES; ++h) counts[h] = mhe_state(&e, h)->feedbacks;
            }
        }
    }
    /* only the kept hypothesis ran after the reduction */
    for (h = 0; h <= HYPOTHESES; ++h) {
        CHECK_INT(mhe_state(&e, h)->feedbacks, counts[h] + (h == e.slot[0] ? 8 - (KEEP_UNTIL - 1) : 0));
    }
    CHECK(live_mhe(&e, 0)->iterations >= 1);
}

/* After the reduction the kept MHE is at its basin's centre: a feedback's step is 0 (settled)
 * and nothing more is spent; a window knocked off it takes a step above SETTLED_SIGMAS and is
 * iterated on in that sample only. */
static void test_settle(void)
{
    static test_estimator e;
    const double y[2] = {1.0, 2.0};
    double u = 0.1, xi = 0.0;
    int q, iterations;
    test_estimator_init(&e);
    CHECK_INT(test_estimator_start(&e, y), MRS_OK);
    for (q = 1; q < KEEP_UNTIL; ++q) {
        CHECK_INT(test_estimator_preparation(&e), MRS_OK);
        CHECK_INT(test_estimator_feedback(&e, y, &u, &xi), MRS_OK);
    }
    CHECK_INT(test_estimator_hypotheses(&e), 1);
    CHECK_INT(test_estimator_sample_iterations(&e), 0);  /* none while hypotheses compete */
    iterations = live_mhe(&e, 0)->iterations;
    for (q = 0; q < 3; ++q) {   /* settled: the feedback alone */
        CHECK_INT(test_estimator_preparation(&e), MRS_OK);
        CHECK_INT(test_estimator_feedback(&e, y, &u, &xi), MRS_OK);
    }
    CHECK_INT(test_estimator_sample_iterations(&e), 0);
    CHECK_INT(live_mhe(&e, 0)->iterations, iterations);
    CHECK_INT(e.resident, e.slot[0]);     /* the single MHE is the resident one */
    e.mhe.x[HEADING] += 0.4;              /* knocked off: a step of 0.2, 4 sigmas */
    for (q = 0; q < 3; ++q) {
        CHECK_INT(test_estimator_preparation(&e), MRS_OK);
        CHECK_INT(test_estimator_feedback(&e, y, &u, &xi), MRS_OK);
        CHECK_INT(test_estimator_sample_iterations(&e), 1);  /* in the first sample only */
    }
    CHECK_INT(live_mhe(&e, 0)->iterations, iterations + 1);
    CHECK_NEAR(mrs_wrap_angle(live_mhe(&e, 0)->x[HEADING] - TRUE_HEADING), 0.0, 1e-12);
    CHECK_INT(test_estimator_sample_iterations(NULL), 0);
}

static void test_ekf_mode(void)
{
    static test_estimator e;
    const double y0[2] = {1.0, 2.0}, y[2] = {3.0, 2.0}, ybad[2] = {-1.0, 0.0};
    double x[NX], xs[NX], u = 0.25, xi = 0.05, nan = NAN;
    int h, preparations = 0;
    test_estimator_init(&e);
    CHECK_INT(test_estimator_set_kind(&e, MRS_ESTIMATE_EKF), MRS_OK);
    CHECK_INT(test_estimator_hypotheses(&e), 1);
    CHECK_INT(test_estimator_feedback(&e, y, &u, &xi), MRS_NOT_STARTED);
    CHECK_INT(test_estimator_start(&e, y0), MRS_OK);
    test_estimator_get(&e, x, NULL);
    CHECK_NEAR(x[HEADING], 0.7, 0.0);
    CHECK_INT(test_estimator_preparation(&e), MRS_OK);  /* nothing to prepare */
    for (h = 0; h <= HYPOTHESES; ++h) preparations += mhe_state(&e, h)->preparations;
    CHECK_INT(preparations, 0);
    CHECK_INT(test_estimator_feedback(&e, y, &u, &xi), MRS_OK);
    CHECK_INT(e.ekf.predicts, 1);
    CHECK_INT(e.ekf.updates, 1);
    test_estimator_get(&e, x, NULL);
    CHECK_NEAR(x[0], 2.0, 1e-15);
    CHECK_NEAR(x[1], 2.2, 1e-15);
    CHECK_INT(test_estimator_feedback(&e, NULL, &u, &xi), MRS_OK);  /* no measurement */
    CHECK_INT(e.ekf.predicts, 2);
    CHECK_INT(e.ekf.updates, 1);
    /* a range outside its box is no measurement: counted as gated, the odometry still taken */
    CHECK_INT(test_estimator_feedback(&e, ybad, &u, &xi), MRS_OK);
    CHECK_INT(test_estimator_gated(&e), 1);
    CHECK_INT(e.ekf.predicts, 3);
    CHECK_INT(e.ekf.updates, 1);
    test_estimator_get(&e, xs, NULL);
    CHECK_NEAR(xs[1], 2.2 + 2 * 0.2, 1e-15);
    /* odometry that is not finite is missing: the speed commanded last (set_hold) is held */
    {
        const double commanded = 0.4;
        CHECK_INT(test_estimator_set_hold(&e, &commanded), MRS_OK);
        CHECK_INT(test_estimator_set_hold(&e, &nan), MRS_NOT_FINITE);
    }
    CHECK_INT(test_estimator_feedback(&e, y, &nan, &xi), MRS_OK);
    CHECK_INT(test_estimator_status(&e), MRS_OK);
    test_estimator_get(&e, x, NULL);
    CHECK_NEAR(x[1], xs[1] + 0.4 - 0.05, 1e-15);
    /* a measurement far beyond what robot and observer could have moved since the last one
     * taken (a multipath bias) is refused: gated, not taken */
    {
        const double jump[2] = {40.0, 2.0};
        CHECK_INT(test_estimator_feedback(&e, jump, &u, &xi), MRS_OK);
        CHECK_INT(test_estimator_gated(&e), 2);
        CHECK_INT(e.ekf.updates, 2);
    }
    /* back to the MHE: it must start again */
    CHECK_INT(test_estimator_set_kind(&e, MRS_ESTIMATE_MHE), MRS_OK);
    CHECK_INT(test_estimator_started(&e), 0);
    CHECK_INT(test_estimator_feedback(&e, y, &u, &xi), MRS_NOT_STARTED);
}

int main(void)
{
    test_mhe_mode();
    test_settle();
    test_ekf_mode();
    return check_report("test_estimator");
}
