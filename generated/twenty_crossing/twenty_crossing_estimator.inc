/* A robot's estimator as the station runs it: its MHE with heading hypotheses, or its EKF.
 * Instantiated by the robot's generated source:
 *
 *   ESTIMATOR      the workspace type;  ESTIMATOR_FN(name)  the public name of a call
 *   MHE            the robot's MHE workspace type;  MHE_CALL(name), EKF_CALL(name)  its calls
 *   NX             states;  HEADING  index of the heading in the state
 *   HYPOTHESES     initial headings solved side by side (hypothesis_heading[HYPOTHESES])
 *   KEEP_UNTIL     samples after which only the best hypothesis is kept
 *   RESTARTS       turned restarts of the best hypothesis at the reduction (< 2: none)
 *   REFINE_ITERATIONS, REFINE_TOLERANCE   Gauss-Newton iterations of one hypothesis' or one
 *                  restart's convergence at the reduction, and its step tolerance
 *   STARTUP_ITERATIONS   of those, at most this many a sample (the reduction's bounded work;
 *                  set_startup_budget changes it: a station gives it to a few robots at once)
 *   FLAT_HEADING_SIGMA   heading sigma of the arrival prior when hypotheses compete
 *   SAMPLE_ITERATIONS    Gauss-Newton iterations the single MHE may take a sample (1: the
 *                  real-time iteration alone); beyond the first only while its window is not
 *                  settled: the newest state's real-time step beyond SETTLED_SIGMAS sigmas of
 *                  its prediction (0: always)
 *   SAMPLE_TOLERANCE     the step size at which those iterations stop (converged)
 *   DEFAULT_KIND   TWENTY_CROSSING_ESTIMATE_MHE or TWENTY_CROSSING_ESTIMATE_EKF (the spec's)
 *
 * The heading is not measured and the MHE's cost is not convex in it: while the window fills,
 * one MHE per initial heading runs, the lowest cost is reported and the covariance is that of
 * the Gaussian mixture of the hypotheses (honest while they disagree). At KEEP_UNTIL samples
 * every hypothesis is iterated to convergence and the best one is restarted with its heading
 * trajectory turned by RESTARTS offsets over the circle, each iterated to convergence; the
 * lowest cost is kept as the only MHE. Two basins 0.5-1 rad apart are common while the motion is
 * short, and a real-time iteration started early can settle in the wrong one.
 *
 * The single MHE then takes one real-time iteration a sample; a window whose real-time step was
 * large (new data far from the linearisation: a sample after the reduction, noisy sensors, a
 * turn) is iterated on, up to SAMPLE_ITERATIONS in all (the spec's share of the budget), until
 * converged. A settled window's step is small: it costs what the real-time iteration costs. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "twenty_crossing_linalg.h"
#include "twenty_crossing_modes.h"
#include "twenty_crossing_timer.h"

/* The MHE's phases: hypotheses side by side, their convergence, restarts of the best, one MHE. */
enum { PHASE_HYPOTHESES, PHASE_CONVERGE, PHASE_RESTARTS, PHASE_SINGLE };

#define READY_MAGIC 0x45535431   /* set by init: a zeroed or garbage workspace is refused */
#define KEPT_BYTES offsetof(MHE, F)   /* an MHE's lasting state (twenty_crossing_mhe_workspace.inc) */

size_t ESTIMATOR_FN(sizeof)(void)
{
    return sizeof(ESTIMATOR);
}

/* The workspace went through init: TWENTY_CROSSING_OK, TWENTY_CROSSING_NULL_ARGUMENT, TWENTY_CROSSING_NOT_INITIALIZED. */
static int usable(ESTIMATOR const *e)
{
    if (!e) return TWENTY_CROSSING_NULL_ARGUMENT;
    return e->ready == READY_MAGIC ? TWENTY_CROSSING_OK : TWENTY_CROSSING_NOT_INITIALIZED;
}

/* The jump gate's sigmas from those of the odometry (the robot's speeds, then the observer's;
 * the turn rate last in both) and the measurement (range, then the angles). */
