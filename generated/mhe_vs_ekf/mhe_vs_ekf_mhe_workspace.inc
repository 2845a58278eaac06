/* The MHE's workspace struct, for the dimensions the including header defines:
 *   MHE_VS_EKF_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   MHE_VS_EKF_WS_NX, MHE_VS_EKF_WS_NY, MHE_VS_EKF_WS_NW  states, measurements, speeds (robot's + observer's)
 *   MHE_VS_EKF_WS_NE         intervals of a full window (NE + 1 samples)
 *   MHE_VS_EKF_WS_STATE_BOUNDS  1 when some state is bounded (the held-state fields exist)
 * Included once per robot by its generated header; the parameters are undefined at the end.
 * The window holds the oldest sample first. */
#include "mhe_vs_ekf_gate.h"

struct MHE_VS_EKF_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int n;                                          /* samples in the window (1..NE+1) */
    int started;
    int prepared;                                   /* window advanced, awaiting feedback() */
    int linearised;                                 /* its linearisation and forward pass current */
    int samples;                                    /* samples seen since start() */
    int iterations;                                 /* GN iterations per feedback (1 = RTI) */
    int active_bounds;                              /* bounds active in the last solve */
    int last_iterations;
    double odometry_weight[MHE_VS_EKF_WS_NW];             /* W (diagonal) */
    double measurement_weight[MHE_VS_EKF_WS_NY];          /* V (diagonal) */
    double initial_var[MHE_VS_EKF_WS_NX];                 /* the first arrival covariance A^-1 */
    /* the window: iterate (linearisation point) and data */
    double x[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NX];
    double w[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];
    double y[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NY];
    int yvalid[MHE_VS_EKF_WS_NE + 1];                      /* 0: no measurement at that sample */
    int ygated[MHE_VS_EKF_WS_NE + 1];                      /* 1: its measurement failed the gate */
    double rw[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NY];           /* Huber IRLS weights (robust loss only) */
    double odo[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];
    int oheld[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];               /* 1: odometry missing, held (inflated) */
    double odo_last[MHE_VS_EKF_WS_NW];                    /* the last odometry: held when missing */
    int gated, held, reacquired;                    /* counts since init */
    mhe_vs_ekf_gate_state gate;                            /* its state across samples */
    /* the last good iterate and estimate: restored when a step fails or diverges */
    double x_good[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NX];
    double w_good[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];
    double xq_good[MHE_VS_EKF_WS_NX];
    double Pq_good[MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];
    /* arrival cost: prior mean and covariance (A^-1) of the window's first state */
    double xbar[MHE_VS_EKF_WS_NX];
    double P0[MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];
    double h[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NY];            /* h(x_k) of the last linearisation (the
                                                      robust loss reweights from it) */
    /* the active set of the bounds: an iteration starts from the last one's */
    int fixed[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];             /* -1 / +1: held at the lower / upper bound */
#if MHE_VS_EKF_WS_STATE_BOUNDS
    int xfixed[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NX];        /* states: -1 / +1 held at a bound */
#endif
    double penalty;
    double merit_here;   /* the merit at the iterate with this penalty (HUGE_VAL: not known) */
    double model_cost_head;                         /* innovation terms of all but the newest */
    double model_cost;                              /* GN model cost at the step */
    double step_norm;
    /* the result: x_q and its covariance (the GN system's inverse block at stage q) */
    double xq[MHE_VS_EKF_WS_NX];
    double Pq[MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];
    double preparation_time, feedback_time;         /* seconds spent in the last calls */
    /* ---- From F on: scratch of one call (the linearisation, the stage-wise solve, the line
     * search), current while `linearised` says so. An estimator keeps what precedes F for
     * each heading hypothesis and shares the rest (mhe_vs_ekf_estimator_workspace.inc). */
    double F[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];
    double G[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NW];
    double d[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NX];              /* f(x_k, w_k) - x_{k+1} */
    double H[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NY * MHE_VS_EKF_WS_NX];
    /* stage-wise solve: filter means/covariances (of the GN step), smoother gains */
    double qd[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];             /* W^-1 diagonal, 0 where a bound is fixed */
    double m[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];              /* prior mean of the speed step */
#if MHE_VS_EKF_WS_STATE_BOUNDS
    double Kb[MHE_VS_EKF_WS_NX][MHE_VS_EKF_WS_NX];             /* gains of the newest sample's held states */
#endif
    double xp[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NX];
    double xf[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NX];
    /* the predicted and filtered covariances of the sample the forward pass is at (each used
     * there only), after it the newest sample's */
    double Pp[MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];
    double Pf[MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];
    double C[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];  /* RTS gains of the states */
    double L[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW * MHE_VS_EKF_WS_NX];  /* RTS gains of the speeds */
    double Lp[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX]; /* Cholesky factors of the predicted covariances */
    double K[MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NY];             /* Kalman gain of the newest sample */
    double S[MHE_VS_EKF_WS_NY * MHE_VS_EKF_WS_NY];             /* its innovation covariance (Cholesky factor) */
    double dx[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NX];
    double dw[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];
    double x_save[MHE_VS_EKF_WS_NE + 1][MHE_VS_EKF_WS_NX];     /* iterated mode's line search */
    double w_save[MHE_VS_EKF_WS_NE][MHE_VS_EKF_WS_NW];
};

#undef MHE_VS_EKF_WS_TYPE
#undef MHE_VS_EKF_WS_NX
#undef MHE_VS_EKF_WS_NY
#undef MHE_VS_EKF_WS_NW
#undef MHE_VS_EKF_WS_NE
#undef MHE_VS_EKF_WS_STATE_BOUNDS
