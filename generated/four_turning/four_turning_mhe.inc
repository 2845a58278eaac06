/* The moving horizon estimator of one robot (paper eq. 5-6), instantiated by the robot's
 * generated source:
 *
 *   MHE            the workspace type;  MHE_FN(name)  the public name of a call
 *   NX NU NY NW NE NS   states, robot speeds, measurements, speeds (robot's + observer's),
 *                       intervals and samples (NE + 1) of a full window
 *   HEADING        index of the heading in the state
 *   WEIGHT_POWER   2: W, V are inverse variances, 1: inverse sigmas, 0: explicit (set_noise off)
 *   DEFAULT_ITERATIONS  GN iterations per sample;  TOLERANCE  step size that counts as converged
 *   STATE_BOUNDS   1 when some state is bounded (x_lower, x_upper, x_bounded given)
 *   mhe_dynamics(x, v, xn, F, G)  the discrete model at v = [u; xi] and its Jacobians
 *   mhe_measure(x, h, H)          the measurement and its Jacobian
 *   mhe_initial_guess(y, x)       eq. 14: the pose from one measurement
 *   odometry_weight_default[NW], measurement_weight_default[NY], initial_sigma_default[NX],
 *   w_lower[NW], w_upper[NW], bounded[NW], angle_row[NY]   the spec's numbers
 *   MIN_RANGE, MAX_RANGE, speed_box[NW], state_box[NX]   the boxes inputs and the window are checked against
 *   GATE_THRESHOLD  chi-square quantile of the innovation gate (0: no gate)
 *   ROBUST, HUBER   1: Huber loss on the measurements beyond HUBER sigmas (IRLS weights rw)
 *   HOLD_SIGMA_FACTOR  missing odometry: the last sample's held (the robot's: set_hold's), its
 *                  sigmas times this, a robot's speed's at least hold_sigma[NW]
 *   MAX_ITERATIONS  the most Gauss-Newton iterations one call may be asked for
 *   ARRIVAL_SMOOTHING, ARRIVAL_THRESHOLD  1 and a chi-square quantile: the next arrival
 *                  prior's mean is the window's smoothed state where the filter's step lands
 *                  farther from it (0: never)
 *
 * Window at sample q: samples q-NE..q. Decision variables: the states of the window and, per
 * interval, the robot's and the observer's speeds (measured by odometry). Cost:
 *   ||x_{q-NE} - xbar||^2_A + sum_k ||y_k - h(x_k)||^2_V + sum_k ||w_k - odometry_k||^2_W.
 *
 * The Gauss-Newton system of the window is the smoothing problem of a linear-Gaussian system in
 * the step (dx, dw): prior dx_0 ~ N(xbar - x_0, A^-1), dynamics dx_{k+1} = F_k dx_k + G_k dw_k + d_k,
 * odometry dw_k ~ N(odometry_k - w_k, W^-1), measurements r_k = H_k dx_k + N(0, V^-1). Its minimiser
 * is the Rauch-Tung-Striebel smoother: a Kalman filter forward, a backward pass of gains; O(NE) with
 * NX x NX, NX x NW and NY x NY blocks. The filter's covariance at the newest stage is the inverse
 * of the GN Hessian's block there (the covariance of x_q), and the minimum of the GN model is the
 * sum of the innovation terms. Speed bounds: a primal active set on top of the O(NE) solve (a
 * violated speed is held at its bound with zero variance, a held one whose multiplier has the
 * wrong sign is freed, and the O(NE) solve is repeated; at most MAX_BOUND_PASSES passes).
 * State bounds: the same active set; a held state is a pseudo-measurement dx_k[j] = bound -
 * x_k[j] of variance HOLD_VARIANCE (relative) in the forward pass, freed when its multiplier
 * (from the GN model's stationarity in dx_k) has the wrong sign.
 *
 * Robustness: every call checks its arguments before it changes anything. The newest measurement
 * is screened at feedback on its innovation against the filter's prediction (S = H Pp H' + V, the
 * forward pass's): outside the chi-square gate it is treated as missing (its cost counts as
 * GATE_THRESHOLD, so windows that gated different samples still compare); with the Huber loss a
 * row beyond HUBER standardised innovations gets weight HUBER / |z|, and the older samples are
 * reweighted from their residuals at the iterate at each linearisation (IRLS). A step that fails
 * or leaves the state box restores the last good iterate (x_good ...).
 *
 * This file is the real-time path (start, preparation, feedback); four_turning_mhe_converged.inc, included
 * after it, iterates to convergence (start() and iterate() use it). */
#include <string.h>

#include "four_turning_linalg.h"
#include "four_turning_timer.h"

#define READY_MAGIC 0x4d484531   /* set by init: a zeroed or garbage workspace is refused */

#define START_ITERATIONS 20
#define MAX_BOUND_PASSES 6
#define LINE_SEARCH_STEPS 12
#define BOUND_SLACK 1e-9
#define HOLD_VARIANCE 1e-12
#define MAX_HEADING_STEP FOUR_TURNING_PI   /* rad: the most one real-time iteration turns a heading */

static int iterate(MHE *e, int max_iter, double tol);

size_t MHE_FN(sizeof)(void)
{
    return sizeof(MHE);
}

void MHE_FN(init)(MHE *e)
{
    int i;
    if (!e) return;
    memset(e, 0, sizeof(*e));
    e->ready = READY_MAGIC;
    memcpy(e->odometry_weight, odometry_weight_default, sizeof(e->odometry_weight));
    memcpy(e->measurement_weight, measurement_weight_default, sizeof(e->measurement_weight));
    for (i = 0; i < NX; ++i) e->initial_var[i] = initial_sigma_default[i] * initial_sigma_default[i];
    e->iterations = DEFAULT_ITERATIONS;
}

/* Both vectors given (FOUR_TURNING_NULL_ARGUMENT), sigmas (weights: inverse variances) of the odometry
 * within speed_box and of the measurement within its rows' box (four_turning_check_sigmas). */
static int check_pair(const MHE *e, const double *odometry, const double *measurement,
                      int weights)
{
    double box[NY];
    int status;
    if (!e || !odometry || !measurement) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    four_turning_measurement_box(NY, angle_row, MAX_RANGE, box);
    status = weights ? four_turning_check_weights(NW, odometry, speed_box)
                     : four_turning_check_sigmas(NW, odometry, speed_box);
    if (status != FOUR_TURNING_OK) return status;
    return weights ? four_turning_check_weights(NY, measurement, box) : four_turning_check_sigmas(NY, measurement, box);
}

