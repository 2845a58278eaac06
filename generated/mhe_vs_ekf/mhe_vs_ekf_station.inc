/* The team station: Algorithm 1 of the paper, one sample at a time, in C. Each robot's
 * estimator (MHE with heading hypotheses, or EKF) takes its new measurement and odometry, the
 * collision rows keep a margin from the estimates' covariances, the NMPC's feedback gives the
 * commands (with a replan when a heading jumped away from the plan, and the shifted plan when a
 * QP fails), and a preparation readies the next sample. Instantiated by the station's generated
 * source:
 *
 *   STATION        the workspace type;  STATION_FN(name)  the public name of a call
 *   NMPC_CALL(name)   the team NMPC's calls;  ROBOTS(X)  X(i, estimator prefix, member) per robot
 *   M NX NU NY     robots, the team's states (the NMPC's state space), the most speeds and
 *                  measurements of a robot: the strides of the station's arrays (robot i's own
 *                  first);  MNX MNU  their team sizes;  NMPC_MNU  the NMPC's team controls
 *   NXR(i) STATE_SLOT(i, l)   robot i's estimator's states and where state l sits in the team's
 *   NUR(i) UO(i)   robot i's speeds and their offset in the NMPC's team controls
 *   NXI NCS NPOS   observer speeds, collision rows per stage, position states (position[NPOS])
 *   HEADING DT     heading index, sample time;  MAX_TIME  the largest |t| of a step (the NMPC's)
 *   row_a[NCS], row_b[NCS] (-1: the observer), row_distance0[NCS]   the rows and their distances
 *   MARGIN_SIGMAS MAX_MARGIN REPLAN_HEADING_JUMP DEFAULT_ESTIMATE   the spec's settings
 *   STILL_AFTER             samples in a row over max_margin before a robot is held still
 *   STARTUP_ROBOTS STARTUP_ITERATIONS   robots reducing hypotheses at once, and their iterations
 */
#include <math.h>
#include <string.h>

#include "mhe_vs_ekf_linalg.h"
#include "mhe_vs_ekf_modes.h"
#include "mhe_vs_ekf_timer.h"

/* ---- the robots' estimators, by index */

static int estimator_start(STATION *st, int i, const double *y)
{
    switch (i) {
#define X(index, E, member) case index: return E##_start(&st->member, y);
    ROBOTS(X)
#undef X
    default: return MHE_VS_EKF_BAD_ARGUMENT;
    }
}

static int estimator_feedback(STATION *st, int i, const double *y, const double *u, const double *xi)
{
    switch (i) {
#define X(index, E, member) case index: return E##_feedback(&st->member, y, u, xi);
    ROBOTS(X)
#undef X
    default: return MHE_VS_EKF_BAD_ARGUMENT;
    }
}

static int estimator_preparation(STATION *st, int i)
{
    switch (i) {
#define X(index, E, member) case index: return E##_preparation(&st->member);
    ROBOTS(X)
#undef X
    default: return MHE_VS_EKF_BAD_ARGUMENT;
    }
}

static int estimator_started(STATION const *st, int i)
{
    switch (i) {
#define X(index, E, member) case index: return E##_started(&st->member);
    ROBOTS(X)
#undef X
    default: return 0;
    }
}

/* The estimate, covariance and the seconds of the last feedback and preparation of robot i. */
static void estimator_results(STATION const *st, int i, double *x, double *P, double *times)
{
    switch (i) {
#define X(index, E, member) case index: E##_get(&st->member, x, P); \
        times[0] = E##_feedback_time(&st->member); times[1] = E##_preparation_time(&st->member); break;
    ROBOTS(X)
#undef X
    default: break;
    }
}

/* Robot i's estimate and covariance in the team's state space (the states it lacks: 0). */
static void team_estimate(STATION *st, int i, double *times)
{
    double x[NX], P[NX * NX];
    double *xt = st->core.x + i * NX, *Pt = st->core.P + i * NX * NX;
    int a, b;
    estimator_results(st, i, x, P, times);
    memset(xt, 0, sizeof(double) * NX);
    memset(Pt, 0, sizeof(double) * NX * NX);
    for (a = 0; a < NXR(i); ++a) {
        xt[STATE_SLOT(i, a)] = x[a];
        for (b = 0; b < NXR(i); ++b) Pt[STATE_SLOT(i, a) * NX + STATE_SLOT(i, b)] = P[a * NXR(i) + b];
    }
}