static void set_jump_noise(ESTIMATOR *e, const double *odometry_sigma, const double *measurement_sigma)
{
    const double *observer = odometry_sigma + NU;
    double robot2 = 0.0, observer2 = 0.0, angle = 0.0;
    int i;
    for (i = 0; i < NU; ++i) robot2 += robot_linear[i] * odometry_sigma[i] * odometry_sigma[i];
    for (i = 0; i < 3; ++i) {
        const double s = observer_axis[i] >= 0 ? observer[observer_axis[i]] : 0.0;
        observer2 += s * s;
    }
    for (i = 1; i < NY; ++i) angle = measurement_sigma[i] > angle ? measurement_sigma[i] : angle;
    e->speed_sigma = sqrt(robot2);
    e->observer_speed_sigma = sqrt(observer2);
    e->observer_turn_sigma = observer[NXI - 1];
    e->range_sigma = measurement_sigma[0];
    e->angle_sigma = angle;
}

void ESTIMATOR_FN(init)(ESTIMATOR *e)
{
    int h;
    if (!e) return;
    memset(e, 0, sizeof(*e));
    e->ready = READY_MAGIC;
    MHE_CALL(init)(&e->mhe);
    for (h = 0; h <= HYPOTHESES; ++h) {
        if (h < HYPOTHESES) memcpy(e->kept[h], &e->mhe, KEPT_BYTES);
        e->home[h] = h;
        e->slot[h] = h;
    }
    e->resident = HYPOTHESES;
    EKF_CALL(init)(&e->ekf);
    e->kind = DEFAULT_KIND;
    e->budget = STARTUP_ITERATIONS;
    e->live = HYPOTHESES;
    for (h = 0; h < HYPOTHESES; ++h) e->heading[h] = hypothesis_heading[h];
    for (h = 0; h < NX; ++h) e->P[h * NX + h] = 1.0;
    set_jump_noise(e, initial_odometry_sigma, initial_measurement_sigma);
}

int ESTIMATOR_FN(set_kind)(ESTIMATOR *e, int kind)
{
    const int status = usable(e);
    if (status != TWENTY_CROSSING_OK) return status;
    if (kind != TWENTY_CROSSING_ESTIMATE_MHE && kind != TWENTY_CROSSING_ESTIMATE_EKF) return TWENTY_CROSSING_BAD_ARGUMENT;
    e->kind = kind;
    e->started = 0;
    return TWENTY_CROSSING_OK;
}

/* Trades an MHE's lasting state for a kept one, a block at a time. */
static void trade(MHE *m, double *kept)
{
    unsigned char *a = (unsigned char *)m, *b = (unsigned char *)kept, t[256];
    size_t i;
    for (i = 0; i < KEPT_BYTES; i += sizeof(t)) {
        const size_t n = KEPT_BYTES - i < sizeof(t) ? KEPT_BYTES - i : sizeof(t);
        memcpy(t, a + i, n);
        memcpy(a + i, b + i, n);
        memcpy(b + i, t, n);
    }
}

/* MHE p made the resident one: it and the resident trade places. The scratch in mhe is
 * another's, so p's next feedback linearises again (as its preparation did: the same
 * numbers). */
static MHE *mhe_of(ESTIMATOR *e, int p)
{
    if (e->resident != p) {
        const int k = e->home[p];
        trade(&e->mhe, e->kept[k]);
        e->home[e->resident] = k;
        e->mhe.linearised = 0;
        e->resident = p;
    }
    return &e->mhe;
}

/* The EKF checks the sigmas as every MHE does: refused by it, nothing has changed. The jump
 * gate takes them too (a sensor noisier than the spec's must not read as jumps). */
int ESTIMATOR_FN(set_noise)(ESTIMATOR *e, const double *odometry_sigma, const double *measurement_sigma)
{
    int h, status = usable(e);
    if (status != TWENTY_CROSSING_OK) return status;
    status = EKF_CALL(set_noise)(&e->ekf, odometry_sigma, measurement_sigma);
    for (h = 0; h <= HYPOTHESES && status == TWENTY_CROSSING_OK; ++h) {
        status = MHE_CALL(set_noise)(mhe_of(e, h), odometry_sigma, measurement_sigma);
    }
    if (status == TWENTY_CROSSING_OK) set_jump_noise(e, odometry_sigma, measurement_sigma);
    return status;
}

static MHE *hypothesis(ESTIMATOR *e, int h)
{
    return mhe_of(e, e->slot[h]);
}

