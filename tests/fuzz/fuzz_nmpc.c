/* Fuzz target: a team's NMPC fed a hostile call sequence, then valid data.
 *
 * Built against the NMPC of one generated package (fuzz_target.h): -DSOLVER=paper_experiment_nmpc
 * -DSOLVER_UP=PAPER_EXPERIMENT_NMPC -DRT_UP=PAPER_EXPERIMENT -include paper_experiment_nmpc.h.
 * The workspace starts zeroed (calls before init), then init, then every public call (set_options,
 * set_time, set_row_distances, initialize, preparation, feedback, iterate, solve, solve_to with
 * hostile max_iter and tol, shift, simulate, the getters, NULL pointers and a NULL workspace) in
 * the order and with the values the input says. Asserts (abort):
 *   - before init no call that needs it returns OK, before a plan (initialize, solve) no call
 *     that needs one returns OK; a NULL the header does not allow is never OK; a refused call
 *     changes nothing (the plan, its time, the working set, the last status);
 *   - a call that plans and succeeds (SUCCEEDED: OK, CAPPED; solve/solve_to also NOT_CONVERGED: the plan is
 *     the last iterate) leaves a finite plan, controls within the limits (u0 the plan's first),
 *     states within twice the state box of their references (the header's bound of a plan that
 *     did not blow up) and a finite cost; initialize and shift a finite plan within the limits;
 *   - after any sequence, without init: initialize at the reference state (reference_at), then
 *     20 samples of feedback (SUCCEEDED), simulate, shift, preparation (OK), finite plans. */
#include "fuzz_target.h"
#include FUZZ_FUNCTIONS   /* the spec's limits u_min, u_max and row distances */

enum {
    M = DIM(M), NX = DIM(NX), NU = DIM(NU), N = DIM(N), MNX = DIM(MNX), MNU = DIM(MNU), NCS = DIM(NCS),
    HEADING_INDEX = DIM(NX) - 1   /* the heading is the last state (x, y[, z], phi) */
};
#define NCS_ (NCS > 0 ? NCS : 1)

static WORKSPACE ws;
static int inited, planned;   /* init called; a plan made (initialize, or solve past its checks) */
/* solve and solve_to per input: each may take up to its documented limit of Gauss-Newton steps
 * (200, MAX_SOLVE_ITER), which is the solver's bound, but a few of them are enough for the input
 * to stay fast */
#define MAX_SOLVES 2
static int solves;

static double plan_time(void)
{
    const double t = FN(time)(&ws);
    return isfinite(t) && fabs(t) <= DIM(MAX_TIME) ? t : 0.0;
}

/* A plausible team state for time t: the reference, slightly off. */
static void state_near(fuzz_input *in, double *x, double t)
{
    double xr[MNX];
    int i;
    FN(reference_at)(&ws, t, xr, NULL);
    for (i = 0; i < MNX; ++i) xr[i] += 0.05;
    fuzz_doubles(in, x, xr, MNX);
}

/* A plausible state for the plan's stage 0 (feedback, iterate): its prediction, or the
 * reference when the plan has none. */
static void state_for_plan(fuzz_input *in, double *x)
{
    double xp[MNX];
    int i;
    if (FN(plan_state)(&ws, 0, xp) != STATUS(OK) || !fuzz_all_finite(xp, MNX)) {
        FN(reference_at)(&ws, plan_time(), xp, NULL);
    }
    for (i = 0; i < MNX; ++i) xp[i] += 0.01;
    fuzz_doubles(in, x, xp, MNX);
}

/* The plan after a call that returned a usable status. box: also within twice the state box
 * of the references and a finite cost. */
static void check_plan(const char *call, int box)
{
    static double u[N * MNU], x[(N + 1) * MNX], xr[(N + 1) * MNX];
    double u0[MNU];
    int k, l;
    FN(get)(&ws, u, x, u0);
    for (k = 0; k < N; ++k) {
        for (l = 0; l < MNU; ++l) {
            const double v = u[k * MNU + l];
            check(isfinite(v) && v >= u_min[l] && v <= u_max[l], call);
        }
    }
    check(memcmp(u0, u, sizeof(u0)) == 0, "u0 is not the plan's first controls");
    check(fuzz_all_finite(x, (N + 1) * MNX), call);
    if (!box) return;
    FN(get_reference)(&ws, xr, NULL);
    for (k = 0; k <= N; ++k) {
        for (l = 0; l < MNX; ++l) {
            const double limit = 2.0 * (l % NX == HEADING_INDEX ? DIM(HEADING_BOX) : DIM(POSITION_BOX));
            if (!(fabs(x[k * MNX + l] - xr[k * MNX + l]) <= limit)) {
                TRACE("plan state %d, %d: %.17g, reference %.17g\n", k, l, x[k * MNX + l], xr[k * MNX + l]);
            }
            check(fabs(x[k * MNX + l] - xr[k * MNX + l]) <= limit, "plan outside twice the state box");
        }
    }
    check(isfinite(FN(cost)(&ws)), "plan cost not finite");
}