/* The NMPC's team controls (each robot's own speeds in turn) into the station's (robot i's at
 * i * NU, zeros after its own). */
static void spread_controls(const double *un, double *u)
{
    int i, c;
    memset(u, 0, sizeof(double) * MNU);
    for (i = 0; i < M; ++i)
        for (c = 0; c < NUR(i); ++c) u[i * NU + c] = un[UO(i) + c];
}

/* At most STARTUP_ROBOTS robots reduce their hypotheses in one sample (in team order; the others
 * wait with their hypotheses running): the team's start-up work a sample is bounded whatever M. */
static void share_startup_budget(STATION *st)
{
    int given = 0;
#define X(index, E, member) \
    { \
        const int r = E##_reducing(&st->member); \
        E##_set_startup_budget(&st->member, r && given < STARTUP_ROBOTS ? STARTUP_ITERATIONS : 0); \
        given += r; \
    }
    ROBOTS(X)
#undef X
}

/* The speeds robot i was commanded: what its estimator holds when its odometry is missing. */
static void estimator_set_hold(STATION *st, int i, const double *u)
{
    switch (i) {
#define X(index, E, member) case index: E##_set_hold(&st->member, u); break;
    ROBOTS(X)
#undef X
    default: break;
    }
}

static int estimator_set_kind(STATION *st, int i, int kind)
{
    switch (i) {
#define X(index, E, member) case index: return E##_set_kind(&st->member, kind);
    ROBOTS(X)
#undef X
    default: return MHE_VS_EKF_BAD_ARGUMENT;
    }
}

/* ---- set-up */

size_t STATION_FN(sizeof)(void)
{
    return sizeof(STATION);
}

void STATION_FN(init)(STATION *st)
{
    int i;
    if (!st) return;
    memset(&st->core, 0, sizeof(st->core));
    st->core.ready = READY_MAGIC;
#define X(index, E, member) E##_init(&st->member);
    ROBOTS(X)
#undef X
    lost_init(st);   /* mhe_vs_ekf_station_lost.inc */
    NMPC_CALL(init)(&st->nmpc);
    st->core.estimate = DEFAULT_ESTIMATE;
    st->core.control = MHE_VS_EKF_CONTROL_NMPC;
    st->core.margin_sigmas = MARGIN_SIGMAS;
    st->core.max_margin = MAX_MARGIN;
    st->core.replan_heading_jump = REPLAN_HEADING_JUMP;
    for (i = 0; i < NCS; ++i) st->core.row_distance[i] = row_distance0[i];
}

int STATION_FN(set_modes)(STATION *st, int estimate, int control)
{
    int i;
    const int status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    if (estimate != MHE_VS_EKF_ESTIMATE_MHE && estimate != MHE_VS_EKF_ESTIMATE_EKF && estimate != MHE_VS_EKF_ESTIMATE_EXTERNAL)
        return MHE_VS_EKF_BAD_ARGUMENT;
    if (control != MHE_VS_EKF_CONTROL_NMPC && control != MHE_VS_EKF_CONTROL_REFERENCE) return MHE_VS_EKF_BAD_ARGUMENT;
    for (i = 0; i < M && estimate != MHE_VS_EKF_ESTIMATE_EXTERNAL; ++i) estimator_set_kind(st, i, estimate);
    for (i = 0; i < M; ++i) {   /* the estimators start again: no robot is held still */
        st->core.still[i] = 0;
        st->core.over[i] = 0;
        NMPC_CALL(set_still)(&st->nmpc, i, 0);
    }
    st->core.estimate = estimate;
    st->core.control = control;
    st->core.planned = 0;
    return MHE_VS_EKF_OK;
}

