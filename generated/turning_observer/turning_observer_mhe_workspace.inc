/* The MHE's workspace struct, for the dimensions the including header defines:
 *   TURNING_OBSERVER_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   TURNING_OBSERVER_WS_NX, TURNING_OBSERVER_WS_NY, TURNING_OBSERVER_WS_NW  states, measurements, speeds (robot's + observer's)
 *   TURNING_OBSERVER_WS_NE         intervals of a full window (NE + 1 samples)
 *   TURNING_OBSERVER_WS_STATE_BOUNDS  1 when some state is bounded (the held-state fields exist)
 * Included once per robot by its generated header; the parameters are undefined at the end.
 * The window holds the oldest sample first. */
#include "turning_observer_gate.h"

struct TURNING_OBSERVER_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int n;                                          /* samples in the window (1..NE+1) */
    int started;
    int prepared;                                   /* window advanced, awaiting feedback() */
    int linearised;                                 /* its linearisation and forward pass current */
    int samples;                                    /* samples seen since start() */
    int iterations;                                 /* GN iterations per feedback (1 = RTI) */
    int active_bounds;                              /* bounds active in the last solve */
    int last_iterations;
    double odometry_weight[TURNING_OBSERVER_WS_NW];             /* W (diagonal) */
    double measurement_weight[TURNING_OBSERVER_WS_NY];          /* V (diagonal) */
    double initial_var[TURNING_OBSERVER_WS_NX];                 /* the first arrival covariance A^-1 */
    /* the window: iterate (linearisation point) and data */
    double x[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NX];
    double w[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];
    double y[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NY];
    int yvalid[TURNING_OBSERVER_WS_NE + 1];                      /* 0: no measurement at that sample */
    int ygated[TURNING_OBSERVER_WS_NE + 1];                      /* 1: its measurement failed the gate */
    double rw[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NY];           /* Huber IRLS weights (robust loss only) */
    double odo[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];
    int oheld[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];               /* 1: odometry missing, held (inflated) */
    double odo_last[TURNING_OBSERVER_WS_NW];                    /* the last odometry: held when missing */
    int gated, held, reacquired;                    /* counts since init */
    turning_observer_gate_state gate;                            /* its state across samples */
    /* the last good iterate and estimate: restored when a step fails or diverges */
    double x_good[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NX];
    double w_good[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];
    double xq_good[TURNING_OBSERVER_WS_NX];
    double Pq_good[TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];
    /* arrival cost: prior mean and covariance (A^-1) of the window's first state */
    double xbar[TURNING_OBSERVER_WS_NX];
    double P0[TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];
    double h[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NY];            /* h(x_k) of the last linearisation (the
                                                      robust loss reweights from it) */
    /* the active set of the bounds: an iteration starts from the last one's */
    int fixed[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];             /* -1 / +1: held at the lower / upper bound */
#if TURNING_OBSERVER_WS_STATE_BOUNDS
    int xfixed[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NX];        /* states: -1 / +1 held at a bound */
#endif
    double penalty;
    double merit_here;   /* the merit at the iterate with this penalty (HUGE_VAL: not known) */
    double model_cost_head;                         /* innovation terms of all but the newest */
    double model_cost;                              /* GN model cost at the step */
    double step_norm;
    /* the result: x_q and its covariance (the GN system's inverse block at stage q) */
    double xq[TURNING_OBSERVER_WS_NX];
    double Pq[TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];
    double preparation_time, feedback_time;         /* seconds spent in the last calls */
    /* ---- From F on: scratch of one call (the linearisation, the stage-wise solve, the line
     * search), current while `linearised` says so. An estimator keeps what precedes F for
     * each heading hypothesis and shares the rest (turning_observer_estimator_workspace.inc). */
    double F[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];
    double G[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NW];
    double d[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NX];              /* f(x_k, w_k) - x_{k+1} */
    double H[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NY * TURNING_OBSERVER_WS_NX];
    /* stage-wise solve: filter means/covariances (of the GN step), smoother gains */
    double qd[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];             /* W^-1 diagonal, 0 where a bound is fixed */
    double m[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];              /* prior mean of the speed step */
#if TURNING_OBSERVER_WS_STATE_BOUNDS
    double Kb[TURNING_OBSERVER_WS_NX][TURNING_OBSERVER_WS_NX];             /* gains of the newest sample's held states */
#endif
    double xp[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NX];
    double xf[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NX];
    /* the predicted and filtered covariances of the sample the forward pass is at (each used
     * there only), after it the newest sample's */
    double Pp[TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];
    double Pf[TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];
    double C[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];  /* RTS gains of the states */
    double L[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW * TURNING_OBSERVER_WS_NX];  /* RTS gains of the speeds */
    double Lp[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX]; /* Cholesky factors of the predicted covariances */
    double K[TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NY];             /* Kalman gain of the newest sample */
    double S[TURNING_OBSERVER_WS_NY * TURNING_OBSERVER_WS_NY];             /* its innovation covariance (Cholesky factor) */
    double dx[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NX];
    double dw[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];
    double x_save[TURNING_OBSERVER_WS_NE + 1][TURNING_OBSERVER_WS_NX];     /* iterated mode's line search */
    double w_save[TURNING_OBSERVER_WS_NE][TURNING_OBSERVER_WS_NW];
};

#undef TURNING_OBSERVER_WS_TYPE
#undef TURNING_OBSERVER_WS_NX
#undef TURNING_OBSERVER_WS_NY
#undef TURNING_OBSERVER_WS_NW
#undef TURNING_OBSERVER_WS_NE
#undef TURNING_OBSERVER_WS_STATE_BOUNDS