/* Statuses by which a call refused its arguments or its call order (the plan untouched). */
static int refused(int status)
{
    return status == STATUS(NULL_ARGUMENT) || status == STATUS(BAD_ARGUMENT) || status == STATUS(NOT_FINITE) ||
           status == STATUS(OUT_OF_RANGE) || status == STATUS(NOT_INITIALIZED);
}

static void trace_status(int status)
{
    TRACE(") -> %d\n", status);
}

/* What a refused call must leave as it was (the header: "A call that refuses (NULL, call order,
 * an argument not finite or outside its box) changes nothing in the workspace"): the plan, its
 * time, the working set and the last status. */
enum { MAX_CODES = 2 * DIM(NQ) + DIM(NCA) + 8 };
typedef struct {
    double u[N * MNU], x[(N + 1) * MNX], t;
    int codes[MAX_CODES], nwork, status;
} snapshot;

static snapshot before, after;

static void take(snapshot *s)
{
    memset(s, 0, sizeof(*s));
    FN(get)(&ws, s->u, s->x, NULL);
    s->t = FN(time)(&ws);
    s->nwork = FN(active_set)(&ws, NULL);
    check(s->nwork >= 0 && s->nwork <= MAX_CODES, "active set size");
    FN(active_set)(&ws, s->codes);
    s->status = FN(status)(&ws);
}

static void check_unchanged(int refused, const char *call, int status)
{
    if (!refused) return;
    take(&after);
    check_status(memcmp(&before, &after, sizeof(before)) == 0, call, status);
}

/* The call-order rules: before init nothing that needs the workspace succeeds, before a plan
 * nothing that needs the plan. */
static void check_order(int status, int needs_plan, const char *call)
{
    if (!inited || (needs_plan && !planned))
        check_status(status == STATUS(NOT_INITIALIZED) || status == STATUS(NULL_ARGUMENT) ||
                         status == STATUS(BAD_ARGUMENT) || status == STATUS(NOT_FINITE) ||
                         status == STATUS(OUT_OF_RANGE),
                     call, status);
}

static void op_set_options(fuzz_input *in)
{
    const int iterations = fuzz_int(in, 1, 3, DIM(MAX_ITERATIONS));
    const double tol = fuzz_double(in, 1e-4);
    const int cap = fuzz_int(in, 0, 60, DIM(MAX_QP_CAP));
    int status, valid;
    take(&before);
    status = FN(set_options)(&ws, iterations, tol, cap);
    valid = iterations >= 1 && iterations <= DIM(MAX_ITERATIONS) && isfinite(tol) && tol > 0.0 &&
                      cap >= 0 && cap <= DIM(MAX_QP_CAP);
    TRACE("set_options(iterations=%d, kkt_tolerance=%.17g, qp_cap=%d) -> %d\n", iterations, tol, cap, status);
    check_unchanged(status != STATUS(OK), "set_options refused but changed the plan", status);
    check_order(status, 0, "set_options before init");
    if (inited) check_status((status == STATUS(OK)) == valid, "set_options: range", status);
}

static void op_set_time(fuzz_input *in)
{
    const double t = fuzz_double(in, plan_time() + 0.1);
    int status;
    take(&before);
    status = FN(set_time)(&ws, t);
    TRACE("set_time(%.17g) -> %d\n", t, status);
    check_unchanged(status != STATUS(OK), "set_time refused but changed the plan", status);
    check_order(status, 1, "set_time before init/initialize");
    if (status == STATUS(OK)) check_plan("set_time: plan", 0);
}

static void op_set_row_distances(fuzz_input *in)
{
    double d[NCS_], d0[NCS_];
    const double *pd;
    int s, status;
    for (s = 0; s < NCS; ++s) d0[s] = row_distance[s] + 0.1;
    pd = fuzz_vector_or_null(in, d, d0, NCS);
    TRACE("set_row_distances(");
    TRACE_VEC("d", pd, NCS);
    take(&before);
    status = FN(set_row_distances)(&ws, pd);
    trace_status(status);
    check_unchanged(status != STATUS(OK), "set_row_distances refused but changed the plan", status);
    check_order(status, 0, "set_row_distances before init");
    if (!pd && NCS > 0) check_status(status != STATUS(OK), "set_row_distances(NULL) returned OK", status);
}

