/* The team NMPC's workspace struct, for the dimensions the including header defines:
 *   TWENTY_CROSSING_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   TWENTY_CROSSING_WS_M, _NX, _NU, _NXI  robots, states, most speeds of a robot, observer speeds
 *   TWENTY_CROSSING_WS_MNU        the team's speeds (sum of the robots' own; team control vectors)
 *   TWENTY_CROSSING_WS_N          horizon (stages);  TWENTY_CROSSING_WS_NCS  collision rows per stage
 *   TWENTY_CROSSING_WS_NS         slacks (soft constraints: one per row of the horizon, else 0)
 *   TWENTY_CROSSING_WS_NB         blocks of the QP Hessian
 *   TWENTY_CROSSING_WS_STRUCTURED 1: the structured QP (twenty_crossing_qp_structured.inc), then also TWENTY_CROSSING_WS_QS (its
 *                     state's type, twenty_crossing_qps_workspace.inc), TWENTY_CROSSING_WS_NR, TWENTY_CROSSING_WS_NW (capacities of
 *                     live rows and working set); 0: the dense one (twenty_crossing_qp_dense.inc)
 * Included once by the generated header; the parameters are undefined at the end.
 * Team vectors are stage-major, robot-major inside a stage; linearisations robot-major, in slots
 * of the most speeds (B, Gam) so that a robot-stage's slot is found without a table. */
#define TWENTY_CROSSING_WS_MNX_ (TWENTY_CROSSING_WS_M * TWENTY_CROSSING_WS_NX)
#define TWENTY_CROSSING_WS_MNU_ TWENTY_CROSSING_WS_MNU
#define TWENTY_CROSSING_WS_NBLK_ (TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NU)   /* most condensed variables of a robot */
#define TWENTY_CROSSING_WS_NV_ (TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_MNU)
#define TWENTY_CROSSING_WS_NQ_ (TWENTY_CROSSING_WS_NV_ + TWENTY_CROSSING_WS_NS)
#define TWENTY_CROSSING_WS_NCA_ (TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NCS > 0 ? TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NCS : 1)
#define TWENTY_CROSSING_WS_RS_ (TWENTY_CROSSING_WS_M * TWENTY_CROSSING_WS_N)   /* robot-stage blocks */
#if TWENTY_CROSSING_WS_STRUCTURED
#define TWENTY_CROSSING_WS_NWS_ TWENTY_CROSSING_WS_NW   /* working set codes at most */
#else
#define TWENTY_CROSSING_WS_NWS_ (2 * TWENTY_CROSSING_WS_NQ_ + TWENTY_CROSSING_WS_NCA_)
#endif

struct TWENTY_CROSSING_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int initialized;           /* 1 once initialize accepted a state */
    /* settings */
    int iterations;            /* Gauss-Newton steps per sample (1 = RTI) */
    double kkt_tolerance;
    /* plan: the linearisation point */
    double t;                  /* time of stage 0 */
    double xbar[(TWENTY_CROSSING_WS_N + 1) * TWENTY_CROSSING_WS_MNX_];
    double ubar[TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_MNU_];
    double sbar[TWENTY_CROSSING_WS_NS + 1];       /* slacks (soft mode) */
    /* data of the horizon */
    double xref[(TWENTY_CROSSING_WS_N + 1) * TWENTY_CROSSING_WS_MNX_];   /* headings continuous along the horizon */
    double hweight[(TWENTY_CROSSING_WS_N + 1) * TWENTY_CROSSING_WS_M];    /* the share of each heading weight kept */
    double uref[TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_MNU_];
    double xi[TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NXI];
    /* linearisation, per robot: [robot][stage] */
    double A[TWENTY_CROSSING_WS_RS_ * TWENTY_CROSSING_WS_NX * TWENTY_CROSSING_WS_NX];
    double B[TWENTY_CROSSING_WS_RS_ * TWENTY_CROSSING_WS_NX * TWENTY_CROSSING_WS_NU];
    double d[TWENTY_CROSSING_WS_RS_ * TWENTY_CROSSING_WS_NX];              /* defects f(x_k, u_k) - x_k+1 */
