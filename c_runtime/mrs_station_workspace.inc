/* The station's own state (besides its robots' estimators and its NMPC), for the dimensions the
 * including header defines:
 *   MRS_WS_TYPE     the struct's tag
 *   MRS_WS_M, MRS_WS_NX, MRS_WS_NU   robots, the team's states, the most speeds of a robot
 *   MRS_WS_MNU      the NMPC's team controls (each robot's own speeds)
 *   MRS_WS_NCS      collision rows per stage
 * Included once by the station's generated header; the parameters are undefined at the end. */
struct MRS_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int estimate;              /* MRS_ESTIMATE_* */
    int control;               /* MRS_CONTROL_* */
    int planned;               /* the NMPC has a plan */
    int replan_pending;        /* a heading jumped: the prepare makes a new plan */
    int stepped;               /* a step was made (at core.t): the next must be later */
    double t;                  /* time of the last step */
    double x[MRS_WS_M * MRS_WS_NX];              /* the team's estimate */
    double P[MRS_WS_M * MRS_WS_NX * MRS_WS_NX];  /* each robot's covariance */
    int has_covariance;        /* P belongs to x (estimators, or given with external states) */
    double u[MRS_WS_M * MRS_WS_NU];              /* the commands of the last step */
    double un[MRS_WS_MNU];                       /* ... as the NMPC's team controls */
    double row_distance[MRS_WS_NCS + 1];         /* distances the collision rows keep */
    double plan[MRS_WS_M * MRS_WS_NX];           /* scratch: the plan's predicted state */
    double need[MRS_WS_M];     /* each robot's own margin: margin_sigmas of its deviation along
                                * its rows (infinite for a covariance that is not finite) */
    int still[MRS_WS_M];       /* held still: its margin is more than max_margin (degraded) */
    /* settings */
    double margin_sigmas;      /* standard deviations of an estimated distance kept in addition */
    double max_margin;         /* m: a robot that needs more is held still (degraded) */
    double replan_heading_jump;   /* rad: a heading this far from the plan's restarts it */
    /* the last step's statuses and counters since init */
    int estimator_status[MRS_WS_M];
    int control_status;
    int prepare_status;
    int replans;
    int turn_restarts;         /* robots' plans replaced by a turn (restart_turns) */
    int control_failures;
    int estimator_failures;
    int degraded_samples;      /* samples with some robot held still */
    int still_samples[MRS_WS_M];   /* ... per robot */
    int capped_samples;        /* samples whose NMPC feedback the budget's cap ended */
    int capped_run;            /* ... in a row, up to the last step */
    int longest_capped_run;
    /* seconds spent: in the last step and prepare, and in their parts */
    double step_time, prepare_time;
    double estimator_feedback_time[MRS_WS_M], estimator_preparation_time[MRS_WS_M];
    double control_time;       /* the NMPC's feedback, with any replan's initialise + preparation */
    double nmpc_preparation_time;   /* shift, margins, preparation */
};

#undef MRS_WS_TYPE
#undef MRS_WS_M
#undef MRS_WS_NX
#undef MRS_WS_NU
#undef MRS_WS_MNU
#undef MRS_WS_NCS

/* The lost-robot policy's state (mrs_station_lost.inc), for the dimensions the including header
 * defines: MRS_WS_LOST_TYPE the struct's tag; MRS_WS_LOST_M robots, MRS_WS_LOST_NU the most
 * speeds of a robot, MRS_WS_LOST_NY the most measurements, MRS_WS_LOST_NXI observer speeds. */
struct MRS_WS_LOST_TYPE {
    int lost_after;            /* samples unheard before a robot is lost (0: never) */
    int heard[MRS_WS_LOST_M];  /* last_heard holds a stamp (or the first step's time) */
    double last_heard[MRS_WS_LOST_M];   /* team s: the newest stamp heard from each robot */
    int lost[MRS_WS_LOST_M];
    int episodes[MRS_WS_LOST_M];        /* losses since init */
    double changed_at[MRS_WS_LOST_M];   /* the step at which it was last lost or found */
    /* the noise each robot's estimator assumes when not lost (own speeds, then the observer's) */
    double odometry_sigma[MRS_WS_LOST_M][MRS_WS_LOST_NU + MRS_WS_LOST_NXI];
    double measurement_sigma[MRS_WS_LOST_M][MRS_WS_LOST_NY];
    int has_observer;          /* the newest observer odometry, of any age */
    double observer_t;
    double observer[MRS_WS_LOST_NXI];
    /* the odometry rows of a sample when something stands in */
    double u[MRS_WS_LOST_M * MRS_WS_LOST_NU];
    double xi[MRS_WS_LOST_M * MRS_WS_LOST_NXI];
    int valid[MRS_WS_LOST_M];
};

#undef MRS_WS_LOST_TYPE
#undef MRS_WS_LOST_M
#undef MRS_WS_LOST_NU
#undef MRS_WS_LOST_NY
#undef MRS_WS_LOST_NXI
