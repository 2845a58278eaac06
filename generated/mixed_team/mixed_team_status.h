/* Status codes: one enum for every call of the package.
 *
 * Usage:
 *     int status = mixed_team_station_step(&station, ...);
 *     if (status != MIXED_TEAM_OK) fprintf(stderr, "step: %s\n", mixed_team_status_string(status));
 *
 * Every call returns one of these (0 = MIXED_TEAM_OK); each header lists, beside each call, the codes
 * it can return. A call that returns anything but MIXED_TEAM_OK says why in the code, never in
 * garbage outputs. */
#ifndef MIXED_TEAM_STATUS_H
#define MIXED_TEAM_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum mixed_team_status {
    MIXED_TEAM_OK = 0,                     /* success */
    /* the QP (mixed_team_qp.h) */
    MIXED_TEAM_QP_INFEASIBLE = 1,          /* no point satisfies the constraints */
    MIXED_TEAM_QP_MAX_ITER = 2,            /* the active-set iteration limit was reached */
    MIXED_TEAM_QP_NOT_CONVEX = 3,          /* a Hessian block is not positive definite */
    MIXED_TEAM_QP_BAD_INPUT = 4,           /* QP data missing, not finite or of wrong dimensions */
    /* linear algebra */
    MIXED_TEAM_NOT_POSITIVE_DEFINITE = 10, /* a covariance or Hessian lost positive definiteness */
    MIXED_TEAM_NOT_FINITE = 11,            /* an input or a result is NaN or infinite */
    MIXED_TEAM_DIVERGED = 12,              /* the solver's state blew up (outside its documented box):
                                     * its last good state was restored */
    /* call order and iteration */
    MIXED_TEAM_NOT_PREPARED = 20,          /* feedback without a (successful) preparation */
    MIXED_TEAM_NOT_CONVERGED = 21,         /* an iterated solve stopped at its iteration limit */
    MIXED_TEAM_NOT_STARTED = 22,           /* an estimator used before its start */
    MIXED_TEAM_NOT_INITIALIZED = 24,       /* a controller used before its initialise */
    MIXED_TEAM_CAPPED = 23,                /* the iteration cap ended a solve: the answer is the best
                                     * safe one found (not a failure) */
    MIXED_TEAM_DEGRADED = 25,              /* the data cannot bound a robot's error: it stands still and
                                     * the others keep its whole margin (not a failure) */
    /* arguments */
    MIXED_TEAM_BAD_ARGUMENT = 30,          /* an argument out of its documented range */
    MIXED_TEAM_NULL_ARGUMENT = 31,         /* a NULL pointer where the header does not allow one */
    MIXED_TEAM_OUT_OF_RANGE = 32           /* a finite value outside its documented physical box */
};

/* A short English description of a status code ("unknown status" for any other number). */
const char *mixed_team_status_string(int status);
/* cffi-end */

/* 1 for the statuses whose answer may be used: OK, and the safe answers CAPPED and DEGRADED. */
#define MIXED_TEAM_SUCCEEDED(status) \
    ((status) == MIXED_TEAM_OK || (status) == MIXED_TEAM_CAPPED || (status) == MIXED_TEAM_DEGRADED)

#ifdef __cplusplus
}
#endif

#endif