int STATION_FN(set_noise)(STATION *st, int robot, const double *odometry_sigma, const double *measurement_sigma)
{
    const int status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    return lost_set_noise(st, robot, odometry_sigma, measurement_sigma);   /* mhe_vs_ekf_station_lost.inc */
}

/* ---- one sample */

/* Each robot's estimator: started by its first measurement, then fed every sample (robot i's
 * odometry u[i], and the observer's as robot i's estimator uses it, xi[i]; NULL when missing:
 * the estimator holds the last with its noise inflated). */
static int estimate(STATION *st, const double *y, const int *y_valid, const double *u, const double *xi,
                    const int *odometry_valid)
{
    int i, status = MHE_VS_EKF_OK;
    share_startup_budget(st);
    for (i = 0; i < M; ++i) {
        const double *yi = y && (!y_valid || y_valid[i]) ? y + i * NY : NULL;
        const int odometry = u && xi && (!odometry_valid || odometry_valid[i]);
        double times[2];
        int st_i;
        if (!estimator_started(st, i)) {
            st_i = yi ? estimator_start(st, i, yi) : MHE_VS_EKF_NOT_STARTED;
        } else {
            st_i = estimator_feedback(st, i, yi, odometry ? u + i * NU : NULL,
                                      odometry ? xi + i * NXI : NULL);
        }
        team_estimate(st, i, times);
        st->core.estimator_feedback_time[i] = times[0];
        st->core.estimator_status[i] = st_i;
        /* a robot still waiting for its first measurement has not failed */
        st->core.estimator_failures += st_i != MHE_VS_EKF_OK && (yi || st_i != MHE_VS_EKF_NOT_STARTED);
        if (status == MHE_VS_EKF_OK) status = st_i;
    }
    st->core.has_covariance = 1;
    return status;
}

static int all_started(STATION const *st)
{
    int i;
    for (i = 0; i < M; ++i) {
        if (!estimator_started(st, i)) return 0;
    }
    return 1;
}

/* A fed-back heading this far from the plan's prediction (an estimator that settled in another
 * basin) restarts the plan, in the prepare that follows (the step keeps its latency): the warm
 * start only helps near its prediction, and a plan made for a heading off by pi drives the
 * robot backwards for good. */
static int heading_jumped(STATION *st)
{
    int i;
    if (!(st->core.replan_heading_jump > 0.0)) return 0;
    NMPC_CALL(plan_state)(&st->nmpc, 0, st->core.plan);
    for (i = 0; i < M; ++i) {
        const double jump = mhe_vs_ekf_wrap_angle(st->core.x[i * NX + HEADING] - st->core.plan[i * NX + HEADING]);
        if (fabs(jump) > st->core.replan_heading_jump) return 1;
    }
    return 0;
}

/* Capped samples and their longest run: a capped QP is a fault to repair on the next samples
 * (it resumes from its working set), and a run of them is what a user must see. */
static void count_capped(STATION *st, int capped)
{
    st->core.capped_samples += capped;
    st->core.capped_run = capped ? st->core.capped_run + 1 : 0;
    if (st->core.capped_run > st->core.longest_capped_run) st->core.longest_capped_run = st->core.capped_run;
}

/* Robots held still this sample, counted; 1 when any is (the sample is degraded). */
static int count_still(STATION *st)
{
    int i, any = 0;
    for (i = 0; i < M; ++i) {
        st->core.still_samples[i] += st->core.still[i];
        any |= st->core.still[i];
    }
    st->core.degraded_samples += any;
    return any;
}

static int replan(STATION *st, double t)
{
    const int status = NMPC_CALL(initialize)(&st->nmpc, st->core.x, t);
    NMPC_CALL(preparation)(&st->nmpc);
    st->core.planned = status == MHE_VS_EKF_OK;
    return status;
}

/* The NMPC's feedback on the team's estimate at time t (its team controls in u), the plan kept
 * in step with time and restarted on a heading jump; a failed QP leaves the shifted plan (its
 * first controls). */
