/* The extended Kalman filter of one robot, instantiated by the robot's generated source:
 *
 *   EKF           the workspace type;  EKF_FN(name)  the public name of a call
 *   NX NU NY NW   states, robot speeds, measurements, odometry (NW = NU + observer speeds)
 *   ekf_step(x, u, xi, xn, F, G)     the discrete model and its Jacobians (F: NX x NX,
 *                                    G: NX x NW with respect to [u; xi])
 *   ekf_measure(x, h, H)             the measurement and its Jacobian (NY x NX)
 *   ekf_initial_guess(y, x)          eq. 14: the pose from one measurement
 *   odometry_sigma_default[NW], measurement_sigma_default[NY], initial_sigma_default[NX],
 *   angle_row[NY]                    the spec's noise; 1 where a measurement is an angle
 *
 * Covariance form, Joseph update, wrapped angle residuals. */
#include <string.h>

#include "four_turning_linalg.h"
#include "four_turning_timer.h"

size_t EKF_FN(sizeof)(void)
{
    return sizeof(EKF);
}

void EKF_FN(init)(EKF *e)
{
    int i;
    memset(e, 0, sizeof(*e));
    EKF_FN(set_noise)(e, odometry_sigma_default, measurement_sigma_default);
    for (i = 0; i < NX; ++i) {
        e->initial_var[i] = initial_sigma_default[i] * initial_sigma_default[i];
        e->P[i * NX + i] = e->initial_var[i];
    }
}

void EKF_FN(set_noise)(EKF *e, const double *odometry_sigma, const double *measurement_sigma)
{
    int i;
    for (i = 0; i < NW; ++i) e->odometry_var[i] = odometry_sigma[i] * odometry_sigma[i];
    for (i = 0; i < NY; ++i) e->measurement_var[i] = measurement_sigma[i] * measurement_sigma[i];
}

int EKF_FN(start)(EKF *e, const double *y)
{
    double x[NX];
    int i;
    ekf_initial_guess(y, x);
    if (!four_turning_all_finite(NX, x)) return FOUR_TURNING_NOT_FINITE;
    memcpy(e->x, x, sizeof(x));
    memset(e->P, 0, sizeof(e->P));
    for (i = 0; i < NX; ++i) e->P[i * NX + i] = e->initial_var[i];
    return FOUR_TURNING_OK;
}

void EKF_FN(set_state)(EKF *e, const double *x, const double *P)
{
    memcpy(e->x, x, sizeof(e->x));
    memcpy(e->P, P, sizeof(e->P));
}

/* x+ = f(x, u, xi), P+ = F P F' + G W G' with W the odometry covariance (diagonal). */
static int predict(EKF *e, const double *u, const double *xi)
{
    double xn[NX], F[NX * NX], G[NX * NW], FP[NX * NX], GW[NX * NW], Pn[NX * NX];
    ekf_step(e->x, u, xi, xn, F, G);
    four_turning_propagate_covariance(NX, NW, F, e->P, G, e->odometry_var, FP, GW, Pn);
    if (!four_turning_all_finite(NX, xn) || !four_turning_all_finite(NX * NX, Pn)) return FOUR_TURNING_NOT_FINITE;
    memcpy(e->x, xn, sizeof(xn));
    memcpy(e->P, Pn, sizeof(Pn));
    return FOUR_TURNING_OK;
}

/* K = P H' S^-1 with S = H P H' + V; x += K r; Joseph form P = (I - K H) P (I - K H)' + K V K',
 * symmetric and positive semi-definite by construction. */
static int update(EKF *e, const double *y)
{
    double h[NY], H[NY * NX], PHt[NX * NY], S[NY * NY], K[NY * NX], r[NY];
    double IKH[NX * NX], T[NX * NX], Pn[NX * NX], xn[NX];
    int i, j, l, status;
    ekf_measure(e->x, h, H);
    for (i = 0; i < NY; ++i) r[i] = angle_row[i] ? four_turning_wrap_angle(y[i] - h[i]) : y[i] - h[i];
    four_turning_mat_mul_nt(NX, NX, NY, e->P, H, PHt);
    four_turning_mat_mul(NY, NX, NY, H, PHt, S);
    for (i = 0; i < NY; ++i) S[i * NY + i] += e->measurement_var[i];
    status = four_turning_cholesky(NY, S);
    if (status != FOUR_TURNING_OK) return status;
    for (i = 0; i < NX; ++i) {          /* K' = S^-1 H P */
        for (j = 0; j < NY; ++j) K[j * NX + i] = PHt[i * NY + j];
    }
    four_turning_cholesky_solve(NY, NX, S, K);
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
    four_turning_mat_mul(NX, NX, NX, IKH, e->P, T);
    four_turning_mat_mul_nt(NX, NX, NX, T, IKH, Pn);
    for (i = 0; i < NX; ++i) {
        for (j = 0; j < NX; ++j) {
            double s = 0.0;
            for (l = 0; l < NY; ++l) s += K[l * NX + i] * e->measurement_var[l] * K[l * NX + j];
            Pn[i * NX + j] += s;
        }
    }
    four_turning_symmetrize(NX, Pn);
    if (!four_turning_all_finite(NX, xn) || !four_turning_all_finite(NX * NX, Pn)) return FOUR_TURNING_NOT_FINITE;
    memcpy(e->x, xn, sizeof(xn));
    memcpy(e->P, Pn, sizeof(Pn));
    return FOUR_TURNING_OK;
}

int EKF_FN(predict)(EKF *e, const double *u, const double *xi)
{
    const double t0 = four_turning_seconds();
    const int status = predict(e, u, xi);
    e->solve_time = four_turning_seconds() - t0;
    return status;
}

int EKF_FN(update)(EKF *e, const double *y)
{
    const double t0 = four_turning_seconds();
    const int status = update(e, y);
    e->solve_time = four_turning_seconds() - t0;
    return status;
}

void EKF_FN(get)(EKF const *e, double *x, double *P)
{
    if (x) memcpy(x, e->x, sizeof(e->x));
    if (P) memcpy(P, e->P, sizeof(e->P));
}

double EKF_FN(solve_time)(EKF const *e)
{
    return e->solve_time;
}
