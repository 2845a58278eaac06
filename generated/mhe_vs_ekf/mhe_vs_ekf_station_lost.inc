/* The station's policy on what the network brings (included by the station's generated source
 * before mhe_vs_ekf_station.inc, with its macros): which robots are lost, what a lost robot's estimator
 * is told, and what stands in for stale data. Every robot program that links the station gets
 * it; the field's processes (Python or the C node) only say what came.
 *
 *   LOST_AFTER              samples with nothing heard from a robot before it is lost (0: never)
 *   lost_speed_sigma[M][NU] what a lost robot's estimator assumes of its speeds: zero, with this
 *                           standard deviation (half its limits: its covariance, and the margins
 *                           the others keep from it, grow to max_margin within a few samples)
 *   spec_odometry_sigma[M][NU + NXI], spec_measurement_sigma[M][NY]   the spec's noise
 *
 * Heard: a robot's valid measurement or odometry in a step, or any message of it (late ones
 * too) told by _heard. Unheard for LOST_AFTER samples, it is lost: its odometry row becomes zero
 * speeds (a robot base's cmd_vel watchdog has stopped it) and the observer's planned speeds over
 * the last sample (its noisy odometry would make the estimate of a robot nothing measures
 * wander), valid, with the lost speed noise; heard again, it is found: its own noise again.
 * Stale data: with xi_odometry NULL, the newest observer odometry told by _observer_odometry
 * (of any age) is every robot's observer row. Workspace: mhe_vs_ekf_station_workspace.inc's lost part. */
#include <math.h>
#include <string.h>

static int estimator_noise(STATION *st, int i, const double *odometry_sigma, const double *measurement_sigma)
{
    switch (i) {
#define X(index, E, member) case index: return E##_set_noise(&st->member, odometry_sigma, measurement_sigma);
    ROBOTS(X)
#undef X
    default: return MHE_VS_EKF_BAD_ARGUMENT;
    }
}

static void lost_init(STATION *st)
{
    int i;
    memset(&st->lost, 0, sizeof(st->lost));
    st->lost.lost_after = LOST_AFTER;
    for (i = 0; i < M; ++i) {
        memcpy(st->lost.odometry_sigma[i], spec_odometry_sigma[i], sizeof(st->lost.odometry_sigma[i]));
        memcpy(st->lost.measurement_sigma[i], spec_measurement_sigma[i], sizeof(st->lost.measurement_sigma[i]));
    }
}

/* _set_noise: the noise robot's estimator assumes when it is not lost (a lost one's speeds keep
 * the lost noise until it is found). */
static int lost_set_noise(STATION *st, int robot, const double *odometry_sigma, const double *measurement_sigma)
{
    double odo[NU + NXI];
    int status, c;
    if (robot < 0 || robot >= M) return MHE_VS_EKF_BAD_ARGUMENT;
    if (!odometry_sigma || !measurement_sigma) return MHE_VS_EKF_NULL_ARGUMENT;
    memcpy(odo, odometry_sigma, sizeof(double) * (size_t)(NUR(robot) + NXI));
    if (st->lost.lost[robot]) for (c = 0; c < NUR(robot); ++c) odo[c] = lost_speed_sigma[robot][c];
    status = estimator_noise(st, robot, odo, measurement_sigma);
    if (status != MHE_VS_EKF_OK) return status;
    memcpy(st->lost.odometry_sigma[robot], odometry_sigma, sizeof(double) * (size_t)(NUR(robot) + NXI));
    memcpy(st->lost.measurement_sigma[robot], measurement_sigma, sizeof(double) * (size_t)NYR(robot));
    return MHE_VS_EKF_OK;
}

static void lost_noise(STATION *st, int i, int lost)
{
    double odo[NU + NXI];
    int c;
    memcpy(odo, st->lost.odometry_sigma[i], sizeof(odo));
    if (lost) for (c = 0; c < NUR(i); ++c) odo[c] = lost_speed_sigma[i][c];
    estimator_noise(st, i, odo, st->lost.measurement_sigma[i]);   /* sigmas checked when set */
}

static void note_heard(STATION *st, int i, double t)
{
    if (!st->lost.heard[i] || t > st->lost.last_heard[i]) st->lost.last_heard[i] = t;
    st->lost.heard[i] = 1;
}

/* The observer's mean planned speeds over [t - DT, t] (Simpson's rule, as the field's sensor). */
static void planned_observer_speeds(STATION const *st, double t, double *xi)
{
    double a[NXI], b[NXI], c[NXI];
    int j;
    NMPC_CALL(observer_speeds_at)(&st->nmpc, t - DT, a);
    NMPC_CALL(observer_speeds_at)(&st->nmpc, t - 0.5 * DT, b);
    NMPC_CALL(observer_speeds_at)(&st->nmpc, t, c);
    for (j = 0; j < NXI; ++j) xi[j] = (a[j] + 4.0 * b[j] + c[j]) / 6.0;
}

