/* Fuzz target: one robot's extended Kalman filter fed a hostile call sequence, then valid data.
 *
 * Built against one EKF of one generated package (fuzz_target.h): -DSOLVER=paper_sim_R1_ekf
 * -DSOLVER_UP=PAPER_SIM_R1_EKF -DRT_UP=PAPER_SIM -include paper_sim_R1_ekf.h. Every public call
 * (set_noise, start, set_state with hostile covariances, predict, update, the getters, NULL
 * pointers and a NULL workspace, measure) in the order and with the values the input says. Asserts
 * (abort): a start, set_state, predict or update that returns OK leaves an estimate inside the
 * state box with a finite covariance (no negative variance); a call that returns anything but
 * OK changes nothing (the header's rule; predict's DIVERGED may reset the covariance, as its
 * header says); a NULL the header does not allow is never OK; measure gives a finite y or leaves
 * it untouched; after any sequence the filter recovers on valid data (a robot at 2 m, zero
 * odometry, 40 samples: predict and update OK) without init. */
#include "fuzz_target.h"
#include FUZZ_FUNCTIONS   /* the spec's boxes: state_box, speed_box, angle_row */

enum { NX = DIM(NX), NU = DIM(NU), NXI = DIM(NXI), NY = DIM(NY), NW = DIM(NW) };

static WORKSPACE e;

static void plausible_y(double *y)
{
    int i;
    for (i = 0; i < NY; ++i) y[i] = angle_row[i] ? 0.3 - 0.1 * i : 2.0;
}

static void plausible_w(double *w)
{
    int i;
    for (i = 0; i < NW; ++i) w[i] = 0.05;
}

static void check_estimate(const char *call)
{
    double x[NX], P[NX * NX];
    FN(get)(&e, x, P);
    if (!fuzz_in_box(x, state_box, NX)) {
        TRACE_VEC("estimate", x, NX);
        TRACE("\n");
    }
    check(fuzz_in_box(x, state_box, NX), call);
    check(fuzz_covariance_sane(P, NX), "covariance not finite or negative variance");
}

/* The estimate and covariance before a call, to check that a refused call changed neither. */
typedef struct {
    double x[NX], P[NX * NX];
    int gated, held;
} snapshot;

static void take(snapshot *s)
{
    FN(get)(&e, s->x, s->P);
    s->gated = FN(gated)(&e);
    s->held = FN(held)(&e);
}

/* covariance_may_reset: predict's DIVERGED keeps the state but resets its covariance to the
 * initial one (the header's exception) */
static void check_unchanged(const snapshot *before, int status, const char *call, int covariance_may_reset)
{
    snapshot now;
    if (status == STATUS(OK)) return;
    take(&now);
    /* memcmp: NaN-safe and exact (a refused call leaves every bit) */
    check_status(memcmp(before->x, now.x, sizeof(now.x)) == 0, call, status);
    if (covariance_may_reset && status == STATUS(DIVERGED)) {
        check(fuzz_covariance_sane(now.P, NX), "predict DIVERGED: the reset covariance is not sane");
        return;
    }
    check_status(memcmp(before->P, now.P, sizeof(now.P)) == 0, call, status);
}

static void trace_status(int status)
{
    TRACE(") -> %d\n", status);
}

static void op_start(fuzz_input *in)
{
    double y[NY], y0[NY];
    const double *py;
    snapshot before;
    int status;
    plausible_y(y0);
    py = fuzz_vector_or_null(in, y, y0, NY);
    take(&before);
    TRACE("start(");
    TRACE_VEC("y", py, NY);
    status = FN(start)(&e, py);
    trace_status(status);
    if (!py) check_status(status != STATUS(OK), "start(y NULL) returned OK", status);
    check_unchanged(&before, status, "start refused but changed the estimate", 0);
    if (status == STATUS(OK)) check_estimate("start: estimate outside the state box");
}