/* Hypothesis `to` becomes a copy of `from`, its scratch too (the resident MHE is the copy). */
static void copy_hypothesis(ESTIMATOR *e, int to, int from)
{
    const MHE *m = hypothesis(e, from);   /* resident first: `to` is kept then */
    const int k = e->home[e->slot[to]];
    memcpy(e->kept[k], m, KEPT_BYTES);
    e->home[e->slot[from]] = k;
    e->resident = e->slot[to];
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
    if (e->kind == TWENTY_CROSSING_ESTIMATE_EKF) EKF_CALL(get)(&e->ekf, e->x, e->P);
    else MHE_CALL(get)(hypothesis(e, e->best), e->x, e->P);
}

static int start(ESTIMATOR *e, const double *y)
{
    int h, status = TWENTY_CROSSING_OK;
    if (e->kind == TWENTY_CROSSING_ESTIMATE_EKF) return EKF_CALL(start)(&e->ekf, y);
    e->live = HYPOTHESES;
    e->phase = PHASE_HYPOTHESES;
    for (h = 0; h <= HYPOTHESES; ++h) {
        e->slot[h] = h;
        e->failed[h] = 0;
    }
    for (h = 0; h < HYPOTHESES; ++h) e->heading[h] = hypothesis_heading[h];
    for (h = 0; h < e->live; ++h) {
        MHE *m = hypothesis(e, h);
        const int st = MHE_CALL(start)(m, y);
        MHE_CALL(set_heading)(m, e->heading[h]);
        if (e->live > 1) flatten_heading_prior(m);
        if (status == TWENTY_CROSSING_OK) status = st;
    }
    return status;
}

/* ---- what the station gives, checked part by part before an MHE or the EKF sees it */

/* Where a measurement puts the robot (eq. 14's position). */
static void measured_position(const double *y, double *p)
{
    const double r = y[0], bearing = y[1], elevation = NY > 2 ? y[NY - 1] : 0.0;
    p[0] = r * cos(elevation) * cos(bearing);
    p[1] = r * cos(elevation) * sin(bearing);
    p[2] = r * sin(elevation);
}

static void remember(ESTIMATOR *e, const double *y)
{
    measured_position(y, e->last_position);
    e->last_range = y[0];
    e->travel = 0.0;
    e->spread2 = 0.0;
    e->turn_spread2 = 0.0;
}

/* The norm of the linear speeds among the first n of v (the last one is the turn rate wz). */
static double linear_speed(const double *v, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i + 1 < n; ++i) s += v[i] * v[i];
    return sqrt(s);
}

/* Over one sample of the observer's odometry xi: where the last measured position of a robot
 * standing still now appears (the observer moved by xi's speeds and turned by its wz: eq. 1-3's
 * observer terms), and what the robot's own speeds u (NULL: missing, its limits) and the
 * odometry's noise let it move beyond that. The noise adds up as a random walk (sigma sqrt(k)),
 * the speeds as a sum: a robot held still with a biased sensor keeps a tight gate. */
static void follow_motion(ESTIMATOR *e, const double *u, const double *xi, int xi_given)
{
    double *p = e->last_position, v[3], c, s, x, y, r;
    int a;
    for (a = 0; a < 3; ++a) v[a] = observer_axis[a] >= 0 ? xi[observer_axis[a]] : 0.0;
    c = cos(DT * xi[NXI - 1]);
    s = sin(DT * xi[NXI - 1]);
    x = p[0] - DT * v[0];
    y = p[1] - DT * v[1];
    p[0] = c * x + s * y;
    p[1] = -s * x + c * y;
    p[2] -= DT * v[2];
    r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    e->travel += DT * (u ? linear_speed(u, NU) : ROBOT_SPEED);
    if (!xi_given) e->travel += DT * (linear_speed(xi, NXI) + fabs(xi[NXI - 1]) * r);
    e->spread2 += DT * DT * ((u ? e->speed_sigma * e->speed_sigma : 0.0)
                             + e->observer_speed_sigma * e->observer_speed_sigma);
    e->turn_spread2 += DT * DT * e->observer_turn_sigma * e->observer_turn_sigma * r * r;
}

/* 1 when y could follow the measurement last taken: its position within an ellipsoid around
 * where that one now appears (follow_motion): as far as the robot could have moved, plus
 * JUMP_SIGMAS of the noise since and of the two measurements, along the line of sight (the
 * ranges' noise) and across it (the angles' and the observer's turn noise: a turn moves a far
 * robot sideways, never in range). A run of consistent outliers (a multipath bias of metres in
 * range) is refused for as long as the robot could not have got there, whatever the gate does:
 * the estimate keeps to its odometry, and its covariance grows. */