static int plan_controls(STATION *st, double t, double *u)
{
    double drift;
    int status;
    if (st->core.control == MHE_VS_EKF_CONTROL_REFERENCE) {
        NMPC_CALL(reference_at)(&st->nmpc, t, NULL, u);
        return MHE_VS_EKF_OK;
    }
    if (st->core.estimate != MHE_VS_EKF_ESTIMATE_EXTERNAL && !all_started(st)) {
        memset(u, 0, sizeof(double) * NMPC_MNU);   /* stand still until every robot is estimated */
        return MHE_VS_EKF_NOT_STARTED;
    }
    if (!st->core.planned) {   /* the first plan's first controls: its QP starts next sample */
        status = replan(st, t);
        if (status != MHE_VS_EKF_OK) memset(u, 0, sizeof(double) * NMPC_MNU);
        else NMPC_CALL(get)(&st->nmpc, NULL, NULL, u);
        return status;
    }
    drift = fabs(NMPC_CALL(time)(&st->nmpc) - t);
    if (drift > 0.5 * DT) {                      /* out of step (a missed sample): start again */
        replan(st, t);
    } else if (drift > 1e-9 * (fabs(t) > 1.0 ? fabs(t) : 1.0)) {
        NMPC_CALL(set_time)(&st->nmpc, t);
        NMPC_CALL(preparation)(&st->nmpc);
    } else if (heading_jumped(st)) {
        st->core.replan_pending = 1;             /* made in the prepare: off the latency */
    }
    status = NMPC_CALL(iterate)(&st->nmpc, st->core.x);   /* one QP, or iterations from the spec */
    st->core.control_failures += !MHE_VS_EKF_SUCCEEDED(status);  /* capped: safe */
    count_capped(st, status == MHE_VS_EKF_CAPPED);
    if (MHE_VS_EKF_SUCCEEDED(status) && count_still(st)) status = MHE_VS_EKF_DEGRADED;
    NMPC_CALL(get)(&st->nmpc, NULL, NULL, u);   /* the plan's first controls, within the limits */
    return status;
}

/* The commands of a sample, in the station's arrays. */
static int control(STATION *st, double t, double *u)
{
    const int status = plan_controls(st, t, st->core.un);
    spread_controls(st->core.un, u);
    return status;
}

static int finish_step(STATION *st, double t, double *u, double t0)
{
    double c0 = mhe_vs_ekf_seconds();
    int i, status = MHE_VS_EKF_OK;
    st->core.t = t;
    st->core.stepped = 1;
    st->core.control_status = control(st, t, st->core.u);
    st->core.control_time = mhe_vs_ekf_seconds() - c0;
    memcpy(u, st->core.u, sizeof(st->core.u));
    if (st->core.estimate != MHE_VS_EKF_ESTIMATE_EXTERNAL) {
        for (i = 0; i < M; ++i) estimator_set_hold(st, i, st->core.u + i * NU);
    }
    for (i = 0; i < M && status == MHE_VS_EKF_OK; ++i) status = st->core.estimator_status[i];
    if (status == MHE_VS_EKF_OK) status = st->core.control_status;
    st->core.step_time = mhe_vs_ekf_seconds() - t0;
    return status;
}

/* A sample's time: finite, within the NMPC's |t| <= MAX_TIME (a step the NMPC would refuse
 * must not move the station's clock) and after the last step's (it never goes back in time). */
static int check_time(STATION const *st, double t)
{
    if (!isfinite(t)) return MHE_VS_EKF_NOT_FINITE;
    if (!(fabs(t) <= MAX_TIME)) return MHE_VS_EKF_OUT_OF_RANGE;
    if (st->core.stepped && !(t > st->core.t)) return MHE_VS_EKF_BAD_ARGUMENT;
    return MHE_VS_EKF_OK;
}

int STATION_FN(estimate)(STATION *st, const double *y, const int *y_valid, const double *u_odometry,
                         const double *xi_odometry, const int *odometry_valid)
{
    const double t0 = mhe_vs_ekf_seconds();
    int status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    if (st->core.estimate == MHE_VS_EKF_ESTIMATE_EXTERNAL) return MHE_VS_EKF_BAD_ARGUMENT;
    lost_inputs(st, st->core.stepped ? st->core.t + DT : 0.0, y, y_valid, &u_odometry, &xi_odometry,
                &odometry_valid);   /* mhe_vs_ekf_station_lost.inc: the sample after the last step */
    status = estimate(st, y, y_valid, u_odometry, xi_odometry, odometry_valid);
    st->core.step_time = mhe_vs_ekf_seconds() - t0;
    return status;
}