#if !TWENTY_CROSSING_WS_STRUCTURED
    double Gam[TWENTY_CROSSING_WS_M * TWENTY_CROSSING_WS_N * (TWENTY_CROSSING_WS_N + 1) / 2 * TWENTY_CROSSING_WS_NX * TWENTY_CROSSING_WS_NU];  /* dx_k / du_j,
                                                       * k = 1..N, j < k (packed) */
#endif
    double Phi[TWENTY_CROSSING_WS_RS_ * TWENTY_CROSSING_WS_NX * TWENTY_CROSSING_WS_NX];  /* dx_k / dx_0, k = 1..N */
    double c[TWENTY_CROSSING_WS_RS_ * TWENTY_CROSSING_WS_NX];              /* propagated defects at k = 1..N */
    /* condensed QP */
#if TWENTY_CROSSING_WS_STRUCTURED
    double Wd[TWENTY_CROSSING_WS_RS_ * TWENTY_CROSSING_WS_NX];   /* state weights of stages 1..N (Gauss-Newton) */
#else
    double H[TWENTY_CROSSING_WS_M * TWENTY_CROSSING_WS_NBLK_ * TWENTY_CROSSING_WS_NBLK_ + TWENTY_CROSSING_WS_NS];
#endif
    double g0[TWENTY_CROSSING_WS_NQ_];          /* gradient at dx_0 = 0 */
    double Gx[TWENTY_CROSSING_WS_NV_ * TWENTY_CROSSING_WS_NX];  /* its change per dx_0 of the variable's robot */
#if TWENTY_CROSSING_WS_STRUCTURED
    /* live collision rows (those the controls can bring within their distance), in the QP */
    int row_live[TWENTY_CROSSING_WS_NCA_];     /* row (k - 1)*NCS + s -> live index, or -1 (pruned) */
    int row_id[TWENTY_CROSSING_WS_NR];         /* live index -> row */
    double b0[TWENTY_CROSSING_WS_NR];
    double b[TWENTY_CROSSING_WS_NR];
    double reach[TWENTY_CROSSING_WS_NR];       /* each live row's minimum over the bound box */
    double pos_reach[TWENTY_CROSSING_WS_RS_];  /* m: how far the bound box moves a robot's position at k */
    double shift_dist[TWENTY_CROSSING_WS_M];   /* m: max_k |position part of Phi_k dx_0| (feedback) */
    int wlive[TWENTY_CROSSING_WS_NW];          /* the warm working set in live codes */
    TWENTY_CROSSING_WS_QS qs;
#else
    double Acon[TWENTY_CROSSING_WS_NCA_ * TWENTY_CROSSING_WS_NQ_];
    double b0[TWENTY_CROSSING_WS_NCA_];
    double bxa[TWENTY_CROSSING_WS_NCA_ * TWENTY_CROSSING_WS_NX];  /* right-hand side change per dx_0 of robot a */
    double bxb[TWENTY_CROSSING_WS_NCA_ * TWENTY_CROSSING_WS_NX];  /* ... of robot b */
    double b[TWENTY_CROSSING_WS_NCA_];
    double reach[TWENTY_CROSSING_WS_NCA_];  /* each row's minimum over the bound box (keep_reachable) */
#endif
    double g[TWENTY_CROSSING_WS_NQ_];
    double lb[TWENTY_CROSSING_WS_NQ_];
    double ub[TWENTY_CROSSING_WS_NQ_];
    double dx0[TWENTY_CROSSING_WS_MNX_];
#if TWENTY_CROSSING_WS_STRUCTURED
    int lcode[TWENTY_CROSSING_WS_NW];      /* the last QP's working set (codes as work's, kept as work shifts) */
    double lmul[TWENTY_CROSSING_WS_NW];    /* ... its multipliers */
    int nlam;
#else
    double lam[2 * TWENTY_CROSSING_WS_NQ_ + TWENTY_CROSSING_WS_NCA_];   /* multipliers of the last QP, by code */