static int plausible(ESTIMATOR const *e, const double *y)
{
    const double *q = e->last_position;
    const double sight = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    double p[3], d2 = 0.0, along = 0.0, along_reach, across_reach;
    int i;
    measured_position(y, p);
    for (i = 0; i < 3; ++i) {
        d2 += (p[i] - q[i]) * (p[i] - q[i]);
        along += sight > 0.0 ? (p[i] - q[i]) * q[i] / sight : 0.0;
    }
    along_reach = e->travel + JUMP_SIGMAS * sqrt(e->spread2 + 2.0 * e->range_sigma * e->range_sigma);
    across_reach = e->travel + JUMP_SIGMAS * sqrt(e->spread2 + e->turn_spread2
                                                  + (y[0] * y[0] + e->last_range * e->last_range)
                                                    * e->angle_sigma * e->angle_sigma);
    return along * along / (along_reach * along_reach)
           + (d2 - along * along) / (across_reach * across_reach) <= 1.0;
}

/* The sample's data as the estimators take them: a measurement with a component not finite or
 * outside its box, or implausible, is missing (counted as gated: one bad component costs the
 * measurement, not the sample's odometry); odometry outside its box is missing (held). Returns
 * 1 when the measurement should start the estimate again instead: it is implausible after a
 * start no measurement has yet agreed with (an outlier first is no anchor: every true
 * measurement after it would read as a jump for as long as the robot could not have got there,
 * the whole run for a few metres' outlier). */
static int screen_inputs(ESTIMATOR *e, const double **y, const double **u, const double **xi)
{
    if (*u && twenty_crossing_check_box(NU, *u, speed_box) != TWENTY_CROSSING_OK) *u = NULL;
    if (*xi && twenty_crossing_check_box(NXI, *xi, speed_box + NU) != TWENTY_CROSSING_OK) *xi = NULL;
    if (*xi) memcpy(e->xi_last, *xi, sizeof(e->xi_last));
    follow_motion(e, *u, e->xi_last, *xi != NULL);
    if (!*y) return 0;
    if (twenty_crossing_check_measurement(NY, *y, angle_row, MIN_RANGE, MAX_RANGE) != TWENTY_CROSSING_OK) {
        *y = NULL;
        ++e->gated;
        return 0;
    }
    if (!plausible(e, *y)) {
        if (!e->confirmed) return 1;
        *y = NULL;
        ++e->gated;
        return 0;
    }
    e->confirmed = 1;
    remember(e, *y);
    return 0;
}

/* The estimate from y alone (a checked measurement), its anchor for the jump gate not yet
 * confirmed. */
static void begin(ESTIMATOR *e, const double *y)
{
    remember(e, y);
    e->confirmed = 0;
    e->status = start(e, y);
    e->started = e->status == TWENTY_CROSSING_OK; /* a failed start is tried again with the next measurement */
    e->samples = 1;
    e->best = 0;
    publish(e);
}

/* Eq. 14 from the first measurement (every hypothesis at its heading). Returns TWENTY_CROSSING_OK,
 * TWENTY_CROSSING_NOT_FINITE, TWENTY_CROSSING_NOT_POSITIVE_DEFINITE. A refused measurement changes nothing: a running
 * estimator goes on. */
int ESTIMATOR_FN(start)(ESTIMATOR *e, const double *y)
{
    const double t0 = twenty_crossing_seconds();
    int status = usable(e);
    if (status == TWENTY_CROSSING_OK && !y) status = TWENTY_CROSSING_NULL_ARGUMENT;
    if (status == TWENTY_CROSSING_OK) status = twenty_crossing_check_measurement(NY, y, angle_row, MIN_RANGE, MAX_RANGE);
    if (status != TWENTY_CROSSING_OK) return status;
    begin(e, y);
    e->feedback_time = twenty_crossing_seconds() - t0;
    e->preparation_time = 0.0;
    return e->status;
}

/* Covariance of the hypotheses as a Gaussian sum around the reported one: weights
 * exp(-(J_h - J_min) / 2), the spread of their estimates (heading wrapped) added to their own
 * covariances. */
