/* The extended Kalman filter of one robot, instantiated by the robot's generated source:
 *
 *   EKF           the workspace type;  EKF_FN(name)  the public name of a call
 *   NX NU NY NW   states, robot speeds, measurements, odometry (NW = NU + observer speeds)
 *   MIN_RANGE, MAX_RANGE   a range outside [MIN_RANGE, MAX_RANGE] is refused
 *   GATE_THRESHOLD     chi-square quantile of the innovation gate (0: no gate)
 *   HOLD_SIGMA_FACTOR  missing odometry: the last sample's held (the robot's: set_hold's), its
 *                  sigmas times this, a robot's speed's at least hold_sigma[NW]
 *   ekf_step(x, u, xi, xn, F, G)     the discrete model and its Jacobians (F: NX x NX,
 *                                    G: NX x NW with respect to [u; xi])
 *   ekf_measure(x, h, H)             the measurement and its Jacobian (NY x NX)
 *   ekf_initial_guess(y, x)          eq. 14: the pose from one measurement
 *   odometry_sigma_default[NW], measurement_sigma_default[NY], initial_sigma_default[NX],
 *   angle_row[NY]                    the spec's noise; 1 where a measurement is an angle
 *   speed_box[NW], state_box[NX]     the physical boxes of odometry and states
 *
 * Covariance form, Joseph update, wrapped angle residuals. Every call checks its arguments
 * before it changes anything and computes into locals: a refused or failed call leaves the
 * filter as it was (its last good state). */
#include <string.h>

#include "mixed_team_linalg.h"
#include "mixed_team_timer.h"

#define READY_MAGIC 0x454b4631   /* set by init: a zeroed or garbage workspace is refused */

size_t EKF_FN(sizeof)(void)
{
    return sizeof(EKF);
}

/* Variances from sigmas (checked by the caller). */
static void set_variances(EKF *e, const double *odometry_sigma, const double *measurement_sigma)
{
    int i;
    for (i = 0; i < NW; ++i) e->odometry_var[i] = odometry_sigma[i] * odometry_sigma[i];
    for (i = 0; i < NY; ++i) e->measurement_var[i] = measurement_sigma[i] * measurement_sigma[i];
}

void EKF_FN(init)(EKF *e)
{
    int i;
    if (!e) return;
    memset(e, 0, sizeof(*e));
    e->ready = READY_MAGIC;
    set_variances(e, odometry_sigma_default, measurement_sigma_default);
    for (i = 0; i < NX; ++i) {
        e->initial_var[i] = initial_sigma_default[i] * initial_sigma_default[i];
        e->P[i * NX + i] = e->initial_var[i];
    }
}

int EKF_FN(set_noise)(EKF *e, const double *odometry_sigma, const double *measurement_sigma)
{
    int status;
    double box[NY];
    if (!e || !odometry_sigma || !measurement_sigma) return MIXED_TEAM_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return MIXED_TEAM_NOT_INITIALIZED;
    mixed_team_measurement_box(NY, angle_row, MAX_RANGE, box);
    status = mixed_team_check_sigmas(NW, odometry_sigma, speed_box);
    if (status == MIXED_TEAM_OK) status = mixed_team_check_sigmas(NY, measurement_sigma, box);
    if (status == MIXED_TEAM_OK) set_variances(e, odometry_sigma, measurement_sigma);
    return status;
}

int EKF_FN(measure)(const double *x, double *y)
{
    double H[NY * NX], h[NY];
    int status;
    if (!x || !y) return MIXED_TEAM_NULL_ARGUMENT;
    status = mixed_team_check_box(NX, x, state_box);  /* beyond it h(x) may overflow */
    if (status != MIXED_TEAM_OK) return status;
    ekf_measure(x, h, H);
    if (!mixed_team_all_finite(NY, h)) return MIXED_TEAM_NOT_FINITE;
    memcpy(y, h, sizeof(h));
    return MIXED_TEAM_OK;
}

/* A predicted measurement whose range is below the sensor's floor: h's Jacobian breaks down
 * there (1/r). */
static int below_floor(const double *h)
{
    int i;
    for (i = 0; i < NY; ++i) {
        if (!angle_row[i] && !(h[i] >= MIN_RANGE)) return 1;
    }
    return 0;
}

/* A state nearer the observer than the sensor's floor. */
static int too_close(const double *x)
{
    double h[NY], H[NY * NX];
    ekf_measure(x, h, H);
    return below_floor(h);
}

/* The filter from x and P (checked by the caller); missing odometry is held at zero speeds. */
static void begin(EKF *e, const double *x, const double *P)
{
    memcpy(e->x, x, sizeof(e->x));
    memcpy(e->P, P, sizeof(e->P));
    memset(e->w_last, 0, sizeof(e->w_last));
    memset(&e->gate, 0, sizeof(e->gate));
    e->started = 1;
}

