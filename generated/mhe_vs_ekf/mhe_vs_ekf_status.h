/* Status codes: one enum for every call of the package.
 *
 * Usage:
 *     int status = mhe_vs_ekf_station_step(&station, ...);
 *     if (status != MHE_VS_EKF_OK) fprintf(stderr, "step: %s\n", mhe_vs_ekf_status_string(status));
 *
 * Every call returns one of these (0 = MHE_VS_EKF_OK); each header lists, beside each call, the codes
 * it can return. A call that returns anything but MHE_VS_EKF_OK says why in the code, never in
 * garbage outputs. */
#ifndef MHE_VS_EKF_STATUS_H
#define MHE_VS_EKF_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum mhe_vs_ekf_status {
    MHE_VS_EKF_OK = 0,                     /* success */
    /* the QP (mhe_vs_ekf_qp.h) */
    MHE_VS_EKF_QP_INFEASIBLE = 1,          /* no point satisfies the constraints */
    MHE_VS_EKF_QP_MAX_ITER = 2,            /* the active-set iteration limit was reached */
    MHE_VS_EKF_QP_NOT_CONVEX = 3,          /* a Hessian block is not positive definite */
    MHE_VS_EKF_QP_BAD_INPUT = 4,           /* QP data missing, not finite or of wrong dimensions */
    /* linear algebra */
    MHE_VS_EKF_NOT_POSITIVE_DEFINITE = 10, /* a covariance or Hessian lost positive definiteness */
    MHE_VS_EKF_NOT_FINITE = 11,            /* an input or a result is NaN or infinite */
    MHE_VS_EKF_DIVERGED = 12,              /* the solver's state blew up (outside its documented box):
                                     * its last good state was restored */
    /* call order and iteration */
    MHE_VS_EKF_NOT_PREPARED = 20,          /* feedback without a (successful) preparation */
    MHE_VS_EKF_NOT_CONVERGED = 21,         /* an iterated solve stopped at its iteration limit */
    MHE_VS_EKF_NOT_STARTED = 22,           /* an estimator used before its start */
    MHE_VS_EKF_NOT_INITIALIZED = 24,       /* a controller used before its initialise */
    MHE_VS_EKF_CAPPED = 23,                /* the iteration cap ended a solve: the answer is the best
                                     * safe one found (not a failure) */
    MHE_VS_EKF_DEGRADED = 25,              /* the data cannot bound a robot's error: it stands still and
                                     * the others keep its whole margin (not a failure) */
    /* arguments */
    MHE_VS_EKF_BAD_ARGUMENT = 30,          /* an argument out of its documented range */
    MHE_VS_EKF_NULL_ARGUMENT = 31,         /* a NULL pointer where the header does not allow one */
    MHE_VS_EKF_OUT_OF_RANGE = 32           /* a finite value outside its documented physical box */
};

/* A short English description of a status code ("unknown status" for any other number). */
const char *mhe_vs_ekf_status_string(int status);
/* cffi-end */

/* 1 for the statuses whose answer may be used: OK, and the safe answers CAPPED and DEGRADED. */
#define MHE_VS_EKF_SUCCEEDED(status) \
    ((status) == MHE_VS_EKF_OK || (status) == MHE_VS_EKF_CAPPED || (status) == MHE_VS_EKF_DEGRADED)

#ifdef __cplusplus
}
#endif

#endif
