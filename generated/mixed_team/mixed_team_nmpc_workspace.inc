/* The team NMPC's workspace struct, for the dimensions the including header defines:
 *   MIXED_TEAM_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   MIXED_TEAM_WS_M, _NX, _NU, _NXI  robots, states, most speeds of a robot, observer speeds
 *   MIXED_TEAM_WS_MNU        the team's speeds (sum of the robots' own; team control vectors)
 *   MIXED_TEAM_WS_N          horizon (stages);  MIXED_TEAM_WS_NCS  collision rows per stage
 *   MIXED_TEAM_WS_NS         slacks (soft constraints: one per row of the horizon, else 0)
 *   MIXED_TEAM_WS_NB         blocks of the QP Hessian
 *   MIXED_TEAM_WS_STRUCTURED 1: the structured QP (mixed_team_qp_structured.inc), then also MIXED_TEAM_WS_QS (its
 *                     state's type, mixed_team_qps_workspace.inc), MIXED_TEAM_WS_NR, MIXED_TEAM_WS_NW (capacities of
 *                     live rows and working set); 0: the dense one (mixed_team_qp_dense.inc)
 * Included once by the generated header; the parameters are undefined at the end.
 * Team vectors are stage-major, robot-major inside a stage; linearisations robot-major, in slots
 * of the most speeds (B, Gam) so that a robot-stage's slot is found without a table. */
#define MIXED_TEAM_WS_MNX_ (MIXED_TEAM_WS_M * MIXED_TEAM_WS_NX)
#define MIXED_TEAM_WS_MNU_ MIXED_TEAM_WS_MNU
#define MIXED_TEAM_WS_NBLK_ (MIXED_TEAM_WS_N * MIXED_TEAM_WS_NU)   /* most condensed variables of a robot */
#define MIXED_TEAM_WS_NV_ (MIXED_TEAM_WS_N * MIXED_TEAM_WS_MNU)
#define MIXED_TEAM_WS_NQ_ (MIXED_TEAM_WS_NV_ + MIXED_TEAM_WS_NS)
#define MIXED_TEAM_WS_NCA_ (MIXED_TEAM_WS_N * MIXED_TEAM_WS_NCS > 0 ? MIXED_TEAM_WS_N * MIXED_TEAM_WS_NCS : 1)
#define MIXED_TEAM_WS_RS_ (MIXED_TEAM_WS_M * MIXED_TEAM_WS_N)   /* robot-stage blocks */
#if MIXED_TEAM_WS_STRUCTURED
#define MIXED_TEAM_WS_NWS_ MIXED_TEAM_WS_NW   /* working set codes at most */
#else
#define MIXED_TEAM_WS_NWS_ (2 * MIXED_TEAM_WS_NQ_ + MIXED_TEAM_WS_NCA_)
#endif

struct MIXED_TEAM_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int initialized;           /* 1 once initialize accepted a state */
    /* settings */
    int iterations;            /* Gauss-Newton steps per sample (1 = RTI) */
    double kkt_tolerance;
    /* plan: the linearisation point */
    double t;                  /* time of stage 0 */
    double xbar[(MIXED_TEAM_WS_N + 1) * MIXED_TEAM_WS_MNX_];
    double ubar[MIXED_TEAM_WS_N * MIXED_TEAM_WS_MNU_];
    double sbar[MIXED_TEAM_WS_NS + 1];       /* slacks (soft mode) */
    /* data of the horizon */
    double xref[(MIXED_TEAM_WS_N + 1) * MIXED_TEAM_WS_MNX_];   /* headings continuous along the horizon */
    double hweight[(MIXED_TEAM_WS_N + 1) * MIXED_TEAM_WS_M];    /* the share of each heading weight kept */
    double uref[MIXED_TEAM_WS_N * MIXED_TEAM_WS_MNU_];
    double xi[MIXED_TEAM_WS_N * MIXED_TEAM_WS_NXI];
    /* linearisation, per robot: [robot][stage] */
    double A[MIXED_TEAM_WS_RS_ * MIXED_TEAM_WS_NX * MIXED_TEAM_WS_NX];
    double B[MIXED_TEAM_WS_RS_ * MIXED_TEAM_WS_NX * MIXED_TEAM_WS_NU];
    double d[MIXED_TEAM_WS_RS_ * MIXED_TEAM_WS_NX];              /* defects f(x_k, u_k) - x_k+1 */
