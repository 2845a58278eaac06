/* A robot's estimator workspace (its MHE hypotheses and its EKF), for the parameters the
 * including header defines:
 *   PAPER_SIM_CASE2_WS_TYPE        the struct's tag (a typedef of the same name must exist)
 *   PAPER_SIM_CASE2_WS_MHE, PAPER_SIM_CASE2_WS_EKF  the robot's MHE and EKF workspace types
 *   PAPER_SIM_CASE2_WS_NX          states;  PAPER_SIM_CASE2_WS_HYPOTHESES  heading hypotheses at the start
 *   PAPER_SIM_CASE2_WS_NXI         observer speeds
 * Included once per robot by its generated header; the parameters are undefined at the end. */
#include <stddef.h>

/* doubles that hold an MHE's fields before F: what lasts from one call to the next */
#define PAPER_SIM_CASE2_WS_KEPT ((offsetof(PAPER_SIM_CASE2_WS_MHE, F) + sizeof(double) - 1) / sizeof(double))

struct PAPER_SIM_CASE2_WS_TYPE {
    /* One MHE per hypothesis and a spare for restarts, HYPOTHESES + 1, worked on one at a time:
     * the resident one whole in mhe, the others' lasting state in kept[] (one call's scratch,
     * the rest of an MHE, is shared; mhe_of) */
    PAPER_SIM_CASE2_WS_MHE mhe;
    double kept[PAPER_SIM_CASE2_WS_HYPOTHESES][PAPER_SIM_CASE2_WS_KEPT];
    int resident;                        /* the MHE in mhe */
    int home[PAPER_SIM_CASE2_WS_HYPOTHESES + 1];     /* the kept[] of each other one */
    PAPER_SIM_CASE2_WS_EKF ekf;
    int ready;                 /* READY_MAGIC once init ran: a zeroed workspace is refused */
    int kind;                  /* PAPER_SIM_CASE2_ESTIMATE_MHE or PAPER_SIM_CASE2_ESTIMATE_EKF */
    int started;
    int live;                  /* hypotheses solved side by side (1 after the reduction) */
    int slot[PAPER_SIM_CASE2_WS_HYPOTHESES + 1];   /* the mhe[] of hypothesis h; slot[live] is the spare */
    double heading[PAPER_SIM_CASE2_WS_HYPOTHESES]; /* the heading each live hypothesis started from */
    int samples;               /* samples since the start */
    int best;                  /* the hypothesis reported */
    int status;                /* of the last call */
    int reductions;            /* times the hypotheses were reduced to one */
    int gated, held;           /* measurements gated, samples of held odometry, since init */
    int reacquired;            /* feedbacks that started an MHE or the EKF again from y */
    int phase;                 /* hypotheses, their convergence, restarts, a single MHE */
    int task;                  /* the hypothesis converging, or the restart in work */
    int task_iterations;       /* Gauss-Newton iterations spent on the current task */
    int budget;                /* of those, at most this many a sample */
    int reduction_iterations;  /* ... on the reduction in all */
    int sample_iterations;     /* the single MHE's beyond its real-time ones, in all */
    int failed[PAPER_SIM_CASE2_WS_HYPOTHESES + 1];  /* a live hypothesis that failed (cost infinite) */
    double cost;               /* the reported hypothesis' cost */
    double x[PAPER_SIM_CASE2_WS_NX];       /* the estimate and its covariance */
    double P[PAPER_SIM_CASE2_WS_NX * PAPER_SIM_CASE2_WS_NX];
    double x_kept[PAPER_SIM_CASE2_WS_NX], P_kept[PAPER_SIM_CASE2_WS_NX * PAPER_SIM_CASE2_WS_NX];   /* the last published */
    double feedback_time, preparation_time;   /* seconds spent in the last calls */
    /* the measurement last taken, to tell a plausible one from a jump (plausible()) */
    double last_position[3];   /* its position (eq. 14), moved since with the observer's odometry */
    double last_range;
    int confirmed;             /* a later measurement agreed with the start's (plausible()) */
    double travel;             /* m: the most the robot moved since it (its speeds' integral) */
    double spread2;            /* m^2: the variance the linear speeds' noise added since it */
    double turn_spread2;       /* m^2: across the line of sight, the observer's turn noise's */
    /* the sigmas the jump gate assumes: those set_noise was last given (init: the spec's) */
    double speed_sigma;        /* m/s: the robot's linear speeds' odometry noise together */
    double observer_speed_sigma, observer_turn_sigma;   /* m/s, rad/s: the observer's */
    double range_sigma, angle_sigma;   /* the largest of the angles' */
    double xi_last[PAPER_SIM_CASE2_WS_NXI];   /* the observer's odometry of the last sample given */
};

#undef PAPER_SIM_CASE2_WS_TYPE
#undef PAPER_SIM_CASE2_WS_MHE
#undef PAPER_SIM_CASE2_WS_EKF
#undef PAPER_SIM_CASE2_WS_NX
#undef PAPER_SIM_CASE2_WS_HYPOTHESES
#undef PAPER_SIM_CASE2_WS_NXI
#undef PAPER_SIM_CASE2_WS_KEPT