static void op_initialize(fuzz_input *in)
{
    double x[MNX];
    const double t = fuzz_double(in, plan_time());
    const double *px;
    int status;
    state_near(in, x, isfinite(t) && fabs(t) <= DIM(MAX_TIME) ? t : 0.0);
    px = fuzz_byte(in) % 16 == 0 ? NULL : x;
    TRACE("initialize(");
    TRACE_VEC("x0", px, MNX);
    TRACE(" t=%.17g", t);
    take(&before);
    status = FN(initialize)(&ws, px, t);
    trace_status(status);
    check_unchanged(status != STATUS(OK), "initialize refused but changed the plan", status);
    check_order(status, 0, "initialize before init");
    if (!px) check_status(status != STATUS(OK), "initialize(x0 NULL) returned OK", status);
    if (status == STATUS(OK)) {
        planned = 1;
        check_plan("initialize: plan", 0);
    }
}

static int op_feedback(fuzz_input *in, int iterated)
{
    double x[MNX];
    const double *px;
    int status;
    state_for_plan(in, x);
    px = fuzz_byte(in) % 16 == 0 ? NULL : x;
    TRACE(iterated ? "iterate(" : "feedback(");
    TRACE_VEC("x0", px, MNX);
    take(&before);
    status = iterated ? FN(iterate)(&ws, px) : FN(feedback)(&ws, px);
    trace_status(status);
    /* refused before anything changed: the call order, NULL, a state not finite or outside
     * its box (a failed preparation's status is returned alike, but is not told apart here) */
    check_unchanged(status == STATUS(NOT_INITIALIZED) || status == STATUS(NULL_ARGUMENT) ||
                        status == STATUS(NOT_PREPARED) || status == STATUS(OUT_OF_RANGE) ||
                        (status == STATUS(NOT_FINITE) && px && !fuzz_all_finite(px, MNX)),
                    "feedback/iterate refused but changed the plan", status);
    check_order(status, 1, "feedback/iterate before init/initialize");
    if (!px) check_status(!SUCCEEDED(status), "feedback(x0 NULL) returned OK", status);
    if (SUCCEEDED(status)) check_plan("feedback/iterate: plan", 1);
    return status;
}

static void op_solve(fuzz_input *in, int to)
{
    double x[MNX];
    const double t = fuzz_double(in, plan_time());
    const int max_iter = to ? fuzz_int(in, 1, 20, DIM(MAX_SOLVE_ITER)) : 0;
    const double tol = to ? fuzz_double(in, 1e-4) : 0.0;
    const double *px;
    int status;
    state_near(in, x, isfinite(t) && fabs(t) <= DIM(MAX_TIME) ? t : 0.0);
    px = fuzz_byte(in) % 16 == 0 ? NULL : x;
    take(&before);
    if (to) {
        TRACE("solve_to(");
        TRACE_VEC("x0", px, MNX);
        TRACE(" t=%.17g max_iter=%d tol=%.17g", t, max_iter, tol);
        status = FN(solve_to)(&ws, px, t, max_iter, tol);
    } else {
        TRACE("solve(");
        TRACE_VEC("x0", px, MNX);
        TRACE(" t=%.17g", t);
        status = FN(solve)(&ws, px, t);
    }
    trace_status(status);
    /* refused by its own checks or initialize's (the state, the time) before anything changed */
    check_unchanged(status == STATUS(NULL_ARGUMENT) || status == STATUS(BAD_ARGUMENT) ||
                        status == STATUS(NOT_INITIALIZED) || status == STATUS(OUT_OF_RANGE) ||
                        (status == STATUS(NOT_FINITE) && (!px || !fuzz_all_finite(px, MNX) || !isfinite(t))),
                    "solve refused but changed the plan", status);
    check_order(status, 0, "solve before init");
    if (!px) check_status(refused(status), "solve(x0 NULL) not refused", status);
    if (to && (max_iter < 1 || max_iter > DIM(MAX_SOLVE_ITER) || !isfinite(tol) || !(tol > 0.0)))
        check_status(refused(status), "solve_to: bad max_iter/tol accepted", status);
    if (!refused(status)) planned = 1;
    if (SUCCEEDED(status) || status == STATUS(NOT_CONVERGED))
        check_plan("solve/solve_to: plan", 1);
}

