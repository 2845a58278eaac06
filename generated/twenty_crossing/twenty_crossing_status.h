/* Status codes: one enum for every call of the package.
 *
 * Usage:
 *     int status = twenty_crossing_station_step(&station, ...);
 *     if (status != TWENTY_CROSSING_OK) fprintf(stderr, "step: %s\n", twenty_crossing_status_string(status));
 *
 * Every call returns one of these (0 = TWENTY_CROSSING_OK); each header lists, beside each call, the codes
 * it can return. A call that returns anything but TWENTY_CROSSING_OK says why in the code, never in
 * garbage outputs. */
#ifndef TWENTY_CROSSING_STATUS_H
#define TWENTY_CROSSING_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum twenty_crossing_status {
    TWENTY_CROSSING_OK = 0,                     /* success */
    /* the QP (twenty_crossing_qp.h) */
    TWENTY_CROSSING_QP_INFEASIBLE = 1,          /* no point satisfies the constraints */
    TWENTY_CROSSING_QP_MAX_ITER = 2,            /* the active-set iteration limit was reached */
    TWENTY_CROSSING_QP_NOT_CONVEX = 3,          /* a Hessian block is not positive definite */
    TWENTY_CROSSING_QP_BAD_INPUT = 4,           /* QP data missing, not finite or of wrong dimensions */
    /* linear algebra */
    TWENTY_CROSSING_NOT_POSITIVE_DEFINITE = 10, /* a covariance or Hessian lost positive definiteness */
    TWENTY_CROSSING_NOT_FINITE = 11,            /* an input or a result is NaN or infinite */
    TWENTY_CROSSING_DIVERGED = 12,              /* the solver's state blew up (outside its documented box):
                                     * its last good state was restored */
    /* call order and iteration */
    TWENTY_CROSSING_NOT_PREPARED = 20,          /* feedback without a (successful) preparation */
    TWENTY_CROSSING_NOT_CONVERGED = 21,         /* an iterated solve stopped at its iteration limit */
    TWENTY_CROSSING_NOT_STARTED = 22,           /* an estimator used before its start */
    TWENTY_CROSSING_NOT_INITIALIZED = 24,       /* a controller used before its initialise */
    TWENTY_CROSSING_CAPPED = 23,                /* the iteration cap ended a solve: the answer is the best
                                     * safe one found (not a failure) */
    TWENTY_CROSSING_DEGRADED = 25,              /* the data cannot bound a robot's error: it stands still and
                                     * the others keep its whole margin (not a failure) */
    /* arguments */
    TWENTY_CROSSING_BAD_ARGUMENT = 30,          /* an argument out of its documented range */
    TWENTY_CROSSING_NULL_ARGUMENT = 31,         /* a NULL pointer where the header does not allow one */
    TWENTY_CROSSING_OUT_OF_RANGE = 32           /* a finite value outside its documented physical box */
};

/* A short English description of a status code ("unknown status" for any other number). */
const char *twenty_crossing_status_string(int status);
/* cffi-end */

/* 1 for the statuses whose answer may be used: OK, and the safe answers CAPPED and DEGRADED. */
#define TWENTY_CROSSING_SUCCEEDED(status) \
    ((status) == TWENTY_CROSSING_OK || (status) == TWENTY_CROSSING_CAPPED || (status) == TWENTY_CROSSING_DEGRADED)

#ifdef __cplusplus
}
#endif

#endif
