/* The team NMPC's workspace struct, for the dimensions the including header defines:
 *   TURNING_OBSERVER_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   TURNING_OBSERVER_WS_M, _NX, _NU, _NXI  robots, states, most speeds of a robot, observer speeds
 *   TURNING_OBSERVER_WS_MNU        the team's speeds (sum of the robots' own; team control vectors)
 *   TURNING_OBSERVER_WS_N          horizon (stages);  TURNING_OBSERVER_WS_NCS  collision rows per stage
 *   TURNING_OBSERVER_WS_NS         slacks (soft constraints: one per row of the horizon, else 0)
 *   TURNING_OBSERVER_WS_NB         blocks of the QP Hessian
 *   TURNING_OBSERVER_WS_STRUCTURED 1: the structured QP (turning_observer_qp_structured.inc), then also TURNING_OBSERVER_WS_QS (its
 *                     state's type, turning_observer_qps_workspace.inc), TURNING_OBSERVER_WS_NR, TURNING_OBSERVER_WS_NW (capacities of
 *                     live rows and working set); 0: the dense one (turning_observer_qp_dense.inc)
 * Included once by the generated header; the parameters are undefined at the end.
 * Team vectors are stage-major, robot-major inside a stage; linearisations robot-major, in slots
 * of the most speeds (B, Gam) so that a robot-stage's slot is found without a table. */
#define TURNING_OBSERVER_WS_MNX_ (TURNING_OBSERVER_WS_M * TURNING_OBSERVER_WS_NX)
#define TURNING_OBSERVER_WS_MNU_ TURNING_OBSERVER_WS_MNU
#define TURNING_OBSERVER_WS_NBLK_ (TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NU)   /* most condensed variables of a robot */
#define TURNING_OBSERVER_WS_NV_ (TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_MNU)
#define TURNING_OBSERVER_WS_NQ_ (TURNING_OBSERVER_WS_NV_ + TURNING_OBSERVER_WS_NS)
#define TURNING_OBSERVER_WS_NCA_ (TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NCS > 0 ? TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NCS : 1)
#define TURNING_OBSERVER_WS_RS_ (TURNING_OBSERVER_WS_M * TURNING_OBSERVER_WS_N)   /* robot-stage blocks */
#if TURNING_OBSERVER_WS_STRUCTURED
#define TURNING_OBSERVER_WS_NWS_ TURNING_OBSERVER_WS_NW   /* working set codes at most */
#else
#define TURNING_OBSERVER_WS_NWS_ (2 * TURNING_OBSERVER_WS_NQ_ + TURNING_OBSERVER_WS_NCA_)
#endif

struct TURNING_OBSERVER_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int initialized;           /* 1 once initialize accepted a state */
    /* settings */
    int iterations;            /* Gauss-Newton steps per sample (1 = RTI) */
    double kkt_tolerance;
    /* plan: the linearisation point */
    double t;                  /* time of stage 0 */
    double xbar[(TURNING_OBSERVER_WS_N + 1) * TURNING_OBSERVER_WS_MNX_];
    double ubar[TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_MNU_];
    double sbar[TURNING_OBSERVER_WS_NS + 1];       /* slacks (soft mode) */
    /* data of the horizon */
    double xref[(TURNING_OBSERVER_WS_N + 1) * TURNING_OBSERVER_WS_MNX_];   /* headings continuous along the horizon */
    double hweight[(TURNING_OBSERVER_WS_N + 1) * TURNING_OBSERVER_WS_M];    /* the share of each heading weight kept */
    double uref[TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_MNU_];
    double xi[TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NXI];
    /* linearisation, per robot: [robot][stage] */
    double A[TURNING_OBSERVER_WS_RS_ * TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];
    double B[TURNING_OBSERVER_WS_RS_ * TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NU];
    double d[TURNING_OBSERVER_WS_RS_ * TURNING_OBSERVER_WS_NX];              /* defects f(x_k, u_k) - x_k+1 */