static void op_shift(void)
{
    int status;
    take(&before);
    status = FN(shift)(&ws);
    TRACE("shift() -> %d\n", status);
    check_unchanged(status != STATUS(OK), "shift refused but changed the plan", status);
    check_order(status, 1, "shift before init/initialize");
    if (status == STATUS(OK)) check_plan("shift: plan", 0);
}

static void op_preparation(void)
{
    int status;
    take(&before);
    status = FN(preparation)(&ws);
    TRACE("preparation() -> %d\n", status);
    check_unchanged(status == STATUS(NOT_INITIALIZED) || status == STATUS(NULL_ARGUMENT),
                    "preparation refused but changed the plan", status);
    check_order(status, 1, "preparation before init/initialize");
}

static void op_simulate(fuzz_input *in)
{
    double x[MNX], u[MNU], u0[MNU], xn[MNX];
    const double t = fuzz_double(in, plan_time());
    const uint8_t nulls = fuzz_byte(in);
    const double *px, *pu;
    double *pxn;
    int l, status;
    state_near(in, x, isfinite(t) && fabs(t) <= DIM(MAX_TIME) ? t : 0.0);
    for (l = 0; l < MNU; ++l) u0[l] = 0.5 * (u_min[l] + u_max[l]);
    fuzz_doubles(in, u, u0, MNU);
    px = nulls % 16 == 1 ? NULL : x;
    pu = nulls % 16 == 2 ? NULL : u;
    pxn = nulls % 16 == 3 ? NULL : xn;
    memcpy(xn, x, sizeof(xn));
    TRACE("simulate(ws=%s", nulls & 16 ? "NULL" : "ws");
    TRACE_VEC("x", px, MNX);
    TRACE_VEC("u", pu, MNU);
    TRACE(" t=%.17g xn=%s", t, pxn ? "xn" : "NULL");
    status = FN(simulate)(nulls & 16 ? NULL : &ws, px, pu, t, pxn);
    trace_status(status);
    if (!px || !pu || !pxn) check_status(status == STATUS(NULL_ARGUMENT), "simulate with NULL", status);
    if (status == STATUS(OK)) check(fuzz_all_finite(xn, MNX), "simulate: next state not finite");
    else if (pxn) check(memcmp(xn, x, sizeof(xn)) == 0, "simulate failed but wrote xn");
}

/* Valid samples on the plan: feedback at its prediction, shift, preparation. */
static void op_valid_samples(fuzz_input *in)
{
    const int count = fuzz_byte(in) % 8;
    double x[MNX];
    int k, status = -1;
    for (k = 0; k < count; ++k) {
        if (FN(plan_state)(&ws, 0, x) != STATUS(OK)) break;
        status = FN(feedback)(&ws, x);
        if (SUCCEEDED(status)) check_plan("feedback (valid): plan", 1);
        FN(shift)(&ws);
        FN(preparation)(&ws);
    }
    TRACE("valid_samples(%d) -> last feedback %d\n", count, status);
}