int MHE_FN(set_noise)(MHE *e, const double *odometry_sigma, const double *measurement_sigma)
{
    const int status = check_pair(e, odometry_sigma, measurement_sigma, 0);
#if WEIGHT_POWER != 0
    int i;
    if (status != FOUR_TURNING_OK) return status;
    for (i = 0; i < NW; ++i) {
        e->odometry_weight[i] = WEIGHT_POWER == 2 ? 1.0 / (odometry_sigma[i] * odometry_sigma[i])
                                                  : 1.0 / odometry_sigma[i];
    }
    for (i = 0; i < NY; ++i) {
        e->measurement_weight[i] = WEIGHT_POWER == 2
            ? 1.0 / (measurement_sigma[i] * measurement_sigma[i]) : 1.0 / measurement_sigma[i];
    }
    e->linearised = 0;
#endif
    return status;
}

int MHE_FN(set_weights)(MHE *e, const double *odometry_weight, const double *measurement_weight)
{
    const int status = check_pair(e, odometry_weight, measurement_weight, 1);
    if (status != FOUR_TURNING_OK) return status;
    memcpy(e->odometry_weight, odometry_weight, sizeof(e->odometry_weight));
    memcpy(e->measurement_weight, measurement_weight, sizeof(e->measurement_weight));
    e->linearised = 0;
    return FOUR_TURNING_OK;
}

int MHE_FN(set_iterations)(MHE *e, int iterations)
{
    if (!e) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    if (iterations < 1 || iterations > MAX_ITERATIONS) return FOUR_TURNING_BAD_ARGUMENT;
    e->iterations = iterations;
    return FOUR_TURNING_OK;
}

/* W of speed i over interval k: held (missing) odometry weighs HOLD_SIGMA_FACTOR^2 less, and
 * with inverse-variance weights no more than its sigma floor allows (four_turning_held_variance). */
static double odo_weight(const MHE *e, int k, int i)
{
    const double w = e->odometry_weight[i];
    if (!e->oheld[k][i]) return w;
#if WEIGHT_POWER == 2
    return 1.0 / four_turning_held_variance(1.0 / w, HOLD_SIGMA_FACTOR, hold_sigma[i]);
#else
    return w / (HOLD_SIGMA_FACTOR * HOLD_SIGMA_FACTOR);
#endif
}

/* V of row i at sample k, times its Huber IRLS weight under the robust loss. */
static double meas_weight(const MHE *e, int k, int i)
{
#if ROBUST
    return e->measurement_weight[i] * e->rw[k][i];
#else
    (void)k;
    return e->measurement_weight[i];
#endif
}

/* y_k - h(x_k), angles wrapped */
static void residual(const MHE *e, int k, double *r)
{
    int i;
    for (i = 0; i < NY; ++i) {
        const double v = e->y[k][i] - e->h[k][i];
        r[i] = angle_row[i] ? four_turning_wrap_angle(v) : v;
    }
}

/* F, G, d of interval k and h, H of sample k+1 at the current iterate. */
static void linearise_interval(MHE *e, int k)
{
    double fx[NX];
    int i;
    mhe_dynamics(e->x[k], e->w[k], fx, e->F[k], e->G[k]);
    for (i = 0; i < NX; ++i) e->d[k][i] = fx[i] - e->x[k + 1][i];
}

static void linearise(MHE *e)
{
    int k;
    for (k = 0; k + 1 < e->n; ++k) linearise_interval(e, k);
    for (k = 0; k < e->n; ++k) mhe_measure(e->x[k], e->h[k], e->H[k]);
}

/* Variance and prior mean of the speed step of interval k (fixed speeds: at their bound). */
static void speed_prior(MHE *e, int k)
{
    int i;
    for (i = 0; i < NW; ++i) {
        if (e->fixed[k][i]) {
            e->qd[k][i] = 0.0;
            e->m[k][i] = (e->fixed[k][i] > 0 ? w_upper[i] : w_lower[i]) - e->w[k][i];
        } else {
            e->qd[k][i] = 1.0 / odo_weight(e, k, i);
            e->m[k][i] = e->odo[k][i] - e->w[k][i];
        }
    }
}

#if STATE_BOUNDS
/* The step that puts state j of sample k at its bound (a held state). */
static double held_step(const MHE *e, int k, int j)
{
    return (e->xfixed[k][j] > 0 ? x_upper[j] : x_lower[j]) - e->x[k][j];
}

/* A held state as a scalar pseudo-measurement dx[j] = target of variance HOLD_VARIANCE P[j][j]:
 * Kalman update of the covariance P and (unless NULL) the mean xm; the gain to g (unless NULL). */
static void hold_update(double *P, double *xm, int j, double target, double *g)
{
    double gain[NX], row[NX];
    const double s = P[j * NX + j] * (1.0 + HOLD_VARIANCE);
    int i, l;
    if (!(s > 0.0)) { /* already exact: nothing to learn */
        if (g) memset(g, 0, sizeof(gain));
        return;
    }
    for (i = 0; i < NX; ++i) {
        row[i] = P[j * NX + i];
        gain[i] = P[i * NX + j] / s;
    }
    for (i = 0; i < NX; ++i) {
        for (l = 0; l < NX; ++l) P[i * NX + l] -= gain[i] * row[l];
    }
    if (xm) {
        const double v = target - xm[j];
        for (i = 0; i < NX; ++i) xm[i] += gain[i] * v;
    }
    if (g) memcpy(g, gain, sizeof(gain));
}

#endif
/* The covariance of a measurement update: Pf = P - P H' S^-1 H P with S = H P H' + V^-1 (its
 * Cholesky factor left in S), PHt = P H', T = S^-1 H P = K'. */
static int measurement_update(const MHE *e, int k, const double *P, const double *H, double *PHt,
                              double *S, double *T, double *Pf)
{
    int i, j;
    four_turning_mat_mul_nt(NX, NX, NY, P, H, PHt);
    four_turning_mat_mul(NY, NX, NY, H, PHt, S);
    for (i = 0; i < NY; ++i) S[i * NY + i] += 1.0 / meas_weight(e, k, i);
    if (four_turning_cholesky(NY, S) != FOUR_TURNING_OK) return FOUR_TURNING_NOT_POSITIVE_DEFINITE;
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NY; ++j) T[j * NX + i] = PHt[i * NY + j];
    }
    four_turning_cholesky_solve(NY, NX, S, T);
    four_turning_mat_mul(NX, NY, NX, PHt, T, Pf);
    for (i = 0; i < NX * NX; ++i) Pf[i] = P[i] - Pf[i];
    four_turning_symmetrize(NX, Pf);
    return FOUR_TURNING_OK;
}

