/* A robot's estimator as the station runs it: its MHE with heading hypotheses, or its EKF.
 * Instantiated by the robot's generated source:
 *
 *   ESTIMATOR      the workspace type;  ESTIMATOR_FN(name)  the public name of a call
 *   MHE            the robot's MHE workspace type;  MHE_CALL(name), EKF_CALL(name)  its calls
 *   NX             states;  HEADING  index of the heading in the state
 *   HYPOTHESES     initial headings solved side by side (hypothesis_heading[HYPOTHESES])
 *   KEEP_UNTIL     samples after which only the best hypothesis is kept
 *   RESTARTS       turned restarts of the best hypothesis at the reduction (< 2: none)
 *   REFINE_ITERATIONS, REFINE_TOLERANCE   Gauss-Newton iterations of the reduction
 *   FLAT_HEADING_SIGMA   heading sigma of the arrival prior when hypotheses compete
 *   DEFAULT_KIND   MRS_ESTIMATE_MHE or MRS_ESTIMATE_EKF (the spec's)
 *
 * The heading is not measured and the MHE's cost is not convex in it: while the window fills,
 * one MHE per initial heading runs, the lowest cost is reported and the covariance is that of
 * the Gaussian mixture of the hypotheses (honest while they disagree). At KEEP_UNTIL samples
 * every hypothesis is iterated to convergence and the best one is restarted with its heading
 * trajectory turned by RESTARTS offsets over the circle, each iterated to convergence; the
 * lowest cost is kept as the only MHE. Two basins 0.5-1 rad apart are common while the motion is
 * short, and a real-time iteration started early can settle in the wrong one. */
#include <math.h>
#include <string.h>

#include "mrs_linalg.h"
#include "mrs_modes.h"
#include "mrs_timer.h"

size_t ESTIMATOR_FN(sizeof)(void)
{
    return sizeof(ESTIMATOR);
}

void ESTIMATOR_FN(init)(ESTIMATOR *e)
{
    int h;
    memset(e, 0, sizeof(*e));
    for (h = 0; h <= HYPOTHESES; ++h) {
        MHE_CALL(init)(&e->mhe[h]);
        e->slot[h] = h;
    }
    EKF_CALL(init)(&e->ekf);
    e->kind = DEFAULT_KIND;
    e->live = HYPOTHESES;
    for (h = 0; h < HYPOTHESES; ++h) e->heading[h] = hypothesis_heading[h];
    for (h = 0; h < NX; ++h) e->P[h * NX + h] = 1.0;
}

int ESTIMATOR_FN(set_kind)(ESTIMATOR *e, int kind)
{
    if (kind != MRS_ESTIMATE_MHE && kind != MRS_ESTIMATE_EKF) return MRS_BAD_ARGUMENT;
    e->kind = kind;
    e->started = 0;
    return MRS_OK;
}

void ESTIMATOR_FN(set_noise)(ESTIMATOR *e, const double *odometry_sigma, const double *measurement_sigma)
{
    int h;
    for (h = 0; h <= HYPOTHESES; ++h) MHE_CALL(set_noise)(&e->mhe[h], odometry_sigma, measurement_sigma);
    EKF_CALL(set_noise)(&e->ekf, odometry_sigma, measurement_sigma);
}

static MHE *hypothesis(ESTIMATOR *e, int h)
{
    return &e->mhe[e->slot[h]];
}

/* The arrival prior carries no heading information while hypotheses compete (each would be
 * pulled to its own arbitrary mean and their costs would not compare). */
static void flatten_heading_prior(MHE *m)
{
    double xbar[NX], P0[NX * NX];
    int j;
    MHE_CALL(get_window)(m, NULL, NULL, xbar, P0);
    for (j = 0; j < NX; ++j) P0[HEADING * NX + j] = P0[j * NX + HEADING] = 0.0;
    P0[HEADING * NX + HEADING] = FLAT_HEADING_SIGMA * FLAT_HEADING_SIGMA;
    MHE_CALL(set_prior)(m, xbar, P0);
}

static void publish(ESTIMATOR *e)
{
    if (e->kind == MRS_ESTIMATE_EKF) EKF_CALL(get)(&e->ekf, e->x, e->P);
    else MHE_CALL(get)(hypothesis(e, e->best), e->x, e->P);
}

