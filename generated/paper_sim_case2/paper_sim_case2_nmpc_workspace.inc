/* The team NMPC's workspace struct, for the dimensions the including header defines:
 *   PAPER_SIM_CASE2_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   PAPER_SIM_CASE2_WS_M, _NX, _NU, _NXI  robots, states, most speeds of a robot, observer speeds
 *   PAPER_SIM_CASE2_WS_MNU        the team's speeds (sum of the robots' own; team control vectors)
 *   PAPER_SIM_CASE2_WS_N          horizon (stages);  PAPER_SIM_CASE2_WS_NCS  collision rows per stage
 *   PAPER_SIM_CASE2_WS_NS         slacks (soft constraints: one per row of the horizon, else 0)
 *   PAPER_SIM_CASE2_WS_NB         blocks of the QP Hessian
 *   PAPER_SIM_CASE2_WS_STRUCTURED 1: the structured QP (paper_sim_case2_qp_structured.inc), then also PAPER_SIM_CASE2_WS_QS (its
 *                     state's type, paper_sim_case2_qps_workspace.inc), PAPER_SIM_CASE2_WS_NR, PAPER_SIM_CASE2_WS_NW (capacities of
 *                     live rows and working set); 0: the dense one (paper_sim_case2_qp_dense.inc)
 * Included once by the generated header; the parameters are undefined at the end.
 * Team vectors are stage-major, robot-major inside a stage; linearisations robot-major, in slots
 * of the most speeds (B, Gam) so that a robot-stage's slot is found without a table. */
#define PAPER_SIM_CASE2_WS_MNX_ (PAPER_SIM_CASE2_WS_M * PAPER_SIM_CASE2_WS_NX)
#define PAPER_SIM_CASE2_WS_MNU_ PAPER_SIM_CASE2_WS_MNU
#define PAPER_SIM_CASE2_WS_NBLK_ (PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NU)   /* most condensed variables of a robot */
#define PAPER_SIM_CASE2_WS_NV_ (PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_MNU)
#define PAPER_SIM_CASE2_WS_NQ_ (PAPER_SIM_CASE2_WS_NV_ + PAPER_SIM_CASE2_WS_NS)
#define PAPER_SIM_CASE2_WS_NCA_ (PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NCS > 0 ? PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NCS : 1)
#define PAPER_SIM_CASE2_WS_RS_ (PAPER_SIM_CASE2_WS_M * PAPER_SIM_CASE2_WS_N)   /* robot-stage blocks */
#if PAPER_SIM_CASE2_WS_STRUCTURED
#define PAPER_SIM_CASE2_WS_NWS_ PAPER_SIM_CASE2_WS_NW   /* working set codes at most */
#else
#define PAPER_SIM_CASE2_WS_NWS_ (2 * PAPER_SIM_CASE2_WS_NQ_ + PAPER_SIM_CASE2_WS_NCA_)
#endif

struct PAPER_SIM_CASE2_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int initialized;           /* 1 once initialize accepted a state */
    /* settings */
    int iterations;            /* Gauss-Newton steps per sample (1 = RTI) */
    double kkt_tolerance;
    /* plan: the linearisation point */
    double t;                  /* time of stage 0 */
    double xbar[(PAPER_SIM_CASE2_WS_N + 1) * PAPER_SIM_CASE2_WS_MNX_];
    double ubar[PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_MNU_];
    double sbar[PAPER_SIM_CASE2_WS_NS + 1];       /* slacks (soft mode) */
    /* data of the horizon */
    double xref[(PAPER_SIM_CASE2_WS_N + 1) * PAPER_SIM_CASE2_WS_MNX_];   /* headings continuous along the horizon */
    double hweight[(PAPER_SIM_CASE2_WS_N + 1) * PAPER_SIM_CASE2_WS_M];    /* the share of each heading weight kept */
    double uref[PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_MNU_];
    double xi[PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NXI];
    /* linearisation, per robot: [robot][stage] */
    double A[PAPER_SIM_CASE2_WS_RS_ * PAPER_SIM_CASE2_WS_NX * PAPER_SIM_CASE2_WS_NX];
    double B[PAPER_SIM_CASE2_WS_RS_ * PAPER_SIM_CASE2_WS_NX * PAPER_SIM_CASE2_WS_NU];
    double d[PAPER_SIM_CASE2_WS_RS_ * PAPER_SIM_CASE2_WS_NX];              /* defects f(x_k, u_k) - x_k+1 */