#if !MIXED_TEAM_WS_STRUCTURED
    double Gam[MIXED_TEAM_WS_M * MIXED_TEAM_WS_N * (MIXED_TEAM_WS_N + 1) / 2 * MIXED_TEAM_WS_NX * MIXED_TEAM_WS_NU];  /* dx_k / du_j,
                                                       * k = 1..N, j < k (packed) */
#endif
    double Phi[MIXED_TEAM_WS_RS_ * MIXED_TEAM_WS_NX * MIXED_TEAM_WS_NX];  /* dx_k / dx_0, k = 1..N */
    double c[MIXED_TEAM_WS_RS_ * MIXED_TEAM_WS_NX];              /* propagated defects at k = 1..N */
    /* condensed QP */
#if MIXED_TEAM_WS_STRUCTURED
    double Wd[MIXED_TEAM_WS_RS_ * MIXED_TEAM_WS_NX];   /* state weights of stages 1..N (Gauss-Newton) */
#else
    double H[MIXED_TEAM_WS_M * MIXED_TEAM_WS_NBLK_ * MIXED_TEAM_WS_NBLK_ + MIXED_TEAM_WS_NS];
#endif
    double g0[MIXED_TEAM_WS_NQ_];          /* gradient at dx_0 = 0 */
    double Gx[MIXED_TEAM_WS_NV_ * MIXED_TEAM_WS_NX];  /* its change per dx_0 of the variable's robot */
#if MIXED_TEAM_WS_STRUCTURED
    /* live collision rows (those the controls can bring within their distance), in the QP */
    int row_live[MIXED_TEAM_WS_NCA_];     /* row (k - 1)*NCS + s -> live index, or -1 (pruned) */
    int row_id[MIXED_TEAM_WS_NR];         /* live index -> row */
    double b0[MIXED_TEAM_WS_NR];
    double b[MIXED_TEAM_WS_NR];
    double reach[MIXED_TEAM_WS_NR];       /* each live row's minimum over the bound box */
    double pos_reach[MIXED_TEAM_WS_RS_];  /* m: how far the bound box moves a robot's position at k */
    double shift_dist[MIXED_TEAM_WS_M];   /* m: max_k |position part of Phi_k dx_0| (feedback) */
    int wlive[MIXED_TEAM_WS_NW];          /* the warm working set in live codes */
    MIXED_TEAM_WS_QS qs;
#else
    double Acon[MIXED_TEAM_WS_NCA_ * MIXED_TEAM_WS_NQ_];
    double b0[MIXED_TEAM_WS_NCA_];
    double bxa[MIXED_TEAM_WS_NCA_ * MIXED_TEAM_WS_NX];  /* right-hand side change per dx_0 of robot a */
    double bxb[MIXED_TEAM_WS_NCA_ * MIXED_TEAM_WS_NX];  /* ... of robot b */
    double b[MIXED_TEAM_WS_NCA_];
    double reach[MIXED_TEAM_WS_NCA_];  /* each row's minimum over the bound box (keep_reachable) */
#endif
    double g[MIXED_TEAM_WS_NQ_];
    double lb[MIXED_TEAM_WS_NQ_];
    double ub[MIXED_TEAM_WS_NQ_];
    double dx0[MIXED_TEAM_WS_MNX_];
#if MIXED_TEAM_WS_STRUCTURED
    int lcode[MIXED_TEAM_WS_NW];      /* the last QP's working set (codes as work's, kept as work shifts) */
    double lmul[MIXED_TEAM_WS_NW];    /* ... its multipliers */
    int nlam;