static void op_set_state(fuzz_input *in)
{
    double x[NX], x0[NX], P[NX * NX], sigma[NX];
    const double *px, *pP;
    snapshot before;
    int i, status;
    FN(get)(&e, x0, NULL);
    for (i = 0; i < NX; ++i) {
        sigma[i] = initial_sigma_default[i];
        if (!isfinite(x0[i]) || x0[i] == 0.0) x0[i] = 0.5;
    }
    px = fuzz_vector_or_null(in, x, x0, NX);
    fuzz_covariance(in, P, sigma, NX);
    pP = fuzz_byte(in) % 16 == 0 ? NULL : P;
    take(&before);
    TRACE("set_state(");
    TRACE_VEC("x", px, NX);
    TRACE_VEC("P", pP, NX * NX);
    status = FN(set_state)(&e, px, pP);
    trace_status(status);
    if (!px || !pP) check_status(status != STATUS(OK), "set_state with NULL returned OK", status);
    check_unchanged(&before, status, "set_state refused but changed the estimate", 0);
    if (status == STATUS(OK)) check_estimate("set_state: estimate outside the state box");
}

static void op_predict(fuzz_input *in)
{
    double u[NU], xi[NXI], w0[NW];
    const double *pu, *pxi;
    snapshot before;
    int status;
    plausible_w(w0);
    pu = fuzz_vector_or_null(in, u, w0, NU);     /* NULL allowed: held */
    pxi = fuzz_vector_or_null(in, xi, w0 + NU, NXI);
    take(&before);
    TRACE("predict(");
    TRACE_VEC("u", pu, NU);
    TRACE_VEC("xi", pxi, NXI);
    status = FN(predict)(&e, pu, pxi);
    trace_status(status);
    check_unchanged(&before, status, "predict refused but changed the estimate", 1);
    if (status == STATUS(OK)) check_estimate("predict: estimate outside the state box");
}

static void op_update(fuzz_input *in)
{
    double y[NY], y0[NY];
    const double *py;
    snapshot before;
    int status;
    plausible_y(y0);
    py = fuzz_vector_or_null(in, y, y0, NY);     /* NULL allowed: no measurement */
    take(&before);
    TRACE("update(");
    TRACE_VEC("y", py, NY);
    status = FN(update)(&e, py);
    trace_status(status);
    check_unchanged(&before, status, "update refused but changed the estimate", 0);
    if (status == STATUS(OK)) check_estimate("update: estimate outside the state box");
}

static void op_noise(fuzz_input *in)
{
    double o[NW], m[NY], o0[NW], m0[NY];
    const double *po, *pm;
    int i, status;
    for (i = 0; i < NW; ++i) o0[i] = 0.01;
    for (i = 0; i < NY; ++i) m0[i] = 0.02;
    po = fuzz_vector_or_null(in, o, o0, NW);
    pm = fuzz_vector_or_null(in, m, m0, NY);
    TRACE("set_noise(");
    TRACE_VEC("odometry_sigma", po, NW);
    TRACE_VEC("measurement_sigma", pm, NY);
    status = FN(set_noise)(&e, po, pm);
    trace_status(status);
    if (!po || !pm) check_status(status != STATUS(OK), "set_noise with NULL returned OK", status);
}

/* Valid samples: each a prediction on slow odometry and an update on a slightly perturbed
 * plausible measurement. */
static void op_valid_samples(fuzz_input *in)
{
    const int count = fuzz_byte(in) % 32;
    double y[NY], w[NW];
    int k, i, p = -1, status = -1;
    plausible_y(y);
    plausible_w(w);
    for (k = 0; k < count; ++k) {
        for (i = 0; i < NY; ++i) y[i] += 0.01 * (((int)fuzz_byte(in) % 5) - 2);
        if (y[0] <= 0.1) y[0] = 0.1;
        p = FN(predict)(&e, w, w + NU);
        if (p == STATUS(OK)) check_estimate("predict (valid): estimate outside the state box");
        status = FN(update)(&e, y);
        if (status == STATUS(OK)) check_estimate("update (valid): estimate outside the state box");
    }
    TRACE("valid_samples(%d", count);
    TRACE_VEC("last y", y, NY);
    TRACE(") -> last predict %d, update %d\n", p, status);
}