#if !PAPER_SIM_CASE2_WS_STRUCTURED
    double Gam[PAPER_SIM_CASE2_WS_M * PAPER_SIM_CASE2_WS_N * (PAPER_SIM_CASE2_WS_N + 1) / 2 * PAPER_SIM_CASE2_WS_NX * PAPER_SIM_CASE2_WS_NU];  /* dx_k / du_j,
                                                       * k = 1..N, j < k (packed) */
#endif
    double Phi[PAPER_SIM_CASE2_WS_RS_ * PAPER_SIM_CASE2_WS_NX * PAPER_SIM_CASE2_WS_NX];  /* dx_k / dx_0, k = 1..N */
    double c[PAPER_SIM_CASE2_WS_RS_ * PAPER_SIM_CASE2_WS_NX];              /* propagated defects at k = 1..N */
    /* condensed QP */
#if PAPER_SIM_CASE2_WS_STRUCTURED
    double Wd[PAPER_SIM_CASE2_WS_RS_ * PAPER_SIM_CASE2_WS_NX];   /* state weights of stages 1..N (Gauss-Newton) */
#else
    double H[PAPER_SIM_CASE2_WS_M * PAPER_SIM_CASE2_WS_NBLK_ * PAPER_SIM_CASE2_WS_NBLK_ + PAPER_SIM_CASE2_WS_NS];
#endif
    double g0[PAPER_SIM_CASE2_WS_NQ_];          /* gradient at dx_0 = 0 */
    double Gx[PAPER_SIM_CASE2_WS_NV_ * PAPER_SIM_CASE2_WS_NX];  /* its change per dx_0 of the variable's robot */
#if PAPER_SIM_CASE2_WS_STRUCTURED
    /* live collision rows (those the controls can bring within their distance), in the QP */
    int row_live[PAPER_SIM_CASE2_WS_NCA_];     /* row (k - 1)*NCS + s -> live index, or -1 (pruned) */
    int row_id[PAPER_SIM_CASE2_WS_NR];         /* live index -> row */
    double b0[PAPER_SIM_CASE2_WS_NR];
    double b[PAPER_SIM_CASE2_WS_NR];
    double reach[PAPER_SIM_CASE2_WS_NR];       /* each live row's minimum over the bound box */
    double pos_reach[PAPER_SIM_CASE2_WS_RS_];  /* m: how far the bound box moves a robot's position at k */
    double shift_dist[PAPER_SIM_CASE2_WS_M];   /* m: max_k |position part of Phi_k dx_0| (feedback) */
    int wlive[PAPER_SIM_CASE2_WS_NW];          /* the warm working set in live codes */
    PAPER_SIM_CASE2_WS_QS qs;
#else
    double Acon[PAPER_SIM_CASE2_WS_NCA_ * PAPER_SIM_CASE2_WS_NQ_];
    double b0[PAPER_SIM_CASE2_WS_NCA_];
    double bxa[PAPER_SIM_CASE2_WS_NCA_ * PAPER_SIM_CASE2_WS_NX];  /* right-hand side change per dx_0 of robot a */
    double bxb[PAPER_SIM_CASE2_WS_NCA_ * PAPER_SIM_CASE2_WS_NX];  /* ... of robot b */
    double b[PAPER_SIM_CASE2_WS_NCA_];
    double reach[PAPER_SIM_CASE2_WS_NCA_];  /* each row's minimum over the bound box (keep_reachable) */
#endif
    double g[PAPER_SIM_CASE2_WS_NQ_];
    double lb[PAPER_SIM_CASE2_WS_NQ_];
    double ub[PAPER_SIM_CASE2_WS_NQ_];
    double dx0[PAPER_SIM_CASE2_WS_MNX_];
#if PAPER_SIM_CASE2_WS_STRUCTURED
    int lcode[PAPER_SIM_CASE2_WS_NW];      /* the last QP's working set (codes as work's, kept as work shifts) */
    double lmul[PAPER_SIM_CASE2_WS_NW];    /* ... its multipliers */
    int nlam;