/* The update of sample k's covariance; without a measurement Pf = Pp and K = 0. */
static int covariance_update(MHE *e, int k, double *PHt, double *S, double *T)
{
    if (!e->yvalid[k]) {
        memcpy(e->Pf, e->Pp, sizeof(e->Pf));
        memset(T, 0, sizeof(double) * NY * NX);
        memset(PHt, 0, sizeof(double) * NX * NY);
        return FOUR_TURNING_OK;
    }
    return measurement_update(e, k, e->Pp, e->H[k], PHt, S, T, e->Pf);
}

/* Kalman filter of the GN step over samples 0..n-1: covariances and gains everywhere, means up to
 * sample n-2 (the newest sample's measurement and the last interval's odometry may be unknown:
 * finish() completes them). A sample without a measurement (yvalid 0) has no update. */
static int forward(MHE *e)
{
    const int n = e->n;
    double PHt[NX * NY], T[NY * NX], S[NY * NY], r[NY], nu[NY], FP[NX * NX], GQ[NX * NW];
    double *Lp;
    int k, i, j;
    e->model_cost_head = 0.0;
    for (i = 0; i < NX; ++i) e->xp[0][i] = e->xbar[i] - e->x[0][i];
    memcpy(e->Pp, e->P0, sizeof(e->P0));
    for (k = 0; k < n; ++k) {
        const double *H = e->H[k];
        double *Pf = e->Pf;
        if (covariance_update(e, k, PHt, S, T) != FOUR_TURNING_OK) return FOUR_TURNING_NOT_POSITIVE_DEFINITE;
        if (k == n - 1) {
#if STATE_BOUNDS
            /* held states of the newest sample: covariance and gains now, means in finish() */
            for (j = 0; j < NX; ++j) {
                if (e->xfixed[k][j]) hold_update(Pf, NULL, j, 0.0, e->Kb[j]);
            }
            four_turning_symmetrize(NX, Pf);
#endif
            for (i = 0; i < NX; ++i) {
                for (j = 0; j < NY; ++j) e->K[i * NY + j] = T[j * NX + i];
            }
            memcpy(e->S, S, sizeof(S));
            break;
        }
        if (e->yvalid[k]) {
            residual(e, k, r);
            for (i = 0; i < NY; ++i) {
                double s = r[i];
                for (j = 0; j < NX; ++j) s -= H[i * NX + j] * e->xp[k][j];
                nu[i] = s;
                r[i] = s;
            }
            four_turning_cholesky_solve(NY, 1, S, r); /* r = S^-1 nu */
            for (i = 0; i < NY; ++i) e->model_cost_head += nu[i] * r[i];
            for (i = 0; i < NX; ++i) {
                double s = e->xp[k][i];
                for (j = 0; j < NY; ++j) s += PHt[i * NY + j] * r[j];
                e->xf[k][i] = s;
            }
        } else {
            memcpy(e->xf[k], e->xp[k], sizeof(e->xf[k]));
        }
#if STATE_BOUNDS
        for (j = 0; j < NX; ++j) {
            if (e->xfixed[k][j]) hold_update(Pf, e->xf[k], j, held_step(e, k, j), NULL);
        }
        four_turning_symmetrize(NX, Pf);
#endif
        /* prediction: Pp' = F Pf F' + G Q G' */
        Lp = e->Lp[k];
        {
            const double *F = e->F[k], *G = e->G[k];
            double *Pn = e->Pp;   /* sample k's is used: sample k + 1's */
            four_turning_propagate_covariance(NX, NW, F, Pf, G, e->qd[k], FP, GQ, Pn);
            memcpy(Lp, Pn, sizeof(e->Lp[k]));
            if (four_turning_cholesky(NX, Lp) != FOUR_TURNING_OK) return FOUR_TURNING_NOT_POSITIVE_DEFINITE;
            /* RTS gains, stored transposed: C' = Pp'^-1 F Pf, L' = Pp'^-1 G Q */
            memcpy(e->C[k], FP, sizeof(FP));
            four_turning_cholesky_solve(NX, NX, Lp, e->C[k]);
            memcpy(e->L[k], GQ, sizeof(GQ));
            four_turning_cholesky_solve(NX, NW, Lp, e->L[k]);
            if (k + 2 < n) {
                for (i = 0; i < NX; ++i) {
                    double s = e->d[k][i];
                    for (j = 0; j < NX; ++j) s += F[i * NX + j] * e->xf[k][j];
                    for (j = 0; j < NW; ++j) s += G[i * NW + j] * e->m[k][j];
                    e->xp[k + 1][i] = s;
                }
            }
        }
    }
    return FOUR_TURNING_OK;
}

/* The newest sample's mean update and the backward pass: the GN step (dx, dw). */
/* The filter's prediction xp of the newest sample (its mean: the odometry is in by now). */
static void predict_newest(MHE *e)
{
    const int k = e->n - 2;
    int i, j;
    if (k < 0) return;
    for (i = 0; i < NX; ++i) {
        double s = e->d[k][i];
        for (j = 0; j < NX; ++j) s += e->F[k][i * NX + j] * e->xf[k][j];
        for (j = 0; j < NW; ++j) s += e->G[k][i * NW + j] * e->m[k][j];
        e->xp[k + 1][i] = s;
    }
}

/* The newest sample's innovation nu = r - H xp of the GN step (after predict_newest). */
static void innovation(const MHE *e, double *nu)
{
    const int k = e->n - 1;
    int i, j;
    residual(e, k, nu);
    for (i = 0; i < NY; ++i) {
        for (j = 0; j < NX; ++j) nu[i] -= e->H[k][i * NX + j] * e->xp[k][j];
    }
}