static int start(ESTIMATOR *e, const double *y)
{
    int h, status = MRS_OK;
    if (e->kind == MRS_ESTIMATE_EKF) return EKF_CALL(start)(&e->ekf, y);
    for (h = 0; h < e->live; ++h) {
        MHE *m = hypothesis(e, h);
        const int st = MHE_CALL(start)(m, y);
        MHE_CALL(set_heading)(m, e->heading[h]);
        if (e->live > 1) flatten_heading_prior(m);
        if (status == MRS_OK) status = st;
    }
    return status;
}

/* Eq. 14 from the first measurement (every hypothesis at its heading). Returns MRS_OK,
 * MRS_NOT_FINITE, MRS_NOT_POSITIVE_DEFINITE. */
int ESTIMATOR_FN(start)(ESTIMATOR *e, const double *y)
{
    const double t0 = mrs_seconds();
    e->status = start(e, y);
    e->started = 1;
    e->samples = 1;
    e->best = 0;
    publish(e);
    e->feedback_time = mrs_seconds() - t0;
    e->preparation_time = 0.0;
    return e->status;
}

/* Covariance of the hypotheses as a Gaussian sum around the reported one: weights
 * exp(-(J_h - J_min) / 2), the spread of their estimates (heading wrapped) added to their own
 * covariances. */
static void mixture_covariance(ESTIMATOR *e, const double *cost)
{
    double w[HYPOTHESES], sum = 0.0, lowest = HUGE_VAL;
    int h, i, j;
    for (h = 0; h < e->live; ++h) {
        if (cost[h] < lowest) lowest = cost[h];
    }
    for (h = 0; h < e->live; ++h) {
        w[h] = cost[h] < HUGE_VAL ? exp(-0.5 * (cost[h] - lowest)) : 0.0;
        sum += w[h];
    }
    memset(e->P, 0, sizeof(e->P));
    for (h = 0; h < e->live; ++h) {
        double x[NX], P[NX * NX], d[NX];
        const double wh = w[h] / sum;
        if (wh < 1e-12) continue;
        MHE_CALL(get)(hypothesis(e, h), x, P);
        for (i = 0; i < NX; ++i) d[i] = x[i] - e->x[i];
        d[HEADING] = mrs_wrap_angle(d[HEADING]);
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) e->P[i * NX + j] += wh * (P[i * NX + j] + d[i] * d[j]);
        }
    }
    mrs_symmetrize(NX, e->P);
}

static double usable_cost(MHE const *m, int status)
{
    return status == MRS_OK || status == MRS_NOT_CONVERGED ? MHE_CALL(cost)(m) : HUGE_VAL;
}

static int lowest(const double *cost, int n)
{
    int h, best = 0;
    for (h = 1; h < n; ++h) {
        if (cost[h] < cost[best]) best = h;
    }
    return best;
}

/* The reduction to one hypothesis: each iterated to convergence, the best one restarted from
 * turned headings, the lowest cost kept. */
static void reduce(ESTIMATOR *e, int *status)
{
    double cost[HYPOTHESES], best_cost;
    int h, r, keep, spare = e->slot[e->live];
    for (h = 0; h < e->live; ++h) {
        if (status[h] == MRS_OK) status[h] = MHE_CALL(iterate)(hypothesis(e, h), REFINE_ITERATIONS, REFINE_TOLERANCE);
        cost[h] = usable_cost(hypothesis(e, h), status[h]);
    }
    h = lowest(cost, e->live);
    keep = e->slot[h];
    best_cost = cost[h];
    e->heading[0] = e->heading[h];
    for (r = 0; RESTARTS > 1 && r < RESTARTS; ++r) {
        const double delta = (double)r * ((MRS_PI - (-MRS_PI)) / RESTARTS) + (-MRS_PI);
        double c;
        int st;
        if (fabs(delta) < 1e-12) continue;
        memcpy(&e->mhe[spare], &e->mhe[keep], sizeof(MHE));
        MHE_CALL(rotate_heading)(&e->mhe[spare], delta);
        st = MHE_CALL(iterate)(&e->mhe[spare], REFINE_ITERATIONS, REFINE_TOLERANCE);
        c = usable_cost(&e->mhe[spare], st);
        if (c < best_cost - 1e-9) {
            const int t = keep;
            best_cost = c;
            keep = spare;
            spare = t;
            e->heading[0] += delta;
        }
    }
    /* hypothesis 0 is the kept one; the other slots are spares from now on */
    for (h = 0, r = 1; h <= HYPOTHESES; ++h) {
        if (h != keep) e->slot[r++] = h;
    }
    e->slot[0] = keep;
    e->live = 1;
    e->best = 0;
    e->cost = best_cost;
    e->status = MRS_OK;
    ++e->reductions;
}