/* The pose of one (checked) measurement (eq. 14) with the initial covariance. */
static int acquire(EKF *e, const double *y)
{
    double x[NX], P[NX * NX];
    int i, status;
    ekf_initial_guess(y, x);
    status = mixed_team_check_box(NX, x, state_box);
    if (status != MIXED_TEAM_OK) return status;
    memset(P, 0, sizeof(P));
    for (i = 0; i < NX; ++i) P[i * NX + i] = e->initial_var[i];
    begin(e, x, P);
    return MIXED_TEAM_OK;
}

int EKF_FN(start)(EKF *e, const double *y)
{
    int status;
    if (!e || !y) return MIXED_TEAM_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return MIXED_TEAM_NOT_INITIALIZED;
    status = mixed_team_check_measurement(NY, y, angle_row, MIN_RANGE, MAX_RANGE);
    return status == MIXED_TEAM_OK ? acquire(e, y) : status;
}

int EKF_FN(set_state)(EKF *e, const double *x, const double *P)
{
    double L[NX * NX];
    int status;
    if (!e || !x || !P) return MIXED_TEAM_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return MIXED_TEAM_NOT_INITIALIZED;
    status = mixed_team_check_box(NX, x, state_box);
    if (status == MIXED_TEAM_OK && too_close(x)) status = MIXED_TEAM_OUT_OF_RANGE;
    if (status == MIXED_TEAM_OK) status = mixed_team_check_state_covariance(NX, P, state_box, L);
    if (status == MIXED_TEAM_OK) begin(e, x, P);
    return status;
}

/* The odometry w = [u; xi] and its variances; a NULL part is held at the last sample's values
 * with its variances inflated (*held 1). MIXED_TEAM_NOT_FINITE, MIXED_TEAM_OUT_OF_RANGE for a given part
 * outside speed_box. */
static int odometry(const EKF *e, const double *u, const double *xi, double *w, double *var,
                    int *held)
{
    int flags[NW], i;
    const int status = mixed_team_held_odometry(NU, NW, e->w_last, u, xi, speed_box, w, flags);
    *held = 0;
    for (i = 0; i < NW; ++i) {
        var[i] = flags[i] ? mixed_team_held_variance(e->odometry_var[i], HOLD_SIGMA_FACTOR, hold_sigma[i])
                          : e->odometry_var[i];
        *held |= flags[i];
    }
    return status;
}

/* A result the filter may keep: the estimate inside its box, not nearer than the sensor's floor,
 * the covariance positive definite (the Joseph form is in exact arithmetic; with a Jacobian of
 * 1e100 its rounding is not). */
static int sane(const double *x, const double *P)
{
    double L[NX * NX];
    return mixed_team_check_box(NX, x, state_box) == MIXED_TEAM_OK && !too_close(x) &&
           mixed_team_check_covariance(NX, P, L) == MIXED_TEAM_OK;
}

/* x+ = f(x, u, xi), P+ = F P F' + G W G' with W the odometry covariance (diagonal). */
static int predict(EKF *e, const double *w, const double *var)
{
    double xn[NX], F[NX * NX], G[NX * NW], FP[NX * NX], GW[NX * NW], Pn[NX * NX];
    ekf_step(e->x, w, w + NU, xn, F, G);
    mixed_team_propagate_covariance(NX, NW, F, e->P, G, var, FP, GW, Pn);
    mixed_team_cap_covariance(NX, Pn, state_box);
    if (!sane(xn, Pn)) return MIXED_TEAM_DIVERGED;
    memcpy(e->x, xn, sizeof(xn));
    memcpy(e->P, Pn, sizeof(Pn));
    return MIXED_TEAM_OK;
}

/* After a prediction that left the box: the state kept, its covariance the initial one, so
 * that the next measurement, not a confidence the filter can no longer justify, moves it. */
static void distrust(EKF *e)
{
    int i;
    memset(e->P, 0, sizeof(e->P));
    for (i = 0; i < NX; ++i) e->P[i * NX + i] = e->initial_var[i];
}

/* K = P H' S^-1 with S = H P H' + V; x += K r; Joseph form P = (I - K H) P (I - K H)' + K V K',
 * symmetric and positive semi-definite by construction. A residual outside the chi-square gate
 * on S is not used (*gated 1). MIXED_TEAM_NOT_FINITE when h(x) cannot be linearised at the estimate
 * (a robot on the observer's vertical axis), MIXED_TEAM_NOT_POSITIVE_DEFINITE, MIXED_TEAM_DIVERGED when the
 * result leaves the box: the estimate cannot use this measurement. */