static int finish(MHE *e)
{
    const int n = e->n;
    double nu[NY], z[NY], ev[NX];
    int k, i, j;
    predict_newest(e);
    e->model_cost = e->model_cost_head;
    if (e->yvalid[n - 1]) {
        innovation(e, nu);
        memcpy(z, nu, sizeof(z));
        four_turning_cholesky_solve(NY, 1, e->S, z);
        for (i = 0; i < NY; ++i) e->model_cost += nu[i] * z[i];
    } else {
        memset(nu, 0, sizeof(nu));  /* K = 0: no innovation */
    }
    for (i = 0; i < NX; ++i) {
        double s = e->xp[n - 1][i];
        for (j = 0; j < NY; ++j) s += e->K[i * NY + j] * nu[j];
        e->xf[n - 1][i] = s;
        e->dx[n - 1][i] = s;
    }
#if STATE_BOUNDS
    for (j = 0; j < NX; ++j) {
        if (e->xfixed[n - 1][j]) {
            const double v = held_step(e, n - 1, j) - e->xf[n - 1][j];
            for (i = 0; i < NX; ++i) e->xf[n - 1][i] += e->Kb[j][i] * v;
        }
    }
    memcpy(e->dx[n - 1], e->xf[n - 1], sizeof(e->dx[n - 1]));
#endif
    for (k = n - 2; k >= 0; --k) {
        const double *CT = e->C[k], *LT = e->L[k];
        for (i = 0; i < NX; ++i) ev[i] = e->dx[k + 1][i] - e->xp[k + 1][i];
        for (i = 0; i < NX; ++i) {
            double s = e->xf[k][i];
            for (j = 0; j < NX; ++j) s += CT[j * NX + i] * ev[j];
            e->dx[k][i] = s;
        }
        for (i = 0; i < NW; ++i) {
            double s = e->m[k][i];
            for (j = 0; j < NX; ++j) s += LT[j * NW + i] * ev[j];
            e->dw[k][i] = s;
        }
    }
    if (!four_turning_all_finite(NX * n, e->dx[0]) || !four_turning_all_finite(NW * (n - 1), e->dw[0])) return FOUR_TURNING_NOT_FINITE;
    return FOUR_TURNING_OK;
}

/* Clamp and fix: hold every speed the step takes past its bound at that bound; 1 if any new. */
static int fix_violations(MHE *e)
{
    int k, i, any = 0;
    for (k = 0; k + 1 < e->n; ++k) {
        int here = 0;
        for (i = 0; i < NW; ++i) {
            double v;
            if (!bounded[i] || e->fixed[k][i]) continue;
            v = e->w[k][i] + e->dw[k][i];
            if (v > w_upper[i] + BOUND_SLACK) {
                e->fixed[k][i] = 1;
                here = 1;
            } else if (v < w_lower[i] - BOUND_SLACK) {
                e->fixed[k][i] = -1;
                here = 1;
            }
        }
        if (here) {
            speed_prior(e, k);
            any = 1;
        }
    }
    return any;
}

/* Frees every held speed whose bound multiplier has the wrong sign (the step would move it
 * inside); the multiplier comes from the costate lambda_{k+1} = Pp_{k+1}^-1 (dx_{k+1} - xp_{k+1})
 * of the dynamics: mu = +-(G_k' lambda - W (dw - (odometry - w))). 1 if any was freed. */
static int release_wrong_sign(MHE *e)
{
    int k, i, j, any = 0;
    for (k = 0; k + 1 < e->n; ++k) {
        double lam[NX];
        int held = 0, here = 0;
        for (i = 0; i < NW; ++i) held |= e->fixed[k][i];
        if (!held) continue;
        for (j = 0; j < NX; ++j) lam[j] = e->dx[k + 1][j] - e->xp[k + 1][j];
        four_turning_cholesky_solve(NX, 1, e->Lp[k], lam);
        for (i = 0; i < NW; ++i) {
            double g = 0.0, mu;
            if (!e->fixed[k][i]) continue;
            for (j = 0; j < NX; ++j) g += e->G[k][j * NW + i] * lam[j];
            mu = g - odo_weight(e, k, i) * (e->dw[k][i] - (e->odo[k][i] - e->w[k][i]));
            if (e->fixed[k][i] < 0) mu = -mu;
            if (mu < -1e-9 * (1.0 + fabs(g))) {
                e->fixed[k][i] = 0;
                here = 1;
            }
        }
        if (here) {
            speed_prior(e, k);
            any = 1;
        }
    }
    return any;
}

#if STATE_BOUNDS
/* Clamp and fix the states: hold every state the step takes past its bound; 1 if any new. */
static int fix_states(MHE *e)
{
    int k, j, any = 0;
    for (k = 0; k < e->n; ++k) {
        for (j = 0; j < NX; ++j) {
            double v;
            if (!x_bounded[j] || e->xfixed[k][j]) continue;
            v = e->x[k][j] + e->dx[k][j];
            if (v > x_upper[j] + BOUND_SLACK) {
                e->xfixed[k][j] = 1;
                any = 1;
            } else if (v < x_lower[j] - BOUND_SLACK) {
                e->xfixed[k][j] = -1;
                any = 1;
            }
        }
    }
    return any;
}

/* Frees every held state whose bound multiplier has the wrong sign. Stationarity of the GN model
 * in dx_k: g + nu e_j = 0 with g = lambda_k - F_k' lambda_{k+1} - H_k' V (r_k - H_k dx_k), the
 * costates lambda_k = Pp_k^-1 (dx_k - xp_k) (sample 0: the prior's gradient P0^-1 (dx_0 - xp_0);
 * none after the newest sample); nu = -g_j at an upper bound, g_j at a lower. 1 if any freed. */
static int release_states(MHE *e)
{
    int k, i, j, any = 0;
    for (k = 0; k < e->n; ++k) {
        double g[NX], size[NX], lam[NX], r[NY], L0[NX * NX];
        int held = 0;
        for (j = 0; j < NX; ++j) held |= e->xfixed[k][j];
        if (!held) continue;
        for (j = 0; j < NX; ++j) g[j] = e->dx[k][j] - e->xp[k][j];
        if (k == 0) {
            memcpy(L0, e->P0, sizeof(L0));
            if (four_turning_cholesky(NX, L0) != FOUR_TURNING_OK) continue;
            four_turning_cholesky_solve(NX, 1, L0, g);
        } else {
            four_turning_cholesky_solve(NX, 1, e->Lp[k - 1], g);
        }
        for (j = 0; j < NX; ++j) size[j] = fabs(g[j]);
        if (k + 1 < e->n) {
            for (j = 0; j < NX; ++j) lam[j] = e->dx[k + 1][j] - e->xp[k + 1][j];
            four_turning_cholesky_solve(NX, 1, e->Lp[k], lam);
            for (j = 0; j < NX; ++j) {
                double s = 0.0;
                for (i = 0; i < NX; ++i) s += e->F[k][i * NX + j] * lam[i];
                g[j] -= s;
                size[j] += fabs(s);
            }
        }
        residual(e, k, r);
        for (i = 0; i < NY; ++i) {
            double s = r[i];
            for (j = 0; j < NX; ++j) s -= e->H[k][i * NX + j] * e->dx[k][j];
            r[i] = e->yvalid[k] ? meas_weight(e, k, i) * s : 0.0;
        }
        for (j = 0; j < NX; ++j) {
            double s = 0.0, mu;
            for (i = 0; i < NY; ++i) s += e->H[k][i * NX + j] * r[i];
            g[j] -= s;
            size[j] += fabs(s);
            if (!e->xfixed[k][j]) continue;
            mu = e->xfixed[k][j] > 0 ? -g[j] : g[j];
            if (mu < -1e-9 * (1.0 + size[j])) {
                e->xfixed[k][j] = 0;
                any = 1;
            }
        }
    }
    return any;
}