/* Every call on a NULL workspace, and the getters with their optional pointers NULL. */
static void op_getters(fuzz_input *in)
{
    double x[MNX], u[MNU];
    const int k = fuzz_int(in, 0, N, N);
    int status;
    memset(x, 0, sizeof(x));
    memset(u, 0, sizeof(u));
    TRACE("getters and NULL workspace calls (plan_state k=%d)\n", k);
    FN(init)(NULL);
    check(FN(set_options)(NULL, 1, 1e-4, 0) == STATUS(NULL_ARGUMENT), "set_options(NULL)");
    check(FN(initialize)(NULL, x, 0.0) == STATUS(NULL_ARGUMENT), "initialize(NULL)");
    check(FN(preparation)(NULL) == STATUS(NULL_ARGUMENT), "preparation(NULL)");
    check(FN(feedback)(NULL, x) == STATUS(NULL_ARGUMENT), "feedback(NULL)");
    check(FN(iterate)(NULL, x) == STATUS(NULL_ARGUMENT), "iterate(NULL)");
    check(FN(solve)(NULL, x, 0.0) == STATUS(NULL_ARGUMENT), "solve(NULL)");
    check(FN(solve_to)(NULL, x, 0.0, 1, 1e-4) == STATUS(NULL_ARGUMENT), "solve_to(NULL)");
    check(FN(set_time)(NULL, 0.0) == STATUS(NULL_ARGUMENT), "set_time(NULL)");
    check(FN(set_row_distances)(NULL, x) == STATUS(NULL_ARGUMENT), "set_row_distances(NULL)");
    check(FN(shift)(NULL) == STATUS(NULL_ARGUMENT), "shift(NULL)");
    check(FN(plan_state)(NULL, 0, x) == STATUS(NULL_ARGUMENT), "plan_state(NULL)");
    check(FN(status)(NULL) == STATUS(NULL_ARGUMENT), "status(NULL)");
    check(FN(relaxations)(NULL) == 0 && FN(capped)(NULL) == 0 && FN(qp_iterations)(NULL) == 0 &&
              FN(gn_iterations)(NULL) == 0 && FN(active_set)(NULL, NULL) == 0,
          "counters(NULL)");
    check(isnan(FN(time)(NULL)) && isnan(FN(cost)(NULL)) && isnan(FN(kkt)(NULL)) &&
              isnan(FN(preparation_time)(NULL)) && isnan(FN(feedback_time)(NULL)),
          "NaN getters(NULL)");
    FN(get)(NULL, NULL, NULL, u);
    FN(get_reference)(NULL, NULL, NULL);
    /* the real workspace, optional pointers NULL */
    FN(get)(&ws, NULL, NULL, NULL);
    FN(get_reference)(&ws, NULL, NULL);
    FN(reference_at)(&ws, plan_time(), NULL, NULL);
    FN(reference_at)(NULL, plan_time(), x, u);
    check(FN(plan_state)(&ws, 0, NULL) == STATUS(NULL_ARGUMENT), "plan_state(x NULL)");
    status = FN(plan_state)(&ws, k, x);
    check_status((status == STATUS(OK)) == (k >= 0 && k <= N), "plan_state: k range", status);
    check(FN(active_set)(&ws, NULL) >= 0, "active_set");
    (void)FN(cost)(&ws);
    (void)FN(kkt)(&ws);
    (void)FN(status)(&ws);
}

static void recovery(void)
{
    const double t0 = 0.0;
    double x[MNX], u0[MNU], xn[MNX];
    int k, status;
    if (!inited) {   /* the sequence never reached init (the workspace was zeroed) */
        FN(init)(&ws);
        inited = 1;
    }
    FN(reference_at)(&ws, t0, x, NULL);
    status = FN(initialize)(&ws, x, t0);
    TRACE("recovery: initialize(reference at %.17g) -> %d\n", t0, status);
    check_status(status == STATUS(OK), "recovery: initialize at the reference", status);
    status = FN(preparation)(&ws);
    check_status(status == STATUS(OK), "recovery: preparation", status);
    for (k = 0; k < 20; ++k) {
        status = FN(feedback)(&ws, x);
        if (fuzz_trace_on() && (k >= 18 || !SUCCEEDED(status)))
            TRACE("recovery %d: feedback -> %d\n", k, status);
        check_status(SUCCEEDED(status), "no recovery on valid data (feedback)", status);
        check_plan("recovery: plan", 1);
        FN(get)(&ws, NULL, NULL, u0);
        status = FN(simulate)(&ws, x, u0, FN(time)(&ws), xn);
        check_status(status == STATUS(OK), "recovery: simulate", status);
        memcpy(x, xn, sizeof(x));
        status = FN(shift)(&ws);
        check_status(status == STATUS(OK), "recovery: shift", status);
        status = FN(preparation)(&ws);
        check_status(status == STATUS(OK), "no recovery on valid data (preparation)", status);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    int calls = 0, before_init;
    memset(&ws, 0, sizeof(ws));   /* never initialised: calls before init are refused */
    inited = planned = solves = 0;
    TRACE("--- %s: zeroed workspace\n", FUZZ_NAME);
    before_init = fuzz_byte(&in) % 4;
    while (fuzz_more(&in) && calls++ < 64) {
        if (!inited && calls > before_init) {
            FN(init)(&ws);
            inited = 1;
            TRACE("init\n");
        }
        switch (fuzz_byte(&in) % 15) {
        case 0: op_set_options(&in); break;
        case 1: op_set_time(&in); break;
        case 2: op_set_row_distances(&in); break;
        case 3: op_initialize(&in); break;
        case 4: op_preparation(); break;
        case 5:
        case 6: op_feedback(&in, 0); break;
        case 7: op_feedback(&in, 1); break;
        case 8:
            if (solves++ < MAX_SOLVES) op_solve(&in, fuzz_byte(&in) % 4 != 0);
            else op_preparation();
            break;
        case 9: op_feedback(&in, 0); break;
        case 10: op_shift(); break;
        case 11: op_simulate(&in); break;
        case 12: op_getters(&in); break;
        default: op_valid_samples(&in); break;
        }
    }
    recovery();
    return 0;
}
