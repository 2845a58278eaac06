/* Fuzz target: one robot's moving horizon estimator fed a hostile call sequence, then valid data.
 *
 * Built against one MHE of one generated package (fuzz_target.h): -DSOLVER=paper_sim_R1_mhe
 * -DSOLVER_UP=PAPER_SIM_R1_MHE -DRT_UP=PAPER_SIM -include paper_sim_R1_mhe.h. Every public call
 * (setters, start, preparation/feedback, iterate with hostile max_iter and tol, set_prior with
 * hostile covariances, set_heading, rotate_heading, the getters, NULL pointers and a NULL
 * workspace) in the order and with the values the input says. Asserts (abort): a start, feedback
 * or iterate that returns OK (iterate also NOT_CONVERGED: its window is the iterate, usable) gives
 * an estimate inside the state box with a finite covariance (no negative variance), and a window
 * inside the state and speed boxes; a call refused (and an iterate that failed) changes nothing
 * (estimate, window, data, objective); a call given a NULL the header does not allow never
 * returns OK; after any sequence the estimator recovers on valid data (a robot at 2 m, zero
 * odometry, 40 samples: preparation and feedback OK) without init. */
#include "fuzz_target.h"
#include FUZZ_FUNCTIONS   /* the spec's boxes: state_box, speed_box, angle_row */

enum { NX = DIM(NX), NU = DIM(NU), NXI = DIM(NXI), NY = DIM(NY), NW = DIM(NW), NE = DIM(NE), NS = DIM(NS) };

#define MAX_ITERATIONS 10000   /* the header's range of iterate's max_iter and set_iterations */

static WORKSPACE e;

/* A plausible measurement (range 2 m, small angles) and odometry (slow). */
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

/* What a usable result must be: the estimate inside the state box, its covariance finite, the
 * window's states and speeds inside their boxes. */
static void check_estimate(const char *call)
{
    static double xw[NS * NX], ww[NE * NW];
    double x[NX], P[NX * NX];
    int k, n;
    FN(get)(&e, x, P);
    if (!fuzz_in_box(x, state_box, NX)) {
        TRACE_VEC("estimate", x, NX);
        TRACE("\n");
    }
    check(fuzz_in_box(x, state_box, NX), call);
    check(fuzz_covariance_sane(P, NX), "covariance not finite or negative variance");
    n = FN(get_window)(&e, xw, ww, NULL, NULL);
    check(n >= 1 && n <= NS, "window size");
    for (k = 0; k < n; ++k) check(fuzz_in_box(xw + k * NX, state_box, NX), "window state outside its box");
    for (k = 0; k + 1 < n; ++k) check(fuzz_in_box(ww + k * NW, speed_box, NW), "window speed outside its box");
    check(isfinite(FN(model_cost)(&e)), "model cost not finite");
}

static void trace_status(int status)
{
    TRACE(") -> %d\n", status);
}

/* What a refused call must leave as it was (the header: "A call refused for its arguments or its
 * call order changes nothing in e"): the estimate, the window, its data and the objective (which
 * the weights enter). */
typedef struct {
    double x[NX], P[NX * NX], xw[NS * NX], ww[NE * NW], xbar[NX], P0[NX * NX], y[NS * NY], odo[NE * NW];
    double cost;
    int n;
} snapshot;

static snapshot before, after;

static void take(snapshot *s)
{
    memset(s, 0, sizeof(*s));
    FN(get)(&e, s->x, s->P);
    s->n = FN(get_window)(&e, s->xw, s->ww, s->xbar, s->P0);
    FN(get_data)(&e, s->y, s->odo);
    s->cost = FN(cost)(&e);
}

static void check_unchanged(int refused, const char *call, int status)
{
    if (!refused) return;
    take(&after);
    check_status(memcmp(&before, &after, sizeof(before)) == 0, call, status);
}

static int all_finite_or_null(const double *v, int n)
{
    return !v || fuzz_all_finite(v, n);
}