int STATION_FN(step)(STATION *st, double t, const double *y, const int *y_valid, const double *u_odometry,
                     const double *xi_odometry, const int *odometry_valid, double *u)
{
    const double t0 = mhe_vs_ekf_seconds();
    int status = usable(st);
    if (status == MHE_VS_EKF_OK && !u) status = MHE_VS_EKF_NULL_ARGUMENT;
    if (status != MHE_VS_EKF_OK) return status;
    if (st->core.estimate == MHE_VS_EKF_ESTIMATE_EXTERNAL) return MHE_VS_EKF_BAD_ARGUMENT;
    status = check_time(st, t);
    if (status != MHE_VS_EKF_OK) return status;
    lost_inputs(st, t, y, y_valid, &u_odometry, &xi_odometry, &odometry_valid);   /* mhe_vs_ekf_station_lost.inc */
    estimate(st, y, y_valid, u_odometry, xi_odometry, odometry_valid);
    return finish_step(st, t, u, t0);
}

int STATION_FN(step_with_states)(STATION *st, double t, const double *x, const double *P, double *u)
{
    const double t0 = mhe_vs_ekf_seconds();
    int i, status = usable(st);
    if (status == MHE_VS_EKF_OK && (!x || !u)) status = MHE_VS_EKF_NULL_ARGUMENT;
    if (status != MHE_VS_EKF_OK) return status;
    if (st->core.estimate != MHE_VS_EKF_ESTIMATE_EXTERNAL) return MHE_VS_EKF_BAD_ARGUMENT;
    status = check_time(st, t);
    if (status != MHE_VS_EKF_OK) return status;
    memcpy(st->core.x, x, sizeof(st->core.x));
    if (P) memcpy(st->core.P, P, sizeof(st->core.P));
    st->core.has_covariance = P != NULL;
    for (i = 0; i < M; ++i) st->core.estimator_status[i] = MHE_VS_EKF_OK;
    return finish_step(st, t, u, t0);
}

/* ---- between samples */

/* The distance each collision row keeps: the spec's plus margin_sigmas standard deviations of
 * the estimated distance (along the line between the two robots, the estimates independent), up
 * to the NMPC's MAX_ROW_MARGIN (a covariance that is not finite: all of it, never none). Each
 * robot's own part of it is its need: a robot that needs more than max_margin cannot be located
 * well enough to plan with (held_still). */
static double along(const double *P, const double *d)
{
    double v = 0.0;
    int j, l;
    for (l = 0; l < NPOS; ++l) {
        double s = 0.0;
        for (j = 0; j < NPOS; ++j) s += d[j] * P[position[j] * NX + position[l]];
        v += s * d[l];
    }
    return v;
}

static double sigmas_of(STATION const *st, double var)
{
    if (!isfinite(var)) return HUGE_VAL;
    return st->core.margin_sigmas * sqrt(var > 0.0 ? var : 0.0);
}

static void row_distances(STATION *st, double *dist)
{
    int i;
    for (i = 0; i < M; ++i) st->core.need[i] = 0.0;
#if NCS > 0
    {
        int r, j;
        for (r = 0; r < NCS; ++r) {
            const int a = row_a[r], b = row_b[r];
            double d[NPOS], n = 0.0, va, vb = 0.0, margin;
            for (j = 0; j < NPOS; ++j) {
                d[j] = st->core.x[a * NX + position[j]] - (b >= 0 ? st->core.x[b * NX + position[j]] : 0.0);
                n += d[j] * d[j];
            }
            n = sqrt(n);
            for (j = 0; j < NPOS; ++j) d[j] /= n > 1e-9 ? n : 1e-9;
            va = along(st->core.P + a * NX * NX, d);
            if (b >= 0) vb = along(st->core.P + b * NX * NX, d);
            margin = sigmas_of(st, va + vb);
            dist[r] = row_distance0[r] + (margin < MAX_ROW_MARGIN ? margin : MAX_ROW_MARGIN);
            if (sigmas_of(st, va) > st->core.need[a]) st->core.need[a] = sigmas_of(st, va);
            if (b >= 0 && sigmas_of(st, vb) > st->core.need[b]) st->core.need[b] = sigmas_of(st, vb);
        }
    }
#else
    (void)dist;
#endif
}