#endif
/* The GN step of a linearised window whose forward pass is done (all data present): finish,
 * then active-set passes on the speed bounds (free the held speeds whose multiplier has the
 * wrong sign, hold the violated ones). */
static int direction(MHE *e)
{
    int status = finish(e), pass;
    for (pass = 0; status == FOUR_TURNING_OK && pass < MAX_BOUND_PASSES; ++pass) {
        const int freed = release_wrong_sign(e);
#if STATE_BOUNDS
        const int freed_states = release_states(e);
        const int fixed_states = fix_states(e);
        if (!fix_violations(e) && !freed && !freed_states && !fixed_states) break;
#else
        if (!fix_violations(e) && !freed) break;
#endif
        status = forward(e);
        if (status == FOUR_TURNING_OK) status = finish(e);
    }
    return status;
}

/* iterate += alpha * step; land: held speeds and states exactly at their bounds, free states
 * past theirs put on them (a step that ends the sample's iterations); the result x_q, P_q. */
static void apply(MHE *e, double alpha, int land)
{
    int k, i;
    double norm = 0.0;
    e->active_bounds = 0;
    for (k = 0; k < e->n; ++k) {
        for (i = 0; i < NX; ++i) {
#if STATE_BOUNDS
            double d = e->dx[k][i];
            if (e->xfixed[k][i]) {
                ++e->active_bounds;
                if (land) { /* a held state lands exactly on its bound */
                    d = held_step(e, k, i);
                    e->x[k][i] = e->xfixed[k][i] > 0 ? x_upper[i] : x_lower[i];
                } else {
                    e->x[k][i] += alpha * d;
                }
            } else {
                e->x[k][i] += alpha * d;
                if (land && x_bounded[i]) {
                    /* still past its bound when the passes ran out: on the bound, held from
                     * here on (the iterated mode's next step starts from that active set) */
                    const double b = e->x[k][i] > x_upper[i] + BOUND_SLACK ? x_upper[i]
                                   : e->x[k][i] < x_lower[i] - BOUND_SLACK ? x_lower[i] : e->x[k][i];
                    if (b != e->x[k][i]) {
                        d += b - e->x[k][i];
                        e->xfixed[k][i] = b == x_upper[i] ? 1 : -1;
                        e->x[k][i] = b;
                        ++e->active_bounds;
                    }
                }
            }
            if (fabs(d) > norm) norm = fabs(d);
#else
            e->x[k][i] += alpha * e->dx[k][i];
            if (fabs(e->dx[k][i]) > norm) norm = fabs(e->dx[k][i]);
#endif
        }
    }
    for (k = 0; k + 1 < e->n; ++k) {
        for (i = 0; i < NW; ++i) {
            e->w[k][i] += alpha * e->dw[k][i];
            if (e->fixed[k][i]) {
                if (land) e->w[k][i] = e->fixed[k][i] > 0 ? w_upper[i] : w_lower[i];
                ++e->active_bounds;
            }
            if (fabs(e->dw[k][i]) > norm) norm = fabs(e->dw[k][i]);
        }
    }
    e->step_norm = alpha * norm;
    memcpy(e->xq, e->x[e->n - 1], sizeof(e->xq));
    memcpy(e->Pq, e->Pf, sizeof(e->Pq));
}

/* The GN step of the real-time iteration, its heading part shortened to turn no heading by
 * more than MAX_HEADING_STEP. The heading enters the model only through v cos(phi), v sin(phi):
 * on a robot that barely moves the linearisation says nothing about it and the full step can
 * turn it by tens of radians, sample after sample (the positions' part is the GN one: shortening
 * it too slowed the recovery from outliers). */
static int step(MHE *e)
{
    const int status = direction(e);
    double turn = 0.0;
    int k;
    if (status != FOUR_TURNING_OK) return status;
    for (k = 0; k < e->n; ++k) {
        if (fabs(e->dx[k][HEADING]) > turn) turn = fabs(e->dx[k][HEADING]);
    }
    if (turn > MAX_HEADING_STEP) {
        for (k = 0; k < e->n; ++k) e->dx[k][HEADING] *= MAX_HEADING_STEP / turn;
    }
    apply(e, 1.0, 1);
    return status;
}


/* Linearise at the current iterate, forward pass; the active set of the speed bounds starts
 * empty (a new sample) or from the last step's (the iterations of one sample). */
static int relinearise(MHE *e, int keep_active)
{
    int k;
    linearise(e);
    if (!keep_active) memset(e->fixed, 0, sizeof(e->fixed));
#if STATE_BOUNDS
    if (!keep_active) memset(e->xfixed, 0, sizeof(e->xfixed));
#endif
    for (k = 0; k + 1 < e->n; ++k) speed_prior(e, k);
    return forward(e);
}

#if ROBUST
/* Huber IRLS weights of samples 0..n-1 from their residuals at the iterate (z in sigmas of V). */
static void robust_weights(MHE *e, int n)
{
    double r[NY];
    int k, i;
    for (k = 0; k < n; ++k) {
        residual(e, k, r);
        for (i = 0; i < NY; ++i) {
            e->rw[k][i] = four_turning_huber_weight(r[i] * sqrt(e->measurement_weight[i]), HUBER);
        }
    }
}
#else
static void robust_weights(MHE *e, int n)
{
    (void)e;
    (void)n;
}
#endif

/* The window's iterate and the result may be kept: finite, inside the boxes, a finite cost. */
static int sane(const MHE *e)
{
    int k;
    for (k = 0; k < e->n; ++k) {
        if (four_turning_check_box(NX, e->x[k], state_box) != FOUR_TURNING_OK) return 0;
    }
    for (k = 0; k + 1 < e->n; ++k) {
        if (four_turning_check_box(NW, e->w[k], speed_box) != FOUR_TURNING_OK) return 0;
    }
    return four_turning_all_finite(NX * NX, e->Pq) && e->model_cost - e->model_cost == 0.0;
}