/* The noiseless measurement of a state (no workspace). */
static void op_measure(fuzz_input *in)
{
    double x[NX], x0[NX], y[NY], y0[NY];
    const uint8_t nulls = fuzz_byte(in);
    const double *px;
    double *py;
    int i, status;
    FN(get)(&e, x0, NULL);
    for (i = 0; i < NX; ++i) {
        if (!isfinite(x0[i]) || x0[i] == 0.0) x0[i] = 0.5;
    }
    fuzz_doubles(in, x, x0, NX);
    for (i = 0; i < NY; ++i) y[i] = y0[i] = -12345.0;
    px = nulls % 16 == 1 ? NULL : x;
    py = nulls % 16 == 2 ? NULL : y;
    TRACE("measure(");
    TRACE_VEC("x", px, NX);
    TRACE(" y=%s", py ? "y" : "NULL");
    status = FN(measure)(px, py);
    trace_status(status);
    if (!px || !py) check_status(status == STATUS(NULL_ARGUMENT), "measure with NULL", status);
    if (status == STATUS(OK)) check(fuzz_all_finite(y, NY), "measure: y not finite");
    else check(memcmp(y, y0, sizeof(y)) == 0, "measure failed but wrote y");
}

static void op_null_workspace(void)
{
    double y[NY], w[NW], x[NX], P[NX * NX];
    plausible_y(y);
    plausible_w(w);
    memset(x, 0, sizeof(x));
    memset(P, 0, sizeof(P));
    TRACE("null workspace calls\n");
    FN(init)(NULL);
    check(FN(set_noise)(NULL, w, y) == STATUS(NULL_ARGUMENT), "set_noise(NULL)");
    check(FN(start)(NULL, y) == STATUS(NULL_ARGUMENT), "start(NULL)");
    check(FN(set_state)(NULL, x, P) == STATUS(NULL_ARGUMENT), "set_state(NULL)");
    check(FN(predict)(NULL, w, w + NU) == STATUS(NULL_ARGUMENT), "predict(NULL)");
    check(FN(update)(NULL, y) == STATUS(NULL_ARGUMENT), "update(NULL)");
    FN(get)(NULL, x, P);
    check(FN(solve_time)(NULL) == 0.0 && FN(gated)(NULL) == 0 && FN(held)(NULL) == 0, "getters(NULL)");
    FN(get)(&e, NULL, NULL);
    (void)FN(solve_time)(&e);
}

static void recovery(void)
{
    double y[NY], zero[NW];
    int k, predicted = -1, status = -1;
    plausible_y(y);
    memset(zero, 0, sizeof(zero));
    for (k = 0; k < 40; ++k) {
        predicted = FN(predict)(&e, zero, zero + NU);
        if (predicted == STATUS(NOT_STARTED)) {
            status = FN(start)(&e, y);
            TRACE("recovery %d: start -> %d\n", k, status);
            check_status(status == STATUS(OK), "recovery: start on a valid measurement", status);
            continue;
        }
        status = FN(update)(&e, y);
        if (fuzz_trace_on() && (k >= 36 || predicted != STATUS(OK) || status != STATUS(OK)))
            TRACE("recovery %d: predict -> %d, update -> %d\n", k, predicted, status);
    }
    check_status(predicted == STATUS(OK), "no recovery on valid data (predict)", predicted);
    check_status(status == STATUS(OK), "no recovery on valid data (update)", status);
    check_estimate("recovery: estimate outside the state box");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    int calls = 0;
    FN(init)(&e);
    TRACE("--- %s: init\n", FUZZ_NAME);
    while (fuzz_more(&in) && calls++ < 64) {
        switch (fuzz_byte(&in) % 10) {
        case 0: op_start(&in); break;
        case 1: op_set_state(&in); break;
        case 2:
        case 3: op_predict(&in); break;
        case 4:
        case 5: op_update(&in); break;
        case 6: op_noise(&in); break;
        case 7: op_null_workspace(); break;
        case 8: op_measure(&in); break;
        default: op_valid_samples(&in); break;
        }
    }
    recovery();
    return 0;
}