/* Before a sample's estimators (at time t, already accepted): who was heard, who is lost or
 * found now, and the odometry rows the estimators get (the caller's when nothing stands in). */
static void lost_inputs(STATION *st, double t, const double *y, const int *y_valid, const double **u,
                        const double **xi, const int **valid)
{
    const double timeout = st->lost.lost_after * DT - 1e-9;
    int i, j, any = 0;
    for (i = 0; i < M; ++i) {
        const int measured = y && (!y_valid || y_valid[i]);
        const int odometry = *u && (!*valid || (*valid)[i]);
        if (measured || odometry || !st->lost.heard[i]) note_heard(st, i, t);   /* never heard: from the start */
        if (st->lost.lost_after > 0) {
            const int silent = t - st->lost.last_heard[i] >= timeout;
            if (silent != st->lost.lost[i]) {
                st->lost.lost[i] = silent;
                st->lost.episodes[i] += silent;
                st->lost.changed_at[i] = t;
                lost_noise(st, i, silent);
            }
        } else if (st->lost.lost[i]) {   /* the policy switched off: found */
            st->lost.lost[i] = 0;
            st->lost.changed_at[i] = t;
            lost_noise(st, i, 0);
        }
        any |= st->lost.lost[i];
    }
    if (!any && (*xi || !st->lost.has_observer)) return;   /* the caller's rows as they are */
    {
        double planned[NXI];
        if (any) planned_observer_speeds(st, t, planned);
        for (i = 0; i < M; ++i) {
            const double *row = *xi ? *xi + i * NXI : st->lost.has_observer ? st->lost.observer : NULL;
            int *ok = &st->lost.valid[i];
            memset(st->lost.u + i * NU, 0, sizeof(double) * NU);
            if (st->lost.lost[i]) {
                memcpy(st->lost.xi + i * NXI, planned, sizeof(planned));
                *ok = 1;
                continue;
            }
            *ok = *u && row && (!*valid || (*valid)[i]);
            if (*u) for (j = 0; j < NU; ++j) st->lost.u[i * NU + j] = (*u)[i * NU + j];
            if (row) memcpy(st->lost.xi + i * NXI, row, sizeof(double) * NXI);
            else memset(st->lost.xi + i * NXI, 0, sizeof(double) * NXI);
        }
        *u = st->lost.u;
        *xi = st->lost.xi;
        *valid = st->lost.valid;
    }
}

/* ---- the public calls */

int STATION_FN(heard)(STATION *st, int robot, double t)
{
    const int status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    if (robot < 0 || robot >= M) return MHE_VS_EKF_BAD_ARGUMENT;
    if (!isfinite(t)) return MHE_VS_EKF_NOT_FINITE;
    note_heard(st, robot, t);
    return MHE_VS_EKF_OK;
}

int STATION_FN(observer_odometry)(STATION *st, double t, const double *xi)
{
    int j, status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    if (!xi) return MHE_VS_EKF_NULL_ARGUMENT;
    if (!isfinite(t)) return MHE_VS_EKF_NOT_FINITE;
    for (j = 0; j < NXI; ++j)
        if (!isfinite(xi[j])) return MHE_VS_EKF_NOT_FINITE;
    if (st->lost.has_observer && !(t > st->lost.observer_t)) return MHE_VS_EKF_OK;   /* not newer: kept */
    memcpy(st->lost.observer, xi, sizeof(st->lost.observer));
    st->lost.observer_t = t;
    st->lost.has_observer = 1;
    return MHE_VS_EKF_OK;
}

int STATION_FN(set_lost_after)(STATION *st, int samples)
{
    const int status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    if (samples < 0) return MHE_VS_EKF_BAD_ARGUMENT;
    st->lost.lost_after = samples;
    return MHE_VS_EKF_OK;
}

int STATION_FN(lost)(STATION const *st, int robot, int *lost, double *last_heard, double *changed_at,
                     int *episodes)
{
    const int status = usable(st);
    if (status != MHE_VS_EKF_OK) return status;
    if (robot < 0 || robot >= M) return MHE_VS_EKF_BAD_ARGUMENT;
    if (lost) *lost = st->lost.lost[robot];
    if (last_heard) *last_heard = st->lost.heard[robot] ? st->lost.last_heard[robot] : NAN;
    if (changed_at) *changed_at = st->lost.changed_at[robot];
    if (episodes) *episodes = st->lost.episodes[robot];
    return MHE_VS_EKF_OK;
}