static int mhe_feedback(ESTIMATOR *e, const double *y, const double *u, const double *xi)
{
    double cost[HYPOTHESES];
    int status[HYPOTHESES], h, best;
    const int several = e->live > 1;
    for (h = 0; h < HYPOTHESES; ++h) {
        cost[h] = HUGE_VAL;
        status[h] = MRS_NOT_STARTED;
    }
    for (h = 0; h < e->live; ++h) {
        status[h] = MHE_CALL(feedback)(hypothesis(e, h), y, u, xi);
        cost[h] = status[h] == MRS_OK ? MHE_CALL(cost)(hypothesis(e, h)) : HUGE_VAL;
    }
    ++e->samples;
    best = lowest(cost, e->live);
    e->best = cost[best] < HUGE_VAL ? best : 0;
    e->status = status[e->best];
    e->cost = cost[e->best];
    if (several && e->samples >= KEEP_UNTIL) reduce(e, status);
    publish(e);
    if (e->live > 1) mixture_covariance(e, cost);
    return e->status;
}

static int ekf_feedback(ESTIMATOR *e, const double *y, const double *u, const double *xi)
{
    int status = EKF_CALL(predict)(&e->ekf, u, xi);
    if (y) {
        const int st = EKF_CALL(update)(&e->ekf, y);
        if (status == MRS_OK) status = st;
    }
    e->status = status;
    ++e->samples;
    publish(e);
    return status;
}

/* The new measurement y (NULL: none) and the odometry u, xi of the last sample. Returns MRS_OK,
 * MRS_NOT_STARTED, MRS_NOT_PREPARED, MRS_NOT_FINITE, MRS_NOT_POSITIVE_DEFINITE. */
int ESTIMATOR_FN(feedback)(ESTIMATOR *e, const double *y, const double *u, const double *xi)
{
    const double t0 = mrs_seconds();
    int status;
    if (!e->started) {
        status = MRS_NOT_STARTED;
    } else if (e->kind == MRS_ESTIMATE_EKF) {
        status = ekf_feedback(e, y, u, xi);
    } else {
        status = mhe_feedback(e, y, u, xi);
    }
    e->feedback_time = mrs_seconds() - t0;
    return status;
}

/* Before the next sample's data: every live hypothesis' preparation (the EKF has none). Returns
 * the reported hypothesis' status. */
int ESTIMATOR_FN(preparation)(ESTIMATOR *e)
{
    const double t0 = mrs_seconds();
    int h, status = MRS_OK;
    if (!e->started) {
        status = MRS_NOT_STARTED;
    } else if (e->kind == MRS_ESTIMATE_MHE) {
        for (h = 0; h < e->live; ++h) {
            const int st = MHE_CALL(preparation)(hypothesis(e, h));
            if (h == e->best) status = st;
        }
    }
    if (e->status == MRS_OK) e->status = status;
    e->preparation_time = mrs_seconds() - t0;
    return status;
}

void ESTIMATOR_FN(get)(ESTIMATOR const *e, double *x, double *P)
{
    if (x) memcpy(x, e->x, sizeof(e->x));
    if (P) memcpy(P, e->P, sizeof(e->P));
}

int ESTIMATOR_FN(status)(ESTIMATOR const *e) { return e->status; }
int ESTIMATOR_FN(started)(ESTIMATOR const *e) { return e->started; }
int ESTIMATOR_FN(hypotheses)(ESTIMATOR const *e) { return e->kind == MRS_ESTIMATE_MHE ? e->live : 1; }
int ESTIMATOR_FN(reductions)(ESTIMATOR const *e) { return e->reductions; }
double ESTIMATOR_FN(cost)(ESTIMATOR const *e) { return e->cost; }
double ESTIMATOR_FN(feedback_time)(ESTIMATOR const *e) { return e->feedback_time; }
double ESTIMATOR_FN(preparation_time)(ESTIMATOR const *e) { return e->preparation_time; }