static void op_start(fuzz_input *in)
{
    double y[NY], y0[NY];
    const double *py;
    int status;
    plausible_y(y0);
    py = fuzz_vector_or_null(in, y, y0, NY);
    TRACE("start(");
    TRACE_VEC("y", py, NY);
    take(&before);
    status = FN(start)(&e, py);
    trace_status(status);
    check_unchanged(status == STATUS(NULL_ARGUMENT) || status == STATUS(OUT_OF_RANGE) ||
                        (status == STATUS(NOT_FINITE) && !all_finite_or_null(py, NY)),
                    "start refused but changed the estimator", status);
    if (!py) check_status(status != STATUS(OK), "start(y NULL) returned OK", status);
    if (status == STATUS(OK)) check_estimate("start: estimate outside the state box");
}

static int op_feedback(fuzz_input *in)
{
    double y[NY], y0[NY], u[NU], xi[NXI], w0[NW];
    const double *py, *pu, *pxi;
    int status;
    plausible_y(y0);
    plausible_w(w0);
    py = fuzz_vector_or_null(in, y, y0, NY);    /* NULL allowed: no measurement */
    pu = fuzz_vector_or_null(in, u, w0, NU);    /* NULL allowed: held */
    pxi = fuzz_vector_or_null(in, xi, w0 + NU, NXI);
    TRACE("feedback(");
    TRACE_VEC("y", py, NY);
    TRACE_VEC("u", pu, NU);
    TRACE_VEC("xi", pxi, NXI);
    take(&before);
    status = FN(feedback)(&e, py, pu, pxi);
    trace_status(status);
    check_unchanged(status == STATUS(NULL_ARGUMENT) || status == STATUS(NOT_STARTED) ||
                        status == STATUS(NOT_PREPARED) || status == STATUS(OUT_OF_RANGE) ||
                        (status == STATUS(NOT_FINITE) && !(all_finite_or_null(py, NY) &&
                                                          all_finite_or_null(pu, NU) &&
                                                          all_finite_or_null(pxi, NXI))),
                    "feedback refused but changed the estimator", status);
    if (status == STATUS(OK)) check_estimate("feedback: estimate outside the state box");
    return status;
}

/* Valid samples (the window fills and shifts): each a preparation and a feedback on a
 * slightly perturbed plausible measurement. */
static void op_valid_samples(fuzz_input *in)
{
    const int count = fuzz_byte(in) % 32;
    double y[NY], w[NW];
    int k, i, p, status = -1;
    plausible_y(y);
    plausible_w(w);
    for (k = 0; k < count; ++k) {
        for (i = 0; i < NY; ++i) y[i] += 0.01 * (((int)fuzz_byte(in) % 5) - 2);
        if (y[0] <= 0.1) y[0] = 0.1;
        p = FN(preparation)(&e);
        status = FN(feedback)(&e, y, w, w + NU);
        if (status == STATUS(OK)) check_estimate("feedback (valid): estimate outside the state box");
        (void)p;
    }
    TRACE("valid_samples(%d", count);
    TRACE_VEC("last y", y, NY);
    TRACE(") -> last feedback %d\n", status);
}

static void op_iterate(fuzz_input *in)
{
    const int max_iter = fuzz_int(in, 1, 30, MAX_ITERATIONS);
    const double tol = fuzz_double(in, 1e-8);
    int status;
    TRACE("iterate(max_iter=%d, tol=%.17g", max_iter, tol);
    take(&before);
    status = FN(iterate)(&e, max_iter, tol);
    trace_status(status);
    /* refused, or failed with "the window as it was before the call" */
    check_unchanged(status != STATUS(OK) && status != STATUS(NOT_CONVERGED),
                    "iterate failed but changed the estimator", status);
    if (max_iter < 1 || max_iter > MAX_ITERATIONS || !(tol > 0.0) || !isfinite(tol))
        check_status(status != STATUS(OK) && status != STATUS(NOT_CONVERGED), "iterate: bad argument accepted", status);
    if (status == STATUS(OK) || status == STATUS(NOT_CONVERGED))
        check_estimate("iterate: estimate outside the state box");
}