static void mixture_covariance(ESTIMATOR *e, const double *cost)
{
    double w[HYPOTHESES + 1], sum = 0.0, lowest = HUGE_VAL;
    int h, i, j;
    for (h = 0; h < e->live; ++h) {
        if (cost[h] < lowest) lowest = cost[h];
    }
    for (h = 0; h < e->live; ++h) {
        w[h] = cost[h] < HUGE_VAL ? exp(-0.5 * (cost[h] - lowest)) : 0.0;
        sum += w[h];
    }
    if (!(sum > 0.0)) return;   /* no usable hypothesis: the reported one's own covariance */
    memset(e->P, 0, sizeof(e->P));
    for (h = 0; h < e->live; ++h) {
        double x[NX], P[NX * NX], d[NX];
        const double wh = w[h] / sum;
        if (wh < 1e-12) continue;
        MHE_CALL(get)(hypothesis(e, h), x, P);
        for (i = 0; i < NX; ++i) d[i] = x[i] - e->x[i];
        d[HEADING] = twenty_crossing_wrap_angle(d[HEADING]);
        for (i = 0; i < NX; ++i) {
            for (j = 0; j < NX; ++j) e->P[i * NX + j] += wh * (P[i * NX + j] + d[i] * d[j]);
        }
    }
    twenty_crossing_symmetrize(NX, e->P);
}

/* The heading offset of restart r: RESTARTS offsets over the circle, -pi first. */
static double restart_delta(int r)
{
    return (double)r * ((TWENTY_CROSSING_PI - (-TWENTY_CROSSING_PI)) / RESTARTS) + (-TWENTY_CROSSING_PI);
}

static double usable_cost(MHE const *m, int status)
{
    return status == TWENTY_CROSSING_OK || status == TWENTY_CROSSING_NOT_CONVERGED ? MHE_CALL(cost)(m) : HUGE_VAL;
}

static int lowest(const double *cost, int n)
{
    int h, best = 0;
    for (h = 1; h < n; ++h) {
        if (cost[h] < cost[best]) best = h;
    }
    return best;
}

/* Up to `budget` Gauss-Newton iterations of the current reduction task on m (its total capped
 * at REFINE_ITERATIONS); 1 when the task is done (converged, failed or its iterations spent). */
static int work_on(ESTIMATOR *e, MHE *m, int *budget, int *status)
{
    int n = REFINE_ITERATIONS - e->task_iterations, used;
    if (n > *budget) n = *budget;
    *status = MHE_CALL(iterate)(m, n, REFINE_TOLERANCE);
    used = MHE_CALL(last_iterations)(m);
    if (used < 1) used = 1;
    *budget -= used;
    e->task_iterations += used;
    e->reduction_iterations += used;
    return *status != TWENTY_CROSSING_NOT_CONVERGED || e->task_iterations >= REFINE_ITERATIONS;
}

/* The first phase's end: the hypothesis of lowest cost is kept (slot 0), the others are spares. */
static void keep_best(ESTIMATOR *e)
{
    double cost[HYPOTHESES] = {0.0};  /* one hypothesis: gcc cannot see live >= 1 */
    int h, r, keep;
    for (h = 0; h < e->live; ++h) {
        cost[h] = e->failed[h] ? HUGE_VAL : MHE_CALL(cost)(hypothesis(e, h));
    }
    h = lowest(cost, e->live);
    keep = e->slot[h];
    e->heading[0] = e->heading[h];
    e->failed[0] = !(cost[h] < HUGE_VAL);
    for (h = 0, r = 1; h <= HYPOTHESES; ++h) {
        if (h != keep) e->slot[r++] = h;
    }
    e->slot[0] = keep;
    e->live = 1;
    e->phase = PHASE_RESTARTS;
    e->task = 0;
}

/* Begins the next restart (a turned copy of the kept hypothesis in slot 1); 0 when none is left. */
static int next_restart(ESTIMATOR *e)
{
    while (e->task < RESTARTS && fabs(restart_delta(e->task)) < 1e-12) ++e->task;
    if (RESTARTS < 2 || e->task >= RESTARTS) return 0;
    copy_hypothesis(e, 1, 0);
    MHE_CALL(rotate_heading)(hypothesis(e, 1), restart_delta(e->task));
    e->failed[1] = e->failed[0];
    e->live = 2;
    e->task_iterations = 0;
    return 1;
}