#if !TURNING_OBSERVER_WS_STRUCTURED
    double Gam[TURNING_OBSERVER_WS_M * TURNING_OBSERVER_WS_N * (TURNING_OBSERVER_WS_N + 1) / 2 * TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NU];  /* dx_k / du_j,
                                                       * k = 1..N, j < k (packed) */
#endif
    double Phi[TURNING_OBSERVER_WS_RS_ * TURNING_OBSERVER_WS_NX * TURNING_OBSERVER_WS_NX];  /* dx_k / dx_0, k = 1..N */
    double c[TURNING_OBSERVER_WS_RS_ * TURNING_OBSERVER_WS_NX];              /* propagated defects at k = 1..N */
    /* condensed QP */
#if TURNING_OBSERVER_WS_STRUCTURED
    double Wd[TURNING_OBSERVER_WS_RS_ * TURNING_OBSERVER_WS_NX];   /* state weights of stages 1..N (Gauss-Newton) */
#else
    double H[TURNING_OBSERVER_WS_M * TURNING_OBSERVER_WS_NBLK_ * TURNING_OBSERVER_WS_NBLK_ + TURNING_OBSERVER_WS_NS];
#endif
    double g0[TURNING_OBSERVER_WS_NQ_];          /* gradient at dx_0 = 0 */
    double Gx[TURNING_OBSERVER_WS_NV_ * TURNING_OBSERVER_WS_NX];  /* its change per dx_0 of the variable's robot */
#if TURNING_OBSERVER_WS_STRUCTURED
    /* live collision rows (those the controls can bring within their distance), in the QP */
    int row_live[TURNING_OBSERVER_WS_NCA_];     /* row (k - 1)*NCS + s -> live index, or -1 (pruned) */
    int row_id[TURNING_OBSERVER_WS_NR];         /* live index -> row */
    double b0[TURNING_OBSERVER_WS_NR];
    double b[TURNING_OBSERVER_WS_NR];
    double reach[TURNING_OBSERVER_WS_NR];       /* each live row's minimum over the bound box */
    double pos_reach[TURNING_OBSERVER_WS_RS_];  /* m: how far the bound box moves a robot's position at k */
    double shift_dist[TURNING_OBSERVER_WS_M];   /* m: max_k |position part of Phi_k dx_0| (feedback) */
    int wlive[TURNING_OBSERVER_WS_NW];          /* the warm working set in live codes */
    TURNING_OBSERVER_WS_QS qs;
#else
    double Acon[TURNING_OBSERVER_WS_NCA_ * TURNING_OBSERVER_WS_NQ_];
    double b0[TURNING_OBSERVER_WS_NCA_];
    double bxa[TURNING_OBSERVER_WS_NCA_ * TURNING_OBSERVER_WS_NX];  /* right-hand side change per dx_0 of robot a */
    double bxb[TURNING_OBSERVER_WS_NCA_ * TURNING_OBSERVER_WS_NX];  /* ... of robot b */
    double b[TURNING_OBSERVER_WS_NCA_];
    double reach[TURNING_OBSERVER_WS_NCA_];  /* each row's minimum over the bound box (keep_reachable) */
#endif
    double g[TURNING_OBSERVER_WS_NQ_];
    double lb[TURNING_OBSERVER_WS_NQ_];
    double ub[TURNING_OBSERVER_WS_NQ_];
    double dx0[TURNING_OBSERVER_WS_MNX_];
#if TURNING_OBSERVER_WS_STRUCTURED
    int lcode[TURNING_OBSERVER_WS_NW];      /* the last QP's working set (codes as work's, kept as work shifts) */
    double lmul[TURNING_OBSERVER_WS_NW];    /* ... its multipliers */
    int nlam;
#else
    double lam[2 * TURNING_OBSERVER_WS_NQ_ + TURNING_OBSERVER_WS_NCA_];   /* multipliers of the last QP, by code */