static void op_noise(fuzz_input *in, int weights)
{
    double o[NW], m[NY], o0[NW], m0[NY];
    const double *po, *pm;
    int i, status;
    for (i = 0; i < NW; ++i) o0[i] = weights ? 1e4 : 0.01;
    for (i = 0; i < NY; ++i) m0[i] = weights ? 3e3 : 0.02;
    po = fuzz_vector_or_null(in, o, o0, NW);
    pm = fuzz_vector_or_null(in, m, m0, NY);
    TRACE(weights ? "set_weights(" : "set_noise(");
    TRACE_VEC("odometry", po, NW);
    TRACE_VEC("measurement", pm, NY);
    take(&before);
    status = weights ? FN(set_weights)(&e, po, pm) : FN(set_noise)(&e, po, pm);
    trace_status(status);
    check_unchanged(status != STATUS(OK), "set_noise/set_weights refused but changed the estimator", status);
    if (!po || !pm) check_status(status != STATUS(OK), "set_noise/set_weights with NULL returned OK", status);
}

static void op_prior(fuzz_input *in)
{
    double xbar[NX], x0[NX], P[NX * NX], sigma[NX];
    const double *px, *pP;
    int i, status;
    FN(get)(&e, x0, NULL);
    for (i = 0; i < NX; ++i) {
        sigma[i] = initial_sigma_default[i];
        if (!isfinite(x0[i]) || x0[i] == 0.0) x0[i] = 0.5;
    }
    px = fuzz_vector_or_null(in, xbar, x0, NX);
    fuzz_covariance(in, P, sigma, NX);
    pP = fuzz_byte(in) % 16 == 0 ? NULL : P;
    TRACE("set_prior(");
    TRACE_VEC("xbar", px, NX);
    TRACE_VEC("P0", pP, NX * NX);
    take(&before);
    status = FN(set_prior)(&e, px, pP);
    trace_status(status);
    check_unchanged(status != STATUS(OK), "set_prior refused but changed the estimator", status);
    if (!px || !pP) check_status(status != STATUS(OK), "set_prior with NULL returned OK", status);
}

/* Every call on a NULL workspace: refused, the getters harmless. */
static void op_null_workspace(void)
{
    double y[NY], w[NW], x[NX], P[NX * NX];
    plausible_y(y);
    plausible_w(w);
    TRACE("null workspace calls\n");
    FN(init)(NULL);
    check(FN(set_noise)(NULL, w, y) == STATUS(NULL_ARGUMENT), "set_noise(NULL)");
    check(FN(set_weights)(NULL, w, y) == STATUS(NULL_ARGUMENT), "set_weights(NULL)");
    check(FN(set_iterations)(NULL, 1) == STATUS(NULL_ARGUMENT), "set_iterations(NULL)");
    check(FN(start)(NULL, y) == STATUS(NULL_ARGUMENT), "start(NULL)");
    check(FN(set_heading)(NULL, 0.0) == STATUS(NULL_ARGUMENT), "set_heading(NULL)");
    check(FN(rotate_heading)(NULL, 0.0) == STATUS(NULL_ARGUMENT), "rotate_heading(NULL)");
    check(FN(set_prior)(NULL, x, P) == STATUS(NULL_ARGUMENT), "set_prior(NULL)");
    check(FN(preparation)(NULL) == STATUS(NULL_ARGUMENT), "preparation(NULL)");
    check(FN(feedback)(NULL, y, w, w + NU) == STATUS(NULL_ARGUMENT), "feedback(NULL)");
    check(FN(iterate)(NULL, 1, 1e-6) == STATUS(NULL_ARGUMENT), "iterate(NULL)");
    FN(get)(NULL, x, P);
    check(FN(get_window)(NULL, NULL, NULL, NULL, NULL) == 0, "get_window(NULL)");
    check(FN(get_data)(NULL, NULL, NULL) == 0, "get_data(NULL)");
    check(FN(cost)(NULL) == 0.0 && FN(model_cost)(NULL) == 0.0, "cost(NULL)");
    check(FN(window)(NULL) == 0 && FN(active_bounds)(NULL) == 0 && FN(last_iterations)(NULL) == 0,
          "counters(NULL)");
    check(FN(gated)(NULL) == 0 && FN(held)(NULL) == 0, "gated/held(NULL)");
    check(FN(preparation_time)(NULL) == 0.0 && FN(feedback_time)(NULL) == 0.0, "times(NULL)");
}