/* A robot whose own margin has exceeded max_margin on STILL_AFTER samples in a row (or is not
 * finite) is held still (its speeds' limits 0 in the NMPC, so its plan and the others' rows see where it stays)
 * until it needs less than STILL_RELEASE of max_margin again: the data cannot locate it well
 * enough to move it. The wait lets a lossy link's single missing samples pass (10 % loss
 * held Problem E's robots still on 19 samples without it); its rows keep the whole margin
 * meanwhile. */
#define STILL_RELEASE 0.8
static void hold_uncertain(STATION *st)
{
    int i;
    for (i = 0; i < M; ++i) {
        const double need = st->core.need[i];
        int still;
        st->core.over[i] = need <= st->core.max_margin ? 0 : st->core.over[i] + 1;
        still = st->core.still[i] ? !(need < STILL_RELEASE * st->core.max_margin)
                                  : !(need < HUGE_VAL) || st->core.over[i] >= STILL_AFTER;
        if (still != st->core.still[i]) NMPC_CALL(set_still)(&st->nmpc, i, still);
        st->core.still[i] = still;
    }
}

int STATION_FN(prepare)(STATION *st)
{
    const double t0 = mhe_vs_ekf_seconds();
    int i, status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    for (i = 0; i < M; ++i) {
        double times[2];
        if (st->core.estimate != MHE_VS_EKF_ESTIMATE_EXTERNAL && estimator_started(st, i)) {
            const int st_i = estimator_preparation(st, i);
            if (status == MHE_VS_EKF_OK) status = st_i;
            if (st_i != MHE_VS_EKF_OK && st->core.estimator_status[i] == MHE_VS_EKF_OK) {
                st->core.estimator_status[i] = st_i;   /* the sample's status covers both */
                ++st->core.estimator_failures;
            }
        }
        estimator_results(st, i, NULL, NULL, times);
        st->core.estimator_preparation_time[i] = st->core.estimate != MHE_VS_EKF_ESTIMATE_EXTERNAL ? times[1] : 0.0;
    }
    st->core.nmpc_preparation_time = 0.0;
    if (st->core.control == MHE_VS_EKF_CONTROL_NMPC && st->core.planned) {
        const double p0 = mhe_vs_ekf_seconds();
        int st_n;
        if (st->core.replan_pending) {   /* a new plan from this sample's estimate */
            NMPC_CALL(initialize)(&st->nmpc, st->core.x, st->core.t);
            st->core.replan_pending = 0;
            ++st->core.replans;
        }
        NMPC_CALL(shift)(&st->nmpc);
        {   /* a robot whose plan ends facing away from its path: a turn, if it costs less */
            int restarted = 0;
            NMPC_CALL(restart_turns)(&st->nmpc, &restarted);
            st->core.turn_restarts += restarted;
        }
        if (st->core.has_covariance && st->core.margin_sigmas > 0.0 && NCS > 0) {
            row_distances(st, st->core.row_distance);
            NMPC_CALL(set_row_distances)(&st->nmpc, st->core.row_distance);
            hold_uncertain(st);
        }
        st_n = NMPC_CALL(preparation)(&st->nmpc);
        if (status == MHE_VS_EKF_OK) status = st_n;
        st->core.nmpc_preparation_time = mhe_vs_ekf_seconds() - p0;
    }
    st->core.prepare_status = status;
    st->core.prepare_time = mhe_vs_ekf_seconds() - t0;
    return status;
}

/* ---- results (a NULL station: nothing written; getters give MHE_VS_EKF_NULL_ARGUMENT, 0 or NaN) */