/* The restart's end: the turned copy (slot 1) replaces the kept one when its cost is lower. */
static void judge_restart(ESTIMATOR *e, int status)
{
    const double c = e->failed[1] ? HUGE_VAL : usable_cost(hypothesis(e, 1), status);
    const double kept = e->failed[0] ? HUGE_VAL : MHE_CALL(cost)(hypothesis(e, 0));
    if (c < kept - 1e-9) {
        const int t = e->slot[0];
        e->slot[0] = e->slot[1];
        e->slot[1] = t;
        e->failed[0] = 0;
        e->heading[0] += restart_delta(e->task);
    }
    e->live = 1;
    ++e->task;
}

/* The reduction to one hypothesis, STARTUP_ITERATIONS Gauss-Newton iterations a sample (the
 * live hypotheses keep taking every sample's data meanwhile): each hypothesis iterated to
 * convergence, the lowest cost kept, then restarted from turned headings one at a time, each
 * restart kept when it ends with a lower cost. */
static void reduction_work(ESTIMATOR *e)
{
    int budget = e->budget, status = TWENTY_CROSSING_OK;
    while (budget > 0 && e->phase != PHASE_SINGLE) {
        if (e->phase == PHASE_CONVERGE) {
            if (!e->failed[e->task] && !work_on(e, hypothesis(e, e->task), &budget, &status))
                continue;
            e->failed[e->task] |= status != TWENTY_CROSSING_OK && status != TWENTY_CROSSING_NOT_CONVERGED;
            e->task_iterations = 0;
            status = TWENTY_CROSSING_OK;
            if (++e->task == e->live) keep_best(e);
        } else if (e->live == 1) {
            if (!next_restart(e)) {
                e->phase = PHASE_SINGLE;
                ++e->reductions;
            }
        } else if (work_on(e, hypothesis(e, 1), &budget, &status)) {
            judge_restart(e, status);
        }
    }
}

/* Every turned copy of the single MHE's window converged too, the lowest cost kept. Only one
 * hypothesis is resident at a time (mhe_of): the copy is made by copy_hypothesis and the costs
 * are kept as numbers, never as two pointers at once. */
static void restart_sample(ESTIMATOR *e)
{
    double best = MHE_CALL(cost)(hypothesis(e, 0));
    int r;
    for (r = 0; r < RESTARTS; ++r) {
        MHE *c;
        double cost;
        int st;
        if (fabs(restart_delta(r)) < 1e-12) continue;
        copy_hypothesis(e, 1, 0);
        c = hypothesis(e, 1);
        if (MHE_CALL(rotate_heading)(c, restart_delta(r)) != TWENTY_CROSSING_OK) continue;
        st = MHE_CALL(iterate)(c, SAMPLE_ITERATIONS, SAMPLE_TOLERANCE);
        e->sample_iterations += MHE_CALL(last_iterations)(c);
        cost = usable_cost(c, st);
        if (cost < best - 1e-9) {
            const int t = e->slot[0];
            e->slot[0] = e->slot[1];
            e->slot[1] = t;
            best = cost;
        }
    }
}

/* The single MHE's iterations beyond the real-time one, while its window is not settled. */
static void settle(ESTIMATOR *e)
{
    MHE *m = hypothesis(e, 0);
    if (SAMPLE_ITERATIONS < 2 || e->failed[0] || !(MHE_CALL(step_sigmas)(m) > SETTLED_SIGMAS)) return;
    /* a failure restores the real-time iteration's window and estimate (twenty_crossing_mhe_converged.inc) */
    (void)MHE_CALL(iterate)(m, SAMPLE_ITERATIONS - 1, SAMPLE_TOLERANCE);
    e->sample_iterations += MHE_CALL(last_iterations)(m);
    if (SAMPLE_RESTARTS) restart_sample(e);
}

