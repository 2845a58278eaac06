/* Status codes: one enum for every call of the package.
 *
 * Usage:
 *     int status = turning_observer_station_step(&station, ...);
 *     if (status != TURNING_OBSERVER_OK) fprintf(stderr, "step: %s\n", turning_observer_status_string(status));
 *
 * Every call returns one of these (0 = TURNING_OBSERVER_OK); each header lists, beside each call, the codes
 * it can return. A call that returns anything but TURNING_OBSERVER_OK says why in the code, never in
 * garbage outputs. */
#ifndef TURNING_OBSERVER_STATUS_H
#define TURNING_OBSERVER_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum turning_observer_status {
    TURNING_OBSERVER_OK = 0,                     /* success */
    /* the QP (turning_observer_qp.h) */
    TURNING_OBSERVER_QP_INFEASIBLE = 1,          /* no point satisfies the constraints */
    TURNING_OBSERVER_QP_MAX_ITER = 2,            /* the active-set iteration limit was reached */
    TURNING_OBSERVER_QP_NOT_CONVEX = 3,          /* a Hessian block is not positive definite */
    TURNING_OBSERVER_QP_BAD_INPUT = 4,           /* QP data missing, not finite or of wrong dimensions */
    /* linear algebra */
    TURNING_OBSERVER_NOT_POSITIVE_DEFINITE = 10, /* a covariance or Hessian lost positive definiteness */
    TURNING_OBSERVER_NOT_FINITE = 11,            /* an input or a result is NaN or infinite */
    TURNING_OBSERVER_DIVERGED = 12,              /* the solver's state blew up (outside its documented box):
                                     * its last good state was restored */
    /* call order and iteration */
    TURNING_OBSERVER_NOT_PREPARED = 20,          /* feedback without a (successful) preparation */
    TURNING_OBSERVER_NOT_CONVERGED = 21,         /* an iterated solve stopped at its iteration limit */
    TURNING_OBSERVER_NOT_STARTED = 22,           /* an estimator used before its start */
    TURNING_OBSERVER_NOT_INITIALIZED = 24,       /* a controller used before its initialise */
    TURNING_OBSERVER_CAPPED = 23,                /* the iteration cap ended a solve: the answer is the best
                                     * safe one found (not a failure) */
    TURNING_OBSERVER_DEGRADED = 25,              /* the data cannot bound a robot's error: it stands still and
                                     * the others keep its whole margin (not a failure) */
    /* arguments */
    TURNING_OBSERVER_BAD_ARGUMENT = 30,          /* an argument out of its documented range */
    TURNING_OBSERVER_NULL_ARGUMENT = 31,         /* a NULL pointer where the header does not allow one */
    TURNING_OBSERVER_OUT_OF_RANGE = 32           /* a finite value outside its documented physical box */
};

/* A short English description of a status code ("unknown status" for any other number). */
const char *turning_observer_status_string(int status);
/* cffi-end */

/* 1 for the statuses whose answer may be used: OK, and the safe answers CAPPED and DEGRADED. */
#define TURNING_OBSERVER_SUCCEEDED(status) \
    ((status) == TURNING_OBSERVER_OK || (status) == TURNING_OBSERVER_CAPPED || (status) == TURNING_OBSERVER_DEGRADED)

#ifdef __cplusplus
}
#endif

#endif