/* The last good iterate and estimate, and back to them. */
static void save_good(MHE *e, const double *xq, const double *Pq)
{
    memcpy(e->x_good, e->x, sizeof(e->x));
    memcpy(e->w_good, e->w, sizeof(e->w));
    memcpy(e->xq_good, xq, sizeof(e->xq_good));
    memcpy(e->Pq_good, Pq, sizeof(e->Pq_good));
}

static void restore_good(MHE *e)
{
    memcpy(e->x, e->x_good, sizeof(e->x));
    memcpy(e->w, e->w_good, sizeof(e->w));
    memcpy(e->xq, e->xq_good, sizeof(e->xq));
    memcpy(e->Pq, e->Pq_good, sizeof(e->Pq));
    e->linearised = 0;
}

/* Clears the per-sample flags of sample k (and of interval k when it exists). */
static void clear_sample(MHE *e, int k)
{
    int i;
    e->ygated[k] = 0;
    for (i = 0; i < NY; ++i) e->rw[k][i] = 1.0;
    if (k < NE) memset(e->oheld[k], 0, sizeof(e->oheld[k]));
}

/* The window of one (checked) measurement: its pose (eq. 14) with the initial covariance,
 * iterated to convergence. A failure leaves the estimator not started. */
static int acquire(MHE *e, const double *y)
{
    double x0[NX];
    int i, status;
    mhe_initial_guess(y, x0);
    status = four_turning_check_box(NX, x0, state_box);
    if (status != FOUR_TURNING_OK) return status;
    e->n = 1;
    e->samples = 1;
    e->started = 1;
    e->prepared = 0;
    e->active_bounds = 0;
#if STATE_BOUNDS
    memset(e->xfixed, 0, sizeof(e->xfixed));
#endif
    for (i = 0; i < NS; ++i) clear_sample(e, i);
    memset(e->odo_last, 0, sizeof(e->odo_last));
    memset(&e->gate, 0, sizeof(e->gate));
    memcpy(e->x[0], x0, sizeof(x0));
    memcpy(e->xbar, x0, sizeof(x0));
    memcpy(e->y[0], y, sizeof(e->y[0]));
    e->yvalid[0] = 1;
    memset(e->P0, 0, sizeof(e->P0));
    for (i = 0; i < NX; ++i) e->P0[i * NX + i] = e->initial_var[i];
    memcpy(e->xq, x0, sizeof(x0));
    memcpy(e->Pq, e->P0, sizeof(e->P0));
    e->last_iterations = 0;
    status = iterate(e, START_ITERATIONS, TOLERANCE);
    if (status == FOUR_TURNING_NOT_CONVERGED) status = FOUR_TURNING_OK;
    e->started = status == FOUR_TURNING_OK; /* a failed start leaves the estimator not started */
    return status;
}

int MHE_FN(start)(MHE *e, const double *y)
{
    int status;
    if (!e || !y) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    status = four_turning_check_measurement(NY, y, angle_row, MIN_RANGE, MAX_RANGE);
    return status == FOUR_TURNING_OK ? acquire(e, y) : status;
}

/* Headings of the window (and of the prior mean when prior) after a finite offset or value. */
static int check_heading(const MHE *e, double phi)
{
    if (!e) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    if (!e->started) return FOUR_TURNING_NOT_STARTED;
    if (!(phi - phi == 0.0)) return FOUR_TURNING_NOT_FINITE;
    return FOUR_TURNING_OK;
}

int MHE_FN(set_heading)(MHE *e, double phi)
{
    int k, status = check_heading(e, phi);
    if (status != FOUR_TURNING_OK) return status;
    if (!(fabs(phi) <= state_box[HEADING])) return FOUR_TURNING_OUT_OF_RANGE;
    for (k = 0; k < e->n; ++k) e->x[k][HEADING] = phi;
    e->xbar[HEADING] = phi;
    e->xq[HEADING] = phi;
    e->linearised = 0;
    return FOUR_TURNING_OK;
}

int MHE_FN(rotate_heading)(MHE *e, double delta)
{
    int k, status = check_heading(e, delta);
    if (status != FOUR_TURNING_OK) return status;
    for (k = 0; k < e->n; ++k) {
        if (!(fabs(e->x[k][HEADING] + delta) <= state_box[HEADING])) return FOUR_TURNING_OUT_OF_RANGE;
    }
    if (!(fabs(e->xq[HEADING] + delta) <= state_box[HEADING])) return FOUR_TURNING_OUT_OF_RANGE;
    for (k = 0; k < e->n; ++k) e->x[k][HEADING] += delta;
    e->xq[HEADING] += delta;
    e->linearised = 0;
    return FOUR_TURNING_OK;
}

int MHE_FN(set_prior)(MHE *e, const double *xbar, const double *P0)
{
    double L[NX * NX];
    int status;
    if (!e || !xbar || !P0) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    if (!e->started) return FOUR_TURNING_NOT_STARTED;
    status = four_turning_check_box(NX, xbar, state_box);
    if (status == FOUR_TURNING_OK) status = four_turning_check_state_covariance(NX, P0, state_box, L);
    if (status != FOUR_TURNING_OK) return status;
    memcpy(e->xbar, xbar, sizeof(e->xbar));
    memcpy(e->P0, P0, sizeof(e->P0));
    e->linearised = 0;
    return FOUR_TURNING_OK;
}

/* An arrival covariance worth keeping: positive definite, no sigma wider than the state box. */
static int prior_sane(const double *P)
{
    double L[NX * NX];
    return four_turning_check_state_covariance(NX, P, state_box, L) == FOUR_TURNING_OK;
}

/* Where the window's smoothed state x_1 lies outside the quantile ARRIVAL_THRESHOLD of the
 * filter's prediction (xn, Pn), the window's data disagree with the prior it carried on (a
 * heading settled in the wrong basin under noisy sensors, which no later window could leave):
 * the next prior is centred on the smoothed state, if the window has settled there (its last
 * step at x_1 within ARRIVAL_SETTLED_STEP of Pn: an iterate still on its way is no evidence).
 * Consistent data leave the EKF step's mean. */
static void arrival_mean(MHE const *e, const double *Pn, double *xn)
{
#if ARRIVAL_SMOOTHING
    double L[NX * NX], d[NX], z[NX];
    int i;
    memcpy(L, Pn, sizeof(L));
    if (e->n < 2 || four_turning_cholesky(NX, L) != FOUR_TURNING_OK) return;
    for (i = 0; i < NX; ++i) d[i] = e->x[1][i] - xn[i];
    if (four_turning_mahalanobis2(NX, L, d, z) > ARRIVAL_THRESHOLD
        && four_turning_mahalanobis2(NX, L, e->dx[1], z) <= ARRIVAL_SETTLED_STEP)
        memcpy(xn, e->x[1], sizeof(double) * NX);
#else
    (void)e;
    (void)Pn;
    (void)xn;
#endif
}