/* The getters with every optional pointer NULL, and the cost (nonlinear, at the iterate). */
static void op_getters(void)
{
    static double xw[NS * NX], ww[NE * NW], yw[NS * NY], ow[NE * NW];
    double xbar[NX], P0[NX * NX];
    int n;
    FN(get)(&e, NULL, NULL);
    n = FN(get_window)(&e, NULL, NULL, NULL, NULL);
    check(n == FN(get_window)(&e, xw, ww, xbar, P0), "get_window");
    check(n == FN(get_data)(&e, yw, ow) && n == FN(get_data)(&e, NULL, NULL), "get_data");
    check(n == FN(window)(&e), "window");
    check(n >= 0 && n <= NS, "window size");
    (void)FN(cost)(&e);
    (void)FN(active_bounds)(&e);
    (void)FN(last_iterations)(&e);
    TRACE("getters: window %d\n", n);
}

static void recovery(void)
{
    double y[NY], zero[NW];
    int k, prepared = -1, status = -1;
    plausible_y(y);
    memset(zero, 0, sizeof(zero));
    for (k = 0; k < 40; ++k) {
        prepared = FN(preparation)(&e);
        if (prepared == STATUS(NOT_STARTED)) {
            status = FN(start)(&e, y);
            TRACE("recovery %d: start -> %d\n", k, status);
            check_status(status == STATUS(OK), "recovery: start on a valid measurement", status);
            continue;
        }
        status = FN(feedback)(&e, y, zero, zero + NU);
        if (fuzz_trace_on() && (k >= 36 || prepared != STATUS(OK) || status != STATUS(OK)))
            TRACE("recovery %d: preparation -> %d, feedback -> %d\n", k, prepared, status);
    }
    check_status(prepared == STATUS(OK), "no recovery on valid data (preparation)", prepared);
    check_status(status == STATUS(OK), "no recovery on valid data (feedback)", status);
    check_estimate("recovery: estimate outside the state box");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    int calls = 0, status;
    FN(init)(&e);
    TRACE("--- %s: init\n", FUZZ_NAME);
    while (fuzz_more(&in) && calls++ < 64) {
        switch (fuzz_byte(&in) % 14) {
        case 0: op_start(&in); break;
        case 1:
        case 2: op_feedback(&in); break;
        case 3:
            take(&before);
            status = FN(preparation)(&e);
            TRACE("preparation() -> %d\n", status);
            check_unchanged(status == STATUS(NOT_STARTED), "preparation refused but changed the estimator", status);
            break;
        case 4: op_iterate(&in); break;
        case 5: op_noise(&in, 0); break;
        case 6: op_noise(&in, 1); break;
        case 7: {
            const int it = fuzz_int(&in, 1, 4, MAX_ITERATIONS);
            take(&before);
            status = FN(set_iterations)(&e, it);
            TRACE("set_iterations(%d) -> %d\n", it, status);
            check_unchanged(status != STATUS(OK), "set_iterations refused but changed the estimator", status);
            check_status((it >= 1 && it <= MAX_ITERATIONS) == (status == STATUS(OK)), "set_iterations", status);
            break;
        }
        case 8: {
            const double phi = fuzz_double(&in, 0.5);
            take(&before);
            status = FN(set_heading)(&e, phi);
            TRACE("set_heading(%.17g) -> %d\n", phi, status);
            check_unchanged(status != STATUS(OK), "set_heading refused but changed the estimator", status);
            break;
        }
        case 9: {
            const double delta = fuzz_double(&in, 3.14159);
            take(&before);
            status = FN(rotate_heading)(&e, delta);
            TRACE("rotate_heading(%.17g) -> %d\n", delta, status);
            check_unchanged(status != STATUS(OK), "rotate_heading refused but changed the estimator", status);
            break;
        }
        case 10: op_prior(&in); break;
        case 11: op_null_workspace(); op_getters(); break;
        default: op_valid_samples(&in); break;
        }
    }
    recovery();
    return 0;
}