#else
    double lam[2 * MIXED_TEAM_WS_NQ_ + MIXED_TEAM_WS_NCA_];   /* multipliers of the last QP, by code */
#endif
    double y[MIXED_TEAM_WS_NQ_];           /* QP variables at the linearisation point (0, slacks) */
    /* scratch of phases that never overlap (mixed_team_nmpc_problem.inc's TRIAL_X, TRIAL_U, PDX): a plan to
     * try (a robot's turn candidate in initialize and restart_turns, the converged mode's line
     * search), and a feedback's Phi_k dx_0 per robot and stage (the rows' right-hand sides) */
    union {
        struct {
            double x[(MIXED_TEAM_WS_N + 1) * MIXED_TEAM_WS_MNX_];
            double u[MIXED_TEAM_WS_N * MIXED_TEAM_WS_MNU_];
        } trial;
#if MIXED_TEAM_WS_STRUCTURED
        double pdx[MIXED_TEAM_WS_RS_ * MIXED_TEAM_WS_NX];
#endif
    } scratch;
    double usave[MIXED_TEAM_WS_N * MIXED_TEAM_WS_MNU_];      /* best plan of solve() */
    double xsave[(MIXED_TEAM_WS_N + 1) * MIXED_TEAM_WS_MNX_];
    double ssave[MIXED_TEAM_WS_NS + 1];
    int wsave[MIXED_TEAM_WS_NWS_];
    double ugood[MIXED_TEAM_WS_N * MIXED_TEAM_WS_MNU_];      /* the plan a call started from (guard_plan) */
    double xgood[(MIXED_TEAM_WS_N + 1) * MIXED_TEAM_WS_MNX_];
    double sgood[MIXED_TEAM_WS_NS + 1];
    int work[MIXED_TEAM_WS_NWS_];    /* working set for the next QP */
    int nwork;
    int bsz[MIXED_TEAM_WS_NB];
    double row_scale[MIXED_TEAM_WS_NCS + 1];   /* (spec distance / distance kept)^2 per stage row */
    double u_lo[MIXED_TEAM_WS_MNU_], u_hi[MIXED_TEAM_WS_MNU_];   /* the speed limits in force (the spec's; 0 for
                                                    * a robot held still, set_still) */
    int qp_cap;                /* active-set changes of one feedback, over its QPs */
    int use_plan;              /* the capped iterate was not safe: the shifted plan */
    int relaxations;           /* QPs solved with relaxed rows, since init */
    int capped;                /* feedbacks the cap ended, since init */
#if !MIXED_TEAM_WS_STRUCTURED
    mixed_team_qp qp;
    double qp_dwork[MIXED_TEAM_QP_DWORK(MIXED_TEAM_WS_NQ_, MIXED_TEAM_WS_NCA_)];
    int qp_iwork[MIXED_TEAM_QP_IWORK(MIXED_TEAM_WS_NQ_, MIXED_TEAM_WS_NCA_)];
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

#undef MIXED_TEAM_WS_MNX_
#undef MIXED_TEAM_WS_MNU_
#undef MIXED_TEAM_WS_NBLK_
#undef MIXED_TEAM_WS_NV_
#undef MIXED_TEAM_WS_NQ_
#undef MIXED_TEAM_WS_NCA_
#undef MIXED_TEAM_WS_RS_
#undef MIXED_TEAM_WS_NWS_
#undef MIXED_TEAM_WS_TYPE
#undef MIXED_TEAM_WS_M
#undef MIXED_TEAM_WS_NX
#undef MIXED_TEAM_WS_NU
#undef MIXED_TEAM_WS_MNU
#undef MIXED_TEAM_WS_NXI
#undef MIXED_TEAM_WS_N
#undef MIXED_TEAM_WS_NCS
#undef MIXED_TEAM_WS_NS
#undef MIXED_TEAM_WS_NB
#undef MIXED_TEAM_WS_STRUCTURED
#undef MIXED_TEAM_WS_QS
#undef MIXED_TEAM_WS_NR
#undef MIXED_TEAM_WS_NW