/* Arrival cost of the next window: an EKF step from the prior of sample 0 (update with y_0, predict
 * with the odometry over interval 0), linearised at the current solution (its mean: arrival_mean). */
static int arrival_update(MHE *e)
{
    double h0[NY], H0[NY * NX], f0[NX], F0[NX * NX], G0[NX * NW];
    double PHt[NX * NY], S[NY * NY], T[NY * NX], r[NY], dx0[NX], P00[NX * NX], FP[NX * NX];
    double GQ[NX * NW], q[NW], xn[NX], Pn[NX * NX];
    int i, j;
    mhe_dynamics(e->x[0], e->w[0], f0, F0, G0);
    for (i = 0; i < NX; ++i) dx0[i] = e->xbar[i] - e->x[0][i];  /* x_{0|0} - x_0 */
    memcpy(P00, e->P0, sizeof(P00));
    if (e->yvalid[0]) {
        mhe_measure(e->x[0], h0, H0);
        if (measurement_update(e, 0, e->P0, H0, PHt, S, T, P00) != FOUR_TURNING_OK) return FOUR_TURNING_NOT_POSITIVE_DEFINITE;
        for (i = 0; i < NY; ++i) {
            const double v = e->y[0][i] - h0[i];
            double s = angle_row[i] ? four_turning_wrap_angle(v) : v;
            for (j = 0; j < NX; ++j) s -= H0[i * NX + j] * (e->xbar[j] - e->x[0][j]);
            r[i] = s;
        }
        four_turning_cholesky_solve(NY, 1, S, r);
        for (i = 0; i < NX; ++i) {
            double s = e->xbar[i] - e->x[0][i];
            for (j = 0; j < NY; ++j) s += PHt[i * NY + j] * r[j];
            dx0[i] = s;
        }
    }
    for (i = 0; i < NX; ++i) {
        double s = f0[i];
        for (j = 0; j < NX; ++j) s += F0[i * NX + j] * dx0[j];
        for (j = 0; j < NW; ++j) s += G0[i * NW + j] * (e->odo[0][j] - e->w[0][j]);
        xn[i] = s;
    }
    for (j = 0; j < NW; ++j) q[j] = 1.0 / odo_weight(e, 0, j);
    four_turning_propagate_covariance(NX, NW, F0, P00, G0, q, FP, GQ, Pn);
    four_turning_cap_covariance(NX, Pn, state_box);
    if (four_turning_check_box(NX, xn, state_box) != FOUR_TURNING_OK || !prior_sane(Pn)) return FOUR_TURNING_DIVERGED;
    arrival_mean(e, Pn, xn);
    memcpy(e->xbar, xn, sizeof(xn));
    memcpy(e->P0, Pn, sizeof(Pn));
    return FOUR_TURNING_OK;
}

/* Drops the oldest sample (after its arrival update) and every per-sample array with it. */
static void shift(MHE *e)
{
    memmove(e->x[0], e->x[1], sizeof(e->x[0]) * (NS - 1));
    memmove(e->y[0], e->y[1], sizeof(e->y[0]) * (NS - 1));
    memmove(e->yvalid, e->yvalid + 1, sizeof(e->yvalid[0]) * (NS - 1));
    memmove(e->ygated, e->ygated + 1, sizeof(e->ygated[0]) * (NS - 1));
    memmove(e->rw[0], e->rw[1], sizeof(e->rw[0]) * (NS - 1));
    memmove(e->w[0], e->w[1], sizeof(e->w[0]) * (NE - 1));
    memmove(e->odo[0], e->odo[1], sizeof(e->odo[0]) * (NE - 1));
    memmove(e->oheld[0], e->oheld[1], sizeof(e->oheld[0]) * (NE - 1));
}

int MHE_FN(preparation)(MHE *e)
{
    double fx[NX], t0;
    int k, status = FOUR_TURNING_OK;
    if (!e) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    if (!e->started) return FOUR_TURNING_NOT_STARTED;
    t0 = four_turning_seconds();
    if (!e->prepared) { /* advance the window once per sample; a repeated call only relinearises */
        if (e->n < NS) {
            ++e->n;
        } else {
            status = arrival_update(e);  /* on failure the old prior is kept */
            shift(e);
        }
        /* the new interval: speeds as last estimated, state by the dynamics */
        k = e->n - 2;
        clear_sample(e, k + 1);
        if (k >= 1) {
            memcpy(e->w[k], e->w[k - 1], sizeof(e->w[k]));
            memcpy(e->odo[k], e->odo[k - 1], sizeof(e->odo[k]));
        } else {
            memset(e->w[k], 0, sizeof(e->w[k]));
            memset(e->odo[k], 0, sizeof(e->odo[k]));
        }
        memset(e->oheld[k], 0, sizeof(e->oheld[k]));
        mhe_dynamics(e->x[k], e->w[k], fx, e->F[k], e->G[k]);
        memcpy(e->x[k + 1], fx, sizeof(fx));
        memset(e->y[k + 1], 0, sizeof(e->y[k + 1]));
        e->yvalid[k + 1] = 1;   /* linearised as if the measurement will come */
        e->prepared = 1;
    }
    robust_weights(e, e->n - 1);
    {
        const int st = relinearise(e, 0);
        if (status == FOUR_TURNING_OK) status = st;
        e->linearised = st == FOUR_TURNING_OK;
        /* feedback's fallback: this prediction */
        save_good(e, e->x[e->n - 1], st == FOUR_TURNING_OK ? e->Pp : e->Pq);
    }
    e->preparation_time = four_turning_seconds() - t0;
    return status;
}

/* The odometry [u; xi]: a NULL part held at the last sample's values (held[i] 1), a given part
 * inside speed_box (FOUR_TURNING_NOT_FINITE, FOUR_TURNING_OUT_OF_RANGE). */
static int odometry(const MHE *e, const double *u, const double *xi, double *w, int *held)
{
    return four_turning_held_odometry(NU, NW, e->odo_last, u, xi, speed_box, w, held);
}

/* The newest measurement against the filter's prediction: outside the gate it is treated as
 * missing (counted); with the Huber loss rows beyond HUBER standardised innovations are
 * down-weighted. Linearises again when either changed the newest sample's update. */