#endif
    double y[TURNING_OBSERVER_WS_NQ_];           /* QP variables at the linearisation point (0, slacks) */
    /* scratch of phases that never overlap (turning_observer_nmpc_problem.inc's TRIAL_X, TRIAL_U, PDX): a plan to
     * try (a robot's turn candidate in initialize and restart_turns, the converged mode's line
     * search), and a feedback's Phi_k dx_0 per robot and stage (the rows' right-hand sides) */
    union {
        struct {
            double x[(TURNING_OBSERVER_WS_N + 1) * TURNING_OBSERVER_WS_MNX_];
            double u[TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_MNU_];
        } trial;
#if TURNING_OBSERVER_WS_STRUCTURED
        double pdx[TURNING_OBSERVER_WS_RS_ * TURNING_OBSERVER_WS_NX];
#endif
    } scratch;
    double usave[TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_MNU_];      /* best plan of solve() */
    double xsave[(TURNING_OBSERVER_WS_N + 1) * TURNING_OBSERVER_WS_MNX_];
    double ssave[TURNING_OBSERVER_WS_NS + 1];
    int wsave[TURNING_OBSERVER_WS_NWS_];
    double ugood[TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_MNU_];      /* the plan a call started from (guard_plan) */
    double xgood[(TURNING_OBSERVER_WS_N + 1) * TURNING_OBSERVER_WS_MNX_];
    double sgood[TURNING_OBSERVER_WS_NS + 1];
    int work[TURNING_OBSERVER_WS_NWS_];    /* working set for the next QP */
    int nwork;
    int bsz[TURNING_OBSERVER_WS_NB];
    double row_scale[TURNING_OBSERVER_WS_NCS + 1];   /* (spec distance / distance kept)^2 per stage row */
    double u_lo[TURNING_OBSERVER_WS_MNU_], u_hi[TURNING_OBSERVER_WS_MNU_];   /* the speed limits in force (the spec's; 0 for
                                                    * a robot held still, set_still) */
    int qp_cap;                /* active-set changes of one feedback, over its QPs */
    int use_plan;              /* the capped iterate was not safe: the shifted plan */
    int relaxations;           /* QPs solved with relaxed rows, since init */
    int capped;                /* feedbacks the cap ended, since init */
#if !TURNING_OBSERVER_WS_STRUCTURED
    turning_observer_qp qp;
    double qp_dwork[TURNING_OBSERVER_QP_DWORK(TURNING_OBSERVER_WS_NQ_, TURNING_OBSERVER_WS_NCA_)];
    int qp_iwork[TURNING_OBSERVER_QP_IWORK(TURNING_OBSERVER_WS_NQ_, TURNING_OBSERVER_WS_NCA_)];
#endif
    /* results */
    int stats_valid;           /* cost and kkt belong to the current plan */
    int prepared;              /* 1: a preparation since the plan or its data last changed */
    int preparation_status;    /* ... its status (a feedback returns a failed one) */
    int status;
    int gn_iterations;
    int qp_iterations;
    double cost;
    double kkt;
    double preparation_time;   /* seconds */
    double feedback_time;
};

#undef TURNING_OBSERVER_WS_MNX_
#undef TURNING_OBSERVER_WS_MNU_
#undef TURNING_OBSERVER_WS_NBLK_
#undef TURNING_OBSERVER_WS_NV_
#undef TURNING_OBSERVER_WS_NQ_
#undef TURNING_OBSERVER_WS_NCA_
#undef TURNING_OBSERVER_WS_RS_
#undef TURNING_OBSERVER_WS_NWS_
#undef TURNING_OBSERVER_WS_TYPE
#undef TURNING_OBSERVER_WS_M
#undef TURNING_OBSERVER_WS_NX
#undef TURNING_OBSERVER_WS_NU
#undef TURNING_OBSERVER_WS_MNU
#undef TURNING_OBSERVER_WS_NXI
#undef TURNING_OBSERVER_WS_N
#undef TURNING_OBSERVER_WS_NCS
#undef TURNING_OBSERVER_WS_NS
#undef TURNING_OBSERVER_WS_NB
#undef TURNING_OBSERVER_WS_STRUCTURED
#undef TURNING_OBSERVER_WS_QS
#undef TURNING_OBSERVER_WS_NR
#undef TURNING_OBSERVER_WS_NW
