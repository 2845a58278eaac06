/* Status codes: one enum for every call of the package.
 *
 * Usage:
 *     int status = mrs_station_step(&station, ...);
 *     if (status != MRS_OK) fprintf(stderr, "step: %s\n", mrs_status_string(status));
 *
 * Every call returns one of these (0 = MRS_OK); each header lists, beside each call, the codes
 * it can return. A call that returns anything but MRS_OK says why in the code, never in
 * garbage outputs. */
#ifndef MRS_STATUS_H
#define MRS_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum mrs_status {
    MRS_OK = 0,                     /* success */
    /* the QP (mrs_qp.h) */
    MRS_QP_INFEASIBLE = 1,          /* no point satisfies the constraints */
    MRS_QP_MAX_ITER = 2,            /* the active-set iteration limit was reached */
    MRS_QP_NOT_CONVEX = 3,          /* a Hessian block is not positive definite */
    MRS_QP_BAD_INPUT = 4,           /* QP data missing, not finite or of wrong dimensions */
    /* linear algebra */
    MRS_NOT_POSITIVE_DEFINITE = 10, /* a covariance or Hessian lost positive definiteness */
    MRS_NOT_FINITE = 11,            /* an input or a result is NaN or infinite */
    MRS_DIVERGED = 12,              /* the solver's state blew up (outside its documented box):
                                     * its last good state was restored */
    /* call order and iteration */
    MRS_NOT_PREPARED = 20,          /* feedback without a (successful) preparation */
    MRS_NOT_CONVERGED = 21,         /* an iterated solve stopped at its iteration limit */
    MRS_NOT_STARTED = 22,           /* an estimator used before its start */
    MRS_NOT_INITIALIZED = 24,       /* a controller used before its initialise */
    MRS_CAPPED = 23,                /* the iteration cap ended a solve: the answer is the best
                                     * safe one found (not a failure) */
    MRS_DEGRADED = 25,              /* the data cannot bound a robot's error: it stands still and
                                     * the others keep its whole margin (not a failure) */
    /* arguments */
    MRS_BAD_ARGUMENT = 30,          /* an argument out of its documented range */
    MRS_NULL_ARGUMENT = 31,         /* a NULL pointer where the header does not allow one */
    MRS_OUT_OF_RANGE = 32           /* a finite value outside its documented physical box */
};

/* A short English description of a status code ("unknown status" for any other number). */
const char *mrs_status_string(int status);
/* cffi-end */

/* 1 for the statuses whose answer may be used: OK, and the safe answers CAPPED and DEGRADED. */
#define MRS_SUCCEEDED(status) \
    ((status) == MRS_OK || (status) == MRS_CAPPED || (status) == MRS_DEGRADED)

#ifdef __cplusplus
}
#endif

#endif
