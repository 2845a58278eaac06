/* The station's own state (besides its robots' estimators and its NMPC), for the dimensions the
 * including header defines:
 *   FOUR_TURNING_WS_TYPE     the struct's tag
 *   FOUR_TURNING_WS_M, FOUR_TURNING_WS_NX, FOUR_TURNING_WS_NU   robots, the team's states, the most speeds of a robot
 *   FOUR_TURNING_WS_MNU      the NMPC's team controls (each robot's own speeds)
 *   FOUR_TURNING_WS_NCS      collision rows per stage
 * Included once by the station's generated header; the parameters are undefined at the end. */
struct FOUR_TURNING_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int estimate;              /* FOUR_TURNING_ESTIMATE_* */
    int control;               /* FOUR_TURNING_CONTROL_* */
    int planned;               /* the NMPC has a plan */
    int replan_pending;        /* a heading jumped: the prepare makes a new plan */
    int stepped;               /* a step was made (at core.t): the next must be later */
    double t;                  /* time of the last step */
    double x[FOUR_TURNING_WS_M * FOUR_TURNING_WS_NX];              /* the team's estimate */
    double P[FOUR_TURNING_WS_M * FOUR_TURNING_WS_NX * FOUR_TURNING_WS_NX];  /* each robot's covariance */
    int has_covariance;        /* P belongs to x (estimators, or given with external states) */
    double u[FOUR_TURNING_WS_M * FOUR_TURNING_WS_NU];              /* the commands of the last step */
    double un[FOUR_TURNING_WS_MNU];                       /* ... as the NMPC's team controls */
    double row_distance[FOUR_TURNING_WS_NCS + 1];         /* distances the collision rows keep */
    double plan[FOUR_TURNING_WS_M * FOUR_TURNING_WS_NX];           /* scratch: the plan's predicted state */
    double need[FOUR_TURNING_WS_M];     /* each robot's own margin: margin_sigmas of its deviation along
                                * its rows (infinite for a covariance that is not finite) */
    int still[FOUR_TURNING_WS_M];       /* held still: its margin is more than max_margin (degraded) */
    /* settings */
    double margin_sigmas;      /* standard deviations of an estimated distance kept in addition */
    double max_margin;         /* m: a robot that needs more is held still (degraded) */
    double replan_heading_jump;   /* rad: a heading this far from the plan's restarts it */
    /* the last step's statuses and counters since init */
    int estimator_status[FOUR_TURNING_WS_M];
    int control_status;
    int prepare_status;
    int replans;
    int turn_restarts;         /* robots' plans replaced by a turn (restart_turns) */
    int control_failures;
    int estimator_failures;
    int degraded_samples;      /* samples with some robot held still */
    int still_samples[FOUR_TURNING_WS_M];   /* ... per robot */
    int capped_samples;        /* samples whose NMPC feedback the budget's cap ended */
    int capped_run;            /* ... in a row, up to the last step */
    int longest_capped_run;
    /* seconds spent: in the last step and prepare, and in their parts */
    double step_time, prepare_time;
    double estimator_feedback_time[FOUR_TURNING_WS_M], estimator_preparation_time[FOUR_TURNING_WS_M];
    double control_time;       /* the NMPC's feedback, with any replan's initialise + preparation */
    double nmpc_preparation_time;   /* shift, margins, preparation */
};

#undef FOUR_TURNING_WS_TYPE
#undef FOUR_TURNING_WS_M
#undef FOUR_TURNING_WS_NX
#undef FOUR_TURNING_WS_NU
#undef FOUR_TURNING_WS_MNU
#undef FOUR_TURNING_WS_NCS

/* The lost-robot policy's state (four_turning_station_lost.inc), for the dimensions the including header
 * defines: FOUR_TURNING_WS_LOST_TYPE the struct's tag; FOUR_TURNING_WS_LOST_M robots, FOUR_TURNING_WS_LOST_NU the most
 * speeds of a robot, FOUR_TURNING_WS_LOST_NY the most measurements, FOUR_TURNING_WS_LOST_NXI observer speeds. */
struct FOUR_TURNING_WS_LOST_TYPE {
    int lost_after;            /* samples unheard before a robot is lost (0: never) */
    int heard[FOUR_TURNING_WS_LOST_M];  /* last_heard holds a stamp (or the first step's time) */
    double last_heard[FOUR_TURNING_WS_LOST_M];   /* team s: the newest stamp heard from each robot */
    int lost[FOUR_TURNING_WS_LOST_M];
    int episodes[FOUR_TURNING_WS_LOST_M];        /* losses since init */
    double changed_at[FOUR_TURNING_WS_LOST_M];   /* the step at which it was last lost or found */
    /* the noise each robot's estimator assumes when not lost (own speeds, then the observer's) */
    double odometry_sigma[FOUR_TURNING_WS_LOST_M][FOUR_TURNING_WS_LOST_NU + FOUR_TURNING_WS_LOST_NXI];
    double measurement_sigma[FOUR_TURNING_WS_LOST_M][FOUR_TURNING_WS_LOST_NY];
    int has_observer;          /* the newest observer odometry, of any age */
    double observer_t;
    double observer[FOUR_TURNING_WS_LOST_NXI];
    /* the odometry rows of a sample when something stands in */
    double u[FOUR_TURNING_WS_LOST_M * FOUR_TURNING_WS_LOST_NU];
    double xi[FOUR_TURNING_WS_LOST_M * FOUR_TURNING_WS_LOST_NXI];
    int valid[FOUR_TURNING_WS_LOST_M];
};

#undef FOUR_TURNING_WS_LOST_TYPE
#undef FOUR_TURNING_WS_LOST_M
#undef FOUR_TURNING_WS_LOST_NU
#undef FOUR_TURNING_WS_LOST_NY
#undef FOUR_TURNING_WS_LOST_NXI