static int mhe_feedback(ESTIMATOR *e, const double *y, const double *u, const double *xi)
{
    /* every hypothesis takes the same data: count it once, on the first */
    const int gated = MHE_CALL(gated)(hypothesis(e, 0)), held = MHE_CALL(held)(hypothesis(e, 0));
    double cost[HYPOTHESES + 1];
    int status[HYPOTHESES + 1], h, best;
    for (h = 0; h < e->live; ++h) {
        const int reacquired = MHE_CALL(reacquired)(hypothesis(e, h));
        status[h] = MHE_CALL(feedback)(hypothesis(e, h), y, u, xi);
        e->reacquired += MHE_CALL(reacquired)(hypothesis(e, h)) - reacquired;
        /* while the hypotheses compete a failure counts for this sample; later for good */
        e->failed[h] = (e->phase != PHASE_HYPOTHESES && e->failed[h]) || status[h] != TWENTY_CROSSING_OK;
    }
    e->gated += MHE_CALL(gated)(hypothesis(e, 0)) - gated;
    e->held += MHE_CALL(held)(hypothesis(e, 0)) - held;
    ++e->samples;
    if (e->phase == PHASE_HYPOTHESES && e->samples >= KEEP_UNTIL && (e->live > 1 || RESTARTS > 1)) {
        e->phase = PHASE_CONVERGE;
        e->task = e->task_iterations = 0;
    }
    if (e->phase == PHASE_CONVERGE || e->phase == PHASE_RESTARTS) reduction_work(e);
    else if (e->phase == PHASE_SINGLE && status[0] == TWENTY_CROSSING_OK) settle(e);
    for (h = 0; h < e->live; ++h) {   /* the hypotheses as they are now */
        cost[h] = e->failed[h] ? HUGE_VAL : MHE_CALL(cost)(hypothesis(e, h));
    }
    best = lowest(cost, e->live);
    e->best = cost[best] < HUGE_VAL ? best : 0;
    e->status = cost[best] < HUGE_VAL ? TWENTY_CROSSING_OK : status[0];
    e->cost = cost[e->best];
    publish(e);
    if (e->live > 1) mixture_covariance(e, cost);
    return e->status;
}

static int ekf_feedback(ESTIMATOR *e, const double *y, const double *u, const double *xi)
{
    const int gated = EKF_CALL(gated)(&e->ekf), held = EKF_CALL(held)(&e->ekf);
    const int reacquired = EKF_CALL(reacquired)(&e->ekf);
    int status = EKF_CALL(predict)(&e->ekf, u, xi);
    if (y) {
        const int st = EKF_CALL(update)(&e->ekf, y);
        if (status == TWENTY_CROSSING_OK) status = st;
    }
    e->gated += EKF_CALL(gated)(&e->ekf) - gated;
    e->held += EKF_CALL(held)(&e->ekf) - held;
    e->reacquired += EKF_CALL(reacquired)(&e->ekf) - reacquired;
    e->status = status;
    ++e->samples;
    publish(e);
    return status;
}

/* An estimate the station may plan with: finite, its covariance finite. A call that would
 * publish another keeps the last one with its status TWENTY_CROSSING_DIVERGED (never NaN under OK). */
static int published_sane(ESTIMATOR *e, int status)
{
    if (twenty_crossing_all_finite(NX, e->x) && twenty_crossing_all_finite(NX * NX, e->P)) return status;
    memcpy(e->x, e->x_kept, sizeof(e->x));
    memcpy(e->P, e->P_kept, sizeof(e->P));
    return TWENTY_CROSSING_DIVERGED;
}

/* The new measurement y (NULL: none) and the odometry u, xi of the last sample (screened:
 * screen_inputs). Returns TWENTY_CROSSING_OK, TWENTY_CROSSING_NULL_ARGUMENT, TWENTY_CROSSING_NOT_INITIALIZED, TWENTY_CROSSING_NOT_STARTED (nothing
 * changed), TWENTY_CROSSING_NOT_PREPARED, TWENTY_CROSSING_NOT_FINITE, TWENTY_CROSSING_NOT_POSITIVE_DEFINITE, TWENTY_CROSSING_DIVERGED. */
int ESTIMATOR_FN(feedback)(ESTIMATOR *e, const double *y, const double *u, const double *xi)
{
    const double t0 = twenty_crossing_seconds();
    int status = usable(e);
    if (status != TWENTY_CROSSING_OK) return status;
    if (!e->started) return TWENTY_CROSSING_NOT_STARTED;
    memcpy(e->x_kept, e->x, sizeof(e->x));
    memcpy(e->P_kept, e->P, sizeof(e->P));
    if (screen_inputs(e, &y, &u, &xi)) {   /* the start's measurement was the outlier */
        begin(e, y);
        ++e->reacquired;
        e->feedback_time = twenty_crossing_seconds() - t0;
        return e->status;
    }
    status = e->kind == TWENTY_CROSSING_ESTIMATE_EKF ? ekf_feedback(e, y, u, xi) : mhe_feedback(e, y, u, xi);
    e->status = published_sane(e, status);
    e->feedback_time = twenty_crossing_seconds() - t0;
    return e->status;
}

