/* Status codes: one enum for every call of the package.
 *
 * Usage:
 *     int status = paper_experiment_station_step(&station, ...);
 *     if (status != PAPER_EXPERIMENT_OK) fprintf(stderr, "step: %s\n", paper_experiment_status_string(status));
 *
 * Every call returns one of these (0 = PAPER_EXPERIMENT_OK); each header lists, beside each call, the codes
 * it can return. A call that returns anything but PAPER_EXPERIMENT_OK says why in the code, never in
 * garbage outputs. */
#ifndef PAPER_EXPERIMENT_STATUS_H
#define PAPER_EXPERIMENT_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum paper_experiment_status {
    PAPER_EXPERIMENT_OK = 0,                     /* success */
    /* the QP (paper_experiment_qp.h) */
    PAPER_EXPERIMENT_QP_INFEASIBLE = 1,          /* no point satisfies the constraints */
    PAPER_EXPERIMENT_QP_MAX_ITER = 2,            /* the active-set iteration limit was reached */
    PAPER_EXPERIMENT_QP_NOT_CONVEX = 3,          /* a Hessian block is not positive definite */
    PAPER_EXPERIMENT_QP_BAD_INPUT = 4,           /* QP data missing, not finite or of wrong dimensions */
    /* linear algebra */
    PAPER_EXPERIMENT_NOT_POSITIVE_DEFINITE = 10, /* a covariance or Hessian lost positive definiteness */
    PAPER_EXPERIMENT_NOT_FINITE = 11,            /* an input or a result is NaN or infinite */
    PAPER_EXPERIMENT_DIVERGED = 12,              /* the solver's state blew up (outside its documented box):
                                     * its last good state was restored */
    /* call order and iteration */
    PAPER_EXPERIMENT_NOT_PREPARED = 20,          /* feedback without a (successful) preparation */
    PAPER_EXPERIMENT_NOT_CONVERGED = 21,         /* an iterated solve stopped at its iteration limit */
    PAPER_EXPERIMENT_NOT_STARTED = 22,           /* an estimator used before its start */
    PAPER_EXPERIMENT_NOT_INITIALIZED = 24,       /* a controller used before its initialise */
    PAPER_EXPERIMENT_CAPPED = 23,                /* the iteration cap ended a solve: the answer is the best
                                     * safe one found (not a failure) */
    PAPER_EXPERIMENT_DEGRADED = 25,              /* the data cannot bound a robot's error: it stands still and
                                     * the others keep its whole margin (not a failure) */
    /* arguments */
    PAPER_EXPERIMENT_BAD_ARGUMENT = 30,          /* an argument out of its documented range */
    PAPER_EXPERIMENT_NULL_ARGUMENT = 31,         /* a NULL pointer where the header does not allow one */
    PAPER_EXPERIMENT_OUT_OF_RANGE = 32           /* a finite value outside its documented physical box */
};

/* A short English description of a status code ("unknown status" for any other number). */
const char *paper_experiment_status_string(int status);
/* cffi-end */

/* 1 for the statuses whose answer may be used: OK, and the safe answers CAPPED and DEGRADED. */
#define PAPER_EXPERIMENT_SUCCEEDED(status) \
    ((status) == PAPER_EXPERIMENT_OK || (status) == PAPER_EXPERIMENT_CAPPED || (status) == PAPER_EXPERIMENT_DEGRADED)

#ifdef __cplusplus
}
#endif

#endif
