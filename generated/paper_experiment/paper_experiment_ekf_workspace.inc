/* The EKF's workspace struct, for the dimensions the including header defines:
 *   PAPER_EXPERIMENT_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   PAPER_EXPERIMENT_WS_NX, PAPER_EXPERIMENT_WS_NY, PAPER_EXPERIMENT_WS_NW  states, measurements, odometry (robot's + observer's)
 * Included once per robot by its generated header; the parameters are undefined at the end. */
#include "paper_experiment_gate.h"

struct PAPER_EXPERIMENT_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    double x[PAPER_EXPERIMENT_WS_NX];                  /* estimate */
    double P[PAPER_EXPERIMENT_WS_NX * PAPER_EXPERIMENT_WS_NX];     /* its covariance, row-major */
    double odometry_var[PAPER_EXPERIMENT_WS_NW];       /* odometry variances: robot speeds, then observer's */
    double measurement_var[PAPER_EXPERIMENT_WS_NY];
    double initial_var[PAPER_EXPERIMENT_WS_NX];        /* covariance the filter starts from (diagonal) */
    double w_last[PAPER_EXPERIMENT_WS_NW];             /* the last odometry used: held when it goes missing */
    int started;                           /* start() or set_state() succeeded */
    int gated;                             /* measurements refused by the gate since init */
    paper_experiment_gate_state gate;                   /* the innovation gate's state across samples */
    int held;                              /* predictions with held (missing) odometry */
    int reacquired;                        /* updates that started again from the measurement */
    double solve_time;                     /* seconds spent in the last call */
};

#undef PAPER_EXPERIMENT_WS_TYPE
#undef PAPER_EXPERIMENT_WS_NX
#undef PAPER_EXPERIMENT_WS_NY
#undef PAPER_EXPERIMENT_WS_NW