int ESTIMATOR_FN(set_hold)(ESTIMATOR *e, const double *u)
{
    int h, status = usable(e);
    if (status == TWENTY_CROSSING_OK && !u) status = TWENTY_CROSSING_NULL_ARGUMENT;
    if (status == TWENTY_CROSSING_OK) status = twenty_crossing_check_box(NU, u, speed_box);
    if (status != TWENTY_CROSSING_OK) return status;
    /* the live hypotheses (a spare takes its odometry with its start or as a copy) */
    for (h = 0; h < e->live; ++h) MHE_CALL(set_hold)(hypothesis(e, h), u);
    return EKF_CALL(set_hold)(&e->ekf, u);
}

/* Before the next sample's data: every live hypothesis' preparation (the EKF has none). Returns
 * the reported hypothesis' status. */
int ESTIMATOR_FN(preparation)(ESTIMATOR *e)
{
    const double t0 = twenty_crossing_seconds();
    int h, status = usable(e);
    if (status != TWENTY_CROSSING_OK) return status;
    if (!e->started) return TWENTY_CROSSING_NOT_STARTED;
    if (e->kind == TWENTY_CROSSING_ESTIMATE_MHE) {
        /* the first last: it stays the resident one, its feedback (the first) linearised */
        for (h = e->live - 1; h >= 0; --h) {
            const int st = MHE_CALL(preparation)(hypothesis(e, h));
            if (h == e->best) status = st;
        }
    }
    if (e->status == TWENTY_CROSSING_OK) e->status = status;
    e->preparation_time = twenty_crossing_seconds() - t0;
    return status;
}

void ESTIMATOR_FN(get)(ESTIMATOR const *e, double *x, double *P)
{
    if (!e) return;
    if (x) memcpy(x, e->x, sizeof(e->x));
    if (P) memcpy(P, e->P, sizeof(e->P));
}

/* Getters: a NULL workspace gives TWENTY_CROSSING_NULL_ARGUMENT (status), 0 (counts) or NaN (numbers). */
int ESTIMATOR_FN(status)(ESTIMATOR const *e) { return e ? e->status : TWENTY_CROSSING_NULL_ARGUMENT; }
int ESTIMATOR_FN(started)(ESTIMATOR const *e) { return e ? e->started : 0; }
int ESTIMATOR_FN(hypotheses)(ESTIMATOR const *e)
{
    return e ? (e->kind == TWENTY_CROSSING_ESTIMATE_MHE ? e->live : 1) : 0;
}
int ESTIMATOR_FN(reductions)(ESTIMATOR const *e) { return e ? e->reductions : 0; }
int ESTIMATOR_FN(gated)(ESTIMATOR const *e) { return e ? e->gated : 0; }
int ESTIMATOR_FN(held)(ESTIMATOR const *e) { return e ? e->held : 0; }
int ESTIMATOR_FN(reacquired)(ESTIMATOR const *e) { return e ? e->reacquired : 0; }

int ESTIMATOR_FN(set_startup_budget)(ESTIMATOR *e, int iterations)
{
    const int status = usable(e);
    if (status != TWENTY_CROSSING_OK) return status;
    if (iterations < 0) return TWENTY_CROSSING_BAD_ARGUMENT;
    e->budget = iterations;
    return TWENTY_CROSSING_OK;
}

int ESTIMATOR_FN(reducing)(ESTIMATOR const *e)
{
    return e && e->started && e->kind == TWENTY_CROSSING_ESTIMATE_MHE && e->phase != PHASE_SINGLE;
}
int ESTIMATOR_FN(reduction_iterations)(ESTIMATOR const *e) { return e ? e->reduction_iterations : 0; }
int ESTIMATOR_FN(sample_iterations)(ESTIMATOR const *e) { return e ? e->sample_iterations : 0; }
double ESTIMATOR_FN(cost)(ESTIMATOR const *e) { return e ? e->cost : NAN; }
double ESTIMATOR_FN(feedback_time)(ESTIMATOR const *e) { return e ? e->feedback_time : NAN; }
double ESTIMATOR_FN(preparation_time)(ESTIMATOR const *e) { return e ? e->preparation_time : NAN; }
