/* Status codes: one enum for every call of the package.
 *
 * Usage:
 *     int status = four_turning_station_step(&station, ...);
 *     if (status != FOUR_TURNING_OK) fprintf(stderr, "step: %s\n", four_turning_status_string(status));
 *
 * Every call returns one of these (0 = FOUR_TURNING_OK); each header lists, beside each call, the codes
 * it can return. A call that returns anything but FOUR_TURNING_OK says why in the code, never in
 * garbage outputs. */
#ifndef FOUR_TURNING_STATUS_H
#define FOUR_TURNING_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum four_turning_status {
    FOUR_TURNING_OK = 0,                     /* success */
    /* the QP (four_turning_qp.h) */
    FOUR_TURNING_QP_INFEASIBLE = 1,          /* no point satisfies the constraints */
    FOUR_TURNING_QP_MAX_ITER = 2,            /* the active-set iteration limit was reached */
    FOUR_TURNING_QP_NOT_CONVEX = 3,          /* a Hessian block is not positive definite */
    FOUR_TURNING_QP_BAD_INPUT = 4,           /* QP data missing, not finite or of wrong dimensions */
    /* linear algebra */
    FOUR_TURNING_NOT_POSITIVE_DEFINITE = 10, /* a covariance or Hessian lost positive definiteness */
    FOUR_TURNING_NOT_FINITE = 11,            /* an input or a result is NaN or infinite */
    FOUR_TURNING_DIVERGED = 12,              /* the solver's state blew up (outside its documented box):
                                     * its last good state was restored */
    /* call order and iteration */
    FOUR_TURNING_NOT_PREPARED = 20,          /* feedback without a (successful) preparation */
    FOUR_TURNING_NOT_CONVERGED = 21,         /* an iterated solve stopped at its iteration limit */
    FOUR_TURNING_NOT_STARTED = 22,           /* an estimator used before its start */
    FOUR_TURNING_NOT_INITIALIZED = 24,       /* a controller used before its initialise */
    FOUR_TURNING_CAPPED = 23,                /* the iteration cap ended a solve: the answer is the best
                                     * safe one found (not a failure) */
    FOUR_TURNING_DEGRADED = 25,              /* the data cannot bound a robot's error: it stands still and
                                     * the others keep its whole margin (not a failure) */
    /* arguments */
    FOUR_TURNING_BAD_ARGUMENT = 30,          /* an argument out of its documented range */
    FOUR_TURNING_NULL_ARGUMENT = 31,         /* a NULL pointer where the header does not allow one */
    FOUR_TURNING_OUT_OF_RANGE = 32           /* a finite value outside its documented physical box */
};

/* A short English description of a status code ("unknown status" for any other number). */
const char *four_turning_status_string(int status);
/* cffi-end */

/* 1 for the statuses whose answer may be used: OK, and the safe answers CAPPED and DEGRADED. */
#define FOUR_TURNING_SUCCEEDED(status) \
    ((status) == FOUR_TURNING_OK || (status) == FOUR_TURNING_CAPPED || (status) == FOUR_TURNING_DEGRADED)

#ifdef __cplusplus
}
#endif

#endif