void STATION_FN(get_estimate)(STATION const *st, double *x, double *P)
{
    if (!st) return;
    if (x) memcpy(x, st->core.x, sizeof(st->core.x));
    if (P) memcpy(P, st->core.P, sizeof(st->core.P));
}

void STATION_FN(get_row_distances)(STATION const *st, double *d)
{
    if (!st || !d) return;
    memcpy(d, st->core.row_distance, sizeof(double) * NCS);
}

int STATION_FN(estimator_status)(STATION const *st, int robot)
{
    if (!st) return MHE_VS_EKF_NULL_ARGUMENT;
    return robot >= 0 && robot < M ? st->core.estimator_status[robot] : MHE_VS_EKF_BAD_ARGUMENT;
}

int STATION_FN(control_status)(STATION const *st) { return st ? st->core.control_status : MHE_VS_EKF_NULL_ARGUMENT; }
int STATION_FN(prepare_status)(STATION const *st) { return st ? st->core.prepare_status : MHE_VS_EKF_NULL_ARGUMENT; }
int STATION_FN(replans)(STATION const *st) { return st ? st->core.replans : 0; }
int STATION_FN(turn_restarts)(STATION const *st) { return st ? st->core.turn_restarts : 0; }
int STATION_FN(control_failures)(STATION const *st) { return st ? st->core.control_failures : 0; }
int STATION_FN(estimator_failures)(STATION const *st) { return st ? st->core.estimator_failures : 0; }
int STATION_FN(degraded_samples)(STATION const *st) { return st ? st->core.degraded_samples : 0; }
int STATION_FN(still_samples)(STATION const *st, int robot)
{
    return st && robot >= 0 && robot < M ? st->core.still_samples[robot] : 0;
}
int STATION_FN(held_still)(STATION const *st, int robot)
{
    return st && robot >= 0 && robot < M ? st->core.still[robot] : 0;
}
int STATION_FN(capped_samples)(STATION const *st) { return st ? st->core.capped_samples : 0; }
int STATION_FN(longest_capped_run)(STATION const *st) { return st ? st->core.longest_capped_run : 0; }
double STATION_FN(step_time)(STATION const *st) { return st ? st->core.step_time : NAN; }
double STATION_FN(prepare_time)(STATION const *st) { return st ? st->core.prepare_time : NAN; }
double STATION_FN(control_time)(STATION const *st) { return st ? st->core.control_time : NAN; }
double STATION_FN(nmpc_preparation_time)(STATION const *st) { return st ? st->core.nmpc_preparation_time : NAN; }

double STATION_FN(estimator_time)(STATION const *st, int robot)
{
    if (!st) return NAN;
    if (robot < 0 || robot >= M) return 0.0;
    return st->core.estimator_feedback_time[robot] + st->core.estimator_preparation_time[robot];
}

int STATION_FN(reduction_iterations)(STATION const *st, int robot)
{    if (!st) return 0;

    switch (robot) {
#define X(index, E, member) case index: return E##_reduction_iterations(&st->member);
    ROBOTS(X)
#undef X
    default: return 0;
    }
}

int STATION_FN(sample_iterations)(STATION const *st, int robot)
{
    if (!st) return 0;
    switch (robot) {
#define X(index, E, member) case index: return E##_sample_iterations(&st->member);
    ROBOTS(X)
#undef X
    default: return 0;
    }
}

int STATION_FN(data_counts)(STATION const *st, int robot, int *gated, int *held, int *reacquired)
{
    if (!st || !gated || !held || !reacquired) return MHE_VS_EKF_NULL_ARGUMENT;
    switch (robot) {
#define X(index, E, member) case index: *gated = E##_gated(&st->member); *held = E##_held(&st->member); \
                            *reacquired = E##_reacquired(&st->member); return MHE_VS_EKF_OK;
    ROBOTS(X)
#undef X
    default: return MHE_VS_EKF_BAD_ARGUMENT;
    }
}

NMPC *STATION_FN(nmpc)(STATION *st)
{
    if (!st) return NULL;
    return &st->nmpc;
}