#else
    double lam[2 * PAPER_SIM_CASE2_WS_NQ_ + PAPER_SIM_CASE2_WS_NCA_];   /* multipliers of the last QP, by code */
#endif
    double y[PAPER_SIM_CASE2_WS_NQ_];           /* QP variables at the linearisation point (0, slacks) */
    /* scratch of phases that never overlap (paper_sim_case2_nmpc_problem.inc's TRIAL_X, TRIAL_U, PDX): a plan to
     * try (a robot's turn candidate in initialize and restart_turns, the converged mode's line
     * search), and a feedback's Phi_k dx_0 per robot and stage (the rows' right-hand sides) */
    union {
        struct {
            double x[(PAPER_SIM_CASE2_WS_N + 1) * PAPER_SIM_CASE2_WS_MNX_];
            double u[PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_MNU_];
        } trial;
#if PAPER_SIM_CASE2_WS_STRUCTURED
        double pdx[PAPER_SIM_CASE2_WS_RS_ * PAPER_SIM_CASE2_WS_NX];
#endif
    } scratch;
    double usave[PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_MNU_];      /* best plan of solve() */
    double xsave[(PAPER_SIM_CASE2_WS_N + 1) * PAPER_SIM_CASE2_WS_MNX_];
    double ssave[PAPER_SIM_CASE2_WS_NS + 1];
    int wsave[PAPER_SIM_CASE2_WS_NWS_];
    double ugood[PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_MNU_];      /* the plan a call started from (guard_plan) */
    double xgood[(PAPER_SIM_CASE2_WS_N + 1) * PAPER_SIM_CASE2_WS_MNX_];
    double sgood[PAPER_SIM_CASE2_WS_NS + 1];
    int work[PAPER_SIM_CASE2_WS_NWS_];    /* working set for the next QP */
    int nwork;
    int bsz[PAPER_SIM_CASE2_WS_NB];
    double row_scale[PAPER_SIM_CASE2_WS_NCS + 1];   /* (spec distance / distance kept)^2 per stage row */
    double u_lo[PAPER_SIM_CASE2_WS_MNU_], u_hi[PAPER_SIM_CASE2_WS_MNU_];   /* the speed limits in force (the spec's; 0 for
                                                    * a robot held still, set_still) */
    int qp_cap;                /* active-set changes of one feedback, over its QPs */
    int use_plan;              /* the capped iterate was not safe: the shifted plan */
    int relaxations;           /* QPs solved with relaxed rows, since init */
    int capped;                /* feedbacks the cap ended, since init */
#if !PAPER_SIM_CASE2_WS_STRUCTURED
    paper_sim_case2_qp qp;
    double qp_dwork[PAPER_SIM_CASE2_QP_DWORK(PAPER_SIM_CASE2_WS_NQ_, PAPER_SIM_CASE2_WS_NCA_)];
    int qp_iwork[PAPER_SIM_CASE2_QP_IWORK(PAPER_SIM_CASE2_WS_NQ_, PAPER_SIM_CASE2_WS_NCA_)];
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

#undef PAPER_SIM_CASE2_WS_MNX_
#undef PAPER_SIM_CASE2_WS_MNU_
#undef PAPER_SIM_CASE2_WS_NBLK_
#undef PAPER_SIM_CASE2_WS_NV_
#undef PAPER_SIM_CASE2_WS_NQ_
#undef PAPER_SIM_CASE2_WS_NCA_
#undef PAPER_SIM_CASE2_WS_RS_
#undef PAPER_SIM_CASE2_WS_NWS_
#undef PAPER_SIM_CASE2_WS_TYPE
#undef PAPER_SIM_CASE2_WS_M
#undef PAPER_SIM_CASE2_WS_NX
#undef PAPER_SIM_CASE2_WS_NU
#undef PAPER_SIM_CASE2_WS_MNU
#undef PAPER_SIM_CASE2_WS_NXI
#undef PAPER_SIM_CASE2_WS_N
#undef PAPER_SIM_CASE2_WS_NCS
#undef PAPER_SIM_CASE2_WS_NS
#undef PAPER_SIM_CASE2_WS_NB
#undef PAPER_SIM_CASE2_WS_STRUCTURED
#undef PAPER_SIM_CASE2_WS_QS
#undef PAPER_SIM_CASE2_WS_NR
#undef PAPER_SIM_CASE2_WS_NW