static int update(EKF *e, const double *y, int *gated)
{
    double h[NY], H[NY * NX], PHt[NX * NY], S[NY * NY], K[NY * NX], r[NY];
    double IKH[NX * NX], T[NX * NX], Pn[NX * NX], xn[NX];
    int i, j, l, status;
    ekf_measure(e->x, h, H);
    if (below_floor(h)) return MIXED_TEAM_OUT_OF_RANGE;
    if (!mixed_team_all_finite(NY, h) || !mixed_team_all_finite(NY * NX, H)) return MIXED_TEAM_NOT_FINITE;
    for (i = 0; i < NY; ++i) r[i] = angle_row[i] ? mixed_team_wrap_angle(y[i] - h[i]) : y[i] - h[i];
    mixed_team_mat_mul_nt(NX, NX, NY, e->P, H, PHt);
    mixed_team_mat_mul(NY, NX, NY, H, PHt, S);
    for (i = 0; i < NY; ++i) S[i * NY + i] += e->measurement_var[i];
    status = mixed_team_cholesky(NY, S);
    if (status != MIXED_TEAM_OK) return status;
    *gated = mixed_team_gate(&e->gate, NY, S, r, GATE_THRESHOLD);
    if (*gated) return MIXED_TEAM_OK;
    for (i = 0; i < NX; ++i) {          /* K' = S^-1 H P */
        for (j = 0; j < NY; ++j) K[j * NX + i] = PHt[i * NY + j];
    }
    mixed_team_cholesky_solve(NY, NX, S, K);
    for (i = 0; i < NX; ++i) {
        xn[i] = e->x[i];
        for (j = 0; j < NY; ++j) xn[i] += K[j * NX + i] * r[j];
    }
    for (i = 0; i < NX; ++i) {          /* I - K H */
        for (j = 0; j < NX; ++j) {
            double s = 0.0;
            for (l = 0; l < NY; ++l) s += K[l * NX + i] * H[l * NX + j];
            IKH[i * NX + j] = (i == j ? 1.0 : 0.0) - s;
        }
    }
    mixed_team_mat_mul(NX, NX, NX, IKH, e->P, T);
    mixed_team_mat_mul_nt(NX, NX, NX, T, IKH, Pn);
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) {
            double s = 0.0;
            for (l = 0; l < NY; ++l) s += K[l * NX + i] * e->measurement_var[l] * K[l * NX + j];
            Pn[i * NX + j] += s;
        }
    }
    mixed_team_symmetrize(NX, Pn);
    if (!sane(xn, Pn)) return MIXED_TEAM_DIVERGED;
    memcpy(e->x, xn, sizeof(xn));
    memcpy(e->P, Pn, sizeof(Pn));
    return MIXED_TEAM_OK;
}

int EKF_FN(set_hold)(EKF *e, const double *u)
{
    int status;
    if (!e || !u) return MIXED_TEAM_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return MIXED_TEAM_NOT_INITIALIZED;
    status = mixed_team_check_box(NU, u, speed_box);
    if (status == MIXED_TEAM_OK) memcpy(e->w_last, u, sizeof(double) * NU);
    return status;
}

int EKF_FN(predict)(EKF *e, const double *u, const double *xi)
{
    double w[NW], var[NW], t0;
    int held, status;
    if (!e) return MIXED_TEAM_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return MIXED_TEAM_NOT_INITIALIZED;
    if (!e->started) return MIXED_TEAM_NOT_STARTED;
    status = odometry(e, u, xi, w, var, &held);
    if (status != MIXED_TEAM_OK) return status;
    t0 = mixed_team_seconds();
    status = predict(e, w, var);
    if (status == MIXED_TEAM_OK) {
        memcpy(e->w_last, w, sizeof(w));
        e->held += held;
    } else {
        distrust(e);
    }
    e->solve_time = mixed_team_seconds() - t0;
    return status;
}

int EKF_FN(update)(EKF *e, const double *y)
{
    double t0;
    int gated = 0, status;
    if (!e) return MIXED_TEAM_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return MIXED_TEAM_NOT_INITIALIZED;
    if (!e->started) return MIXED_TEAM_NOT_STARTED;
    if (!y) return MIXED_TEAM_OK; /* no measurement this sample */
    status = mixed_team_check_measurement(NY, y, angle_row, MIN_RANGE, MAX_RANGE);
    if (status != MIXED_TEAM_OK) return status;
    t0 = mixed_team_seconds();
    status = update(e, y, &gated);
    if (status != MIXED_TEAM_OK) {
        /* an estimate that cannot take a valid measurement (far off, on a singularity of h,
         * a covariance gone bad) is given up: the filter starts again from the measurement */
        status = acquire(e, y);
        e->reacquired += status == MIXED_TEAM_OK;
    }
    e->gated += gated;
    e->solve_time = mixed_team_seconds() - t0;
    return status;
}

void EKF_FN(get)(EKF const *e, double *x, double *P)
{
    if (!e) return;
    if (x) memcpy(x, e->x, sizeof(e->x));
    if (P) memcpy(P, e->P, sizeof(e->P));
}

double EKF_FN(solve_time)(EKF const *e)
{
    return e ? e->solve_time : 0.0;
}

int EKF_FN(gated)(EKF const *e)
{
    return e ? e->gated : 0;
}

int EKF_FN(held)(EKF const *e)
{
    return e ? e->held : 0;
}

int EKF_FN(reacquired)(EKF const *e)
{
    return e ? e->reacquired : 0;
}