static int screen(MHE *e)
{
    const int k = e->n - 1;
    double nu[NY];
    int change = 0;
    predict_newest(e);
    innovation(e, nu);
    if (four_turning_gate(&e->gate, NY, e->S, nu, GATE_THRESHOLD)) {
        e->yvalid[k] = 0;
        e->ygated[k] = 1;
        ++e->gated;
        change = 1;
    }
#if ROBUST
    else {
        int i, l;
        for (i = 0; i < NY; ++i) {
            double s2 = 0.0;  /* S_ii from its Cholesky factor */
            for (l = 0; l <= i; ++l) s2 += e->S[i * NY + l] * e->S[i * NY + l];
            e->rw[k][i] = four_turning_huber_weight(nu[i] / sqrt(s2), HUBER);
            change |= e->rw[k][i] < 1.0;
        }
    }
#endif
    return change ? relinearise(e, 0) : FOUR_TURNING_OK;
}

/* The sample's data into the window, then its GN step. */
static int take(MHE *e, const double *y, const double *w, const int *held)
{
    const int n = e->n;
    int i, any = 0, status = FOUR_TURNING_OK;
    if (y) memcpy(e->y[n - 1], y, sizeof(e->y[0]));
    e->yvalid[n - 1] = y != NULL;
    memcpy(e->odo[n - 2], w, sizeof(e->odo[0]));
    memcpy(e->odo_last, w, sizeof(e->odo_last));
    for (i = 0; i < NW; ++i) {
        e->oheld[n - 2][i] = held[i];
        any |= held[i];
    }
    e->held += any;
    if (!e->linearised || !y || any) {
        /* settings changed since preparation(), no measurement after all or held odometry:
         * linearise again (the newest sample still has no odometry; preparation()'s pass) */
        status = relinearise(e, 0);
    }
    speed_prior(e, n - 2);
    if (status == FOUR_TURNING_OK && y) status = screen(e);
    if (status == FOUR_TURNING_OK) status = step(e);
    if (status == FOUR_TURNING_OK && !sane(e)) status = FOUR_TURNING_DIVERGED;
    return status;
}

int MHE_FN(set_hold)(MHE *e, const double *u)
{
    int status;
    if (!e || !u) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    status = four_turning_check_box(NU, u, speed_box);
    if (status == FOUR_TURNING_OK) memcpy(e->odo_last, u, sizeof(double) * NU);
    return status;
}

int MHE_FN(feedback)(MHE *e, const double *y, const double *u, const double *xi)
{
    double w[NW], t0;
    int held[NW], status;
    if (!e) return FOUR_TURNING_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return FOUR_TURNING_NOT_INITIALIZED;
    if (!e->started) return FOUR_TURNING_NOT_STARTED;
    if (!e->prepared) return FOUR_TURNING_NOT_PREPARED;
    if (y && (status = four_turning_check_measurement(NY, y, angle_row, MIN_RANGE, MAX_RANGE)) != FOUR_TURNING_OK) return status;
    status = odometry(e, u, xi, w, held);
    if (status != FOUR_TURNING_OK) return status;
    t0 = four_turning_seconds();
    e->prepared = 0;
    ++e->samples;
    e->last_iterations = 0;
    status = take(e, y, w, held);
    if (status == FOUR_TURNING_OK) {
        e->last_iterations = 1;
        if (e->iterations > 1) {
            status = iterate(e, e->iterations - 1, TOLERANCE); /* restores the RTI's on failure */
            if (status == FOUR_TURNING_NOT_CONVERGED) status = FOUR_TURNING_OK;
        }
    } else {
        /* usable fallback: the predicted window, the measurement not used; a window that
         * cannot take a valid measurement (far off, or a covariance gone bad) is given up and
         * started again from the measurement */
        restore_good(e);
        e->yvalid[e->n - 1] = 0;
        clear_sample(e, e->n - 1);
        if (y && acquire(e, y) == FOUR_TURNING_OK) {
            ++e->reacquired;
            status = FOUR_TURNING_OK;
        }
    }
    e->linearised = 0;
    e->feedback_time = four_turning_seconds() - t0;
    return status;
}

void MHE_FN(get)(MHE const *e, double *x, double *P)
{
    if (!e) return;
    if (x) memcpy(x, e->xq, sizeof(e->xq));
    if (P) memcpy(P, e->Pq, sizeof(e->Pq));
}

int MHE_FN(get_window)(MHE const *e, double *x, double *w, double *xbar, double *P0)
{
    if (!e) return 0;
    if (x) memcpy(x, e->x, sizeof(e->x));
    if (w) memcpy(w, e->w, sizeof(e->w));
    if (xbar) memcpy(xbar, e->xbar, sizeof(e->xbar));
    if (P0) memcpy(P0, e->P0, sizeof(e->P0));
    return e->n;
}

int MHE_FN(get_data)(MHE const *e, double *y, double *odometry)
{
    if (!e) return 0;
    if (y) memcpy(y, e->y, sizeof(e->y));
    if (odometry) memcpy(odometry, e->odo, sizeof(e->odo));
    return e->n;
}

double MHE_FN(model_cost)(MHE const *e)
{
    return e ? e->model_cost : 0.0;
}

int MHE_FN(window)(MHE const *e)
{
    return e ? e->n : 0;
}

int MHE_FN(active_bounds)(MHE const *e)
{
    return e ? e->active_bounds : 0;
}

int MHE_FN(last_iterations)(MHE const *e)
{
    return e ? e->last_iterations : 0;
}

/* The newest state's last step in sigmas of its prediction (the largest component): within a
 * few, the step was the linear-Gaussian update of data the linearisation agreed with. */
double MHE_FN(step_sigmas)(MHE const *e)
{
    double top = 0.0;
    int i;
    if (!e || e->n < 1) return 0.0;
    for (i = 0; i < NX; ++i) {
        const double v = e->Pp[i * NX + i];   /* the newest sample's prediction (forward()) */
        const double z = v > 0.0 ? fabs(e->dx[e->n - 1][i]) / sqrt(v) : 0.0;
        if (z > top) top = z;
    }
    return top;
}

double MHE_FN(preparation_time)(MHE const *e)
{
    return e ? e->preparation_time : 0.0;
}

double MHE_FN(feedback_time)(MHE const *e)
{
    return e ? e->feedback_time : 0.0;
}

int MHE_FN(gated)(MHE const *e)
{
    return e ? e->gated : 0;
}

int MHE_FN(reacquired)(MHE const *e)
{
    return e ? e->reacquired : 0;
}

int MHE_FN(held)(MHE const *e)
{
    return e ? e->held : 0;
}
