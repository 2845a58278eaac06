/* The EKF's workspace struct, for the dimensions the including header defines:
 *   MHE_VS_EKF_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   MHE_VS_EKF_WS_NX, MHE_VS_EKF_WS_NY, MHE_VS_EKF_WS_NW  states, measurements, odometry (robot's + observer's)
 * Included once per robot by its generated header; the parameters are undefined at the end. */
#include "mhe_vs_ekf_gate.h"

struct MHE_VS_EKF_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    double x[MHE_VS_EKF_WS_NX];                  /* estimate */
    double P[MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];     /* its covariance, row-major */
    double odometry_var[MHE_VS_EKF_WS_NW];       /* odometry variances: robot speeds, then observer's */
    double measurement_var[MHE_VS_EKF_WS_NY];
    double initial_var[MHE_VS_EKF_WS_NX];        /* covariance the filter starts from (diagonal) */
    double w_last[MHE_VS_EKF_WS_NW];             /* the last odometry used: held when it goes missing */
    int started;                           /* start() or set_state() succeeded */
    int gated;                             /* measurements refused by the gate since init */
    mhe_vs_ekf_gate_state gate;                   /* the innovation gate's state across samples */
    int held;                              /* predictions with held (missing) odometry */
    int reacquired;                        /* updates that started again from the measurement */
    double solve_time;                     /* seconds spent in the last call */
};

#undef MHE_VS_EKF_WS_TYPE
#undef MHE_VS_EKF_WS_NX
#undef MHE_VS_EKF_WS_NY
#undef MHE_VS_EKF_WS_NW