#endif
    double y[TWENTY_CROSSING_WS_NQ_];           /* QP variables at the linearisation point (0, slacks) */
    /* scratch of phases that never overlap (twenty_crossing_nmpc_problem.inc's TRIAL_X, TRIAL_U, PDX): a plan to
     * try (a robot's turn candidate in initialize and restart_turns, the converged mode's line
     * search), and a feedback's Phi_k dx_0 per robot and stage (the rows' right-hand sides) */
    union {
        struct {
            double x[(TWENTY_CROSSING_WS_N + 1) * TWENTY_CROSSING_WS_MNX_];
            double u[TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_MNU_];
        } trial;
#if TWENTY_CROSSING_WS_STRUCTURED
        double pdx[TWENTY_CROSSING_WS_RS_ * TWENTY_CROSSING_WS_NX];
#endif
    } scratch;
    double usave[TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_MNU_];      /* best plan of solve() */
    double xsave[(TWENTY_CROSSING_WS_N + 1) * TWENTY_CROSSING_WS_MNX_];
    double ssave[TWENTY_CROSSING_WS_NS + 1];
    int wsave[TWENTY_CROSSING_WS_NWS_];
    double ugood[TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_MNU_];      /* the plan a call started from (guard_plan) */
    double xgood[(TWENTY_CROSSING_WS_N + 1) * TWENTY_CROSSING_WS_MNX_];
    double sgood[TWENTY_CROSSING_WS_NS + 1];
    int work[TWENTY_CROSSING_WS_NWS_];    /* working set for the next QP */
    int nwork;
    int bsz[TWENTY_CROSSING_WS_NB];
    double row_scale[TWENTY_CROSSING_WS_NCS + 1];   /* (spec distance / distance kept)^2 per stage row */
    double u_lo[TWENTY_CROSSING_WS_MNU_], u_hi[TWENTY_CROSSING_WS_MNU_];   /* the speed limits in force (the spec's; 0 for
                                                    * a robot held still, set_still) */
    int qp_cap;                /* active-set changes of one feedback, over its QPs */
    int use_plan;              /* the capped iterate was not safe: the shifted plan */
    int relaxations;           /* QPs solved with relaxed rows, since init */
    int capped;                /* feedbacks the cap ended, since init */
#if !TWENTY_CROSSING_WS_STRUCTURED
    twenty_crossing_qp qp;
    double qp_dwork[TWENTY_CROSSING_QP_DWORK(TWENTY_CROSSING_WS_NQ_, TWENTY_CROSSING_WS_NCA_)];
    int qp_iwork[TWENTY_CROSSING_QP_IWORK(TWENTY_CROSSING_WS_NQ_, TWENTY_CROSSING_WS_NCA_)];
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

#undef TWENTY_CROSSING_WS_MNX_
#undef TWENTY_CROSSING_WS_MNU_
#undef TWENTY_CROSSING_WS_NBLK_
#undef TWENTY_CROSSING_WS_NV_
#undef TWENTY_CROSSING_WS_NQ_
#undef TWENTY_CROSSING_WS_NCA_
#undef TWENTY_CROSSING_WS_RS_
#undef TWENTY_CROSSING_WS_NWS_
#undef TWENTY_CROSSING_WS_TYPE
#undef TWENTY_CROSSING_WS_M
#undef TWENTY_CROSSING_WS_NX
#undef TWENTY_CROSSING_WS_NU
#undef TWENTY_CROSSING_WS_MNU
#undef TWENTY_CROSSING_WS_NXI
#undef TWENTY_CROSSING_WS_N
#undef TWENTY_CROSSING_WS_NCS
#undef TWENTY_CROSSING_WS_NS
#undef TWENTY_CROSSING_WS_NB
#undef TWENTY_CROSSING_WS_STRUCTURED
#undef TWENTY_CROSSING_WS_QS
#undef TWENTY_CROSSING_WS_NR
#undef TWENTY_CROSSING_WS_NW
