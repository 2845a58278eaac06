/* The team NMPC's workspace struct, for the dimensions the including header defines:
 *   FOUR_TURNING_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   FOUR_TURNING_WS_M, _NX, _NU, _NXI  robots, states, most speeds of a robot, observer speeds
 *   FOUR_TURNING_WS_MNU        the team's speeds (sum of the robots' own; team control vectors)
 *   FOUR_TURNING_WS_N          horizon (stages);  FOUR_TURNING_WS_NCS  collision rows per stage
 *   FOUR_TURNING_WS_NS         slacks (soft constraints: one per row of the horizon, else 0)
 *   FOUR_TURNING_WS_NB         blocks of the QP Hessian
 *   FOUR_TURNING_WS_STRUCTURED 1: the structured QP (four_turning_qp_structured.inc), then also FOUR_TURNING_WS_QS (its
 *                     state's type, four_turning_qps_workspace.inc), FOUR_TURNING_WS_NR, FOUR_TURNING_WS_NW (capacities of
 *                     live rows and working set); 0: the dense one (four_turning_qp_dense.inc)
 * Included once by the generated header; the parameters are undefined at the end.
 * Team vectors are stage-major, robot-major inside a stage; linearisations robot-major, in slots
 * of the most speeds (B, Gam) so that a robot-stage's slot is found without a table. */
#define FOUR_TURNING_WS_MNX_ (FOUR_TURNING_WS_M * FOUR_TURNING_WS_NX)
#define FOUR_TURNING_WS_MNU_ FOUR_TURNING_WS_MNU
#define FOUR_TURNING_WS_NBLK_ (FOUR_TURNING_WS_N * FOUR_TURNING_WS_NU)   /* most condensed variables of a robot */
#define FOUR_TURNING_WS_NV_ (FOUR_TURNING_WS_N * FOUR_TURNING_WS_MNU)
#define FOUR_TURNING_WS_NQ_ (FOUR_TURNING_WS_NV_ + FOUR_TURNING_WS_NS)
#define FOUR_TURNING_WS_NCA_ (FOUR_TURNING_WS_N * FOUR_TURNING_WS_NCS > 0 ? FOUR_TURNING_WS_N * FOUR_TURNING_WS_NCS : 1)
#define FOUR_TURNING_WS_RS_ (FOUR_TURNING_WS_M * FOUR_TURNING_WS_N)   /* robot-stage blocks */
#if FOUR_TURNING_WS_STRUCTURED
#define FOUR_TURNING_WS_NWS_ FOUR_TURNING_WS_NW   /* working set codes at most */
#else
#define FOUR_TURNING_WS_NWS_ (2 * FOUR_TURNING_WS_NQ_ + FOUR_TURNING_WS_NCA_)
#endif

struct FOUR_TURNING_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int initialized;           /* 1 once initialize accepted a state */
    /* settings */
    int iterations;            /* Gauss-Newton steps per sample (1 = RTI) */
    double kkt_tolerance;
    /* plan: the linearisation point */
    double t;                  /* time of stage 0 */
    double xbar[(FOUR_TURNING_WS_N + 1) * FOUR_TURNING_WS_MNX_];
    double ubar[FOUR_TURNING_WS_N * FOUR_TURNING_WS_MNU_];
    double sbar[FOUR_TURNING_WS_NS + 1];       /* slacks (soft mode) */
    /* data of the horizon */
    double xref[(FOUR_TURNING_WS_N + 1) * FOUR_TURNING_WS_MNX_];   /* headings continuous along the horizon */
    double hweight[(FOUR_TURNING_WS_N + 1) * FOUR_TURNING_WS_M];    /* the share of each heading weight kept */
    double uref[FOUR_TURNING_WS_N * FOUR_TURNING_WS_MNU_];
    double xi[FOUR_TURNING_WS_N * FOUR_TURNING_WS_NXI];
    /* linearisation, per robot: [robot][stage] */
    double A[FOUR_TURNING_WS_RS_ * FOUR_TURNING_WS_NX * FOUR_TURNING_WS_NX];
    double B[FOUR_TURNING_WS_RS_ * FOUR_TURNING_WS_NX * FOUR_TURNING_WS_NU];
    double d[FOUR_TURNING_WS_RS_ * FOUR_TURNING_WS_NX];              /* defects f(x_k, u_k) - x_k+1 */
#if !FOUR_TURNING_WS_STRUCTURED
    double Gam[FOUR_TURNING_WS_M * FOUR_TURNING_WS_N * (FOUR_TURNING_WS_N + 1) / 2 * FOUR_TURNING_WS_NX * FOUR_TURNING_WS_NU];  /* dx_k / du_j,
                                                       * k = 1..N, j < k (packed) */
#endif
    double Phi[FOUR_TURNING_WS_RS_ * FOUR_TURNING_WS_NX * FOUR_TURNING_WS_NX];  /* dx_k / dx_0, k = 1..N */
    double c[FOUR_TURNING_WS_RS_ * FOUR_TURNING_WS_NX];              /* propagated defects at k = 1..N */
    /* condensed QP */
#if FOUR_TURNING_WS_STRUCTURED
    double Wd[FOUR_TURNING_WS_RS_ * FOUR_TURNING_WS_NX];   /* state weights of stages 1..N (Gauss-Newton) */
#else
    double H[FOUR_TURNING_WS_M * FOUR_TURNING_WS_NBLK_ * FOUR_TURNING_WS_NBLK_ + FOUR_TURNING_WS_NS];
#endif
    double g0[FOUR_TURNING_WS_NQ_];          /* gradient at dx_0 = 0 */
    double Gx[FOUR_TURNING_WS_NV_ * FOUR_TURNING_WS_NX];  /* its change per dx_0 of the variable's robot */
#if FOUR_TURNING_WS_STRUCTURED
    /* live collision rows (those the controls can bring within their distance), in the QP */
    int row_live[FOUR_TURNING_WS_NCA_];     /* row (k - 1)*NCS + s -> live index, or -1 (pruned) */
    int row_id[FOUR_TURNING_WS_NR];         /* live index -> row */
    double b0[FOUR_TURNING_WS_NR];
    double b[FOUR_TURNING_WS_NR];
    double reach[FOUR_TURNING_WS_NR];       /* each live row's minimum over the bound box */
    double pos_reach[FOUR_TURNING_WS_RS_];  /* m: how far the bound box moves a robot's position at k */
    double shift_dist[FOUR_TURNING_WS_M];   /* m: max_k |position part of Phi_k dx_0| (feedback) */
    int wlive[FOUR_TURNING_WS_NW];          /* the warm working set in live codes */
    FOUR_TURNING_WS_QS qs;
#else
    double Acon[FOUR_TURNING_WS_NCA_ * FOUR_TURNING_WS_NQ_];
    double b0[FOUR_TURNING_WS_NCA_];
    double bxa[FOUR_TURNING_WS_NCA_ * FOUR_TURNING_WS_NX];  /* right-hand side change per dx_0 of robot a */
    double bxb[FOUR_TURNING_WS_NCA_ * FOUR_TURNING_WS_NX];  /* ... of robot b */
    double b[FOUR_TURNING_WS_NCA_];
    double reach[FOUR_TURNING_WS_NCA_];  /* each row's minimum over the bound box (keep_reachable) */
#endif
    double g[FOUR_TURNING_WS_NQ_];
    double lb[FOUR_TURNING_WS_NQ_];
    double ub[FOUR_TURNING_WS_NQ_];
    double dx0[FOUR_TURNING_WS_MNX_];
#if FOUR_TURNING_WS_STRUCTURED
    int lcode[FOUR_TURNING_WS_NW];      /* the last QP's working set (codes as work's, kept as work shifts) */
    double lmul[FOUR_TURNING_WS_NW];    /* ... its multipliers */
    int nlam;
#else
    double lam[2 * FOUR_TURNING_WS_NQ_ + FOUR_TURNING_WS_NCA_];   /* multipliers of the last QP, by code */
#endif
    double y[FOUR_TURNING_WS_NQ_];           /* QP variables at the linearisation point (0, slacks) */
    /* scratch of phases that never overlap (four_turning_nmpc_problem.inc's TRIAL_X, TRIAL_U, PDX): a plan to
     * try (a robot's turn candidate in initialize and restart_turns, the converged mode's line
     * search), and a feedback's Phi_k dx_0 per robot and stage (the rows' right-hand sides) */
    union {
        struct {
            double x[(FOUR_TURNING_WS_N + 1) * FOUR_TURNING_WS_MNX_];
            double u[FOUR_TURNING_WS_N * FOUR_TURNING_WS_MNU_];
        } trial;
#if FOUR_TURNING_WS_STRUCTURED
        double pdx[FOUR_TURNING_WS_RS_ * FOUR_TURNING_WS_NX];
#endif
    } scratch;
    double usave[FOUR_TURNING_WS_N * FOUR_TURNING_WS_MNU_];      /* best plan of solve() */
    double xsave[(FOUR_TURNING_WS_N + 1) * FOUR_TURNING_WS_MNX_];
    double ssave[FOUR_TURNING_WS_NS + 1];
    int wsave[FOUR_TURNING_WS_NWS_];
    double ugood[FOUR_TURNING_WS_N * FOUR_TURNING_WS_MNU_];      /* the plan a call started from (guard_plan) */
    double xgood[(FOUR_TURNING_WS_N + 1) * FOUR_TURNING_WS_MNX_];
    double sgood[FOUR_TURNING_WS_NS + 1];
    int work[FOUR_TURNING_WS_NWS_];    /* working set for the next QP */
    int nwork;
    int bsz[FOUR_TURNING_WS_NB];
    double row_scale[FOUR_TURNING_WS_NCS + 1];   /* (spec distance / distance kept)^2 per stage row */
    double u_lo[FOUR_TURNING_WS_MNU_], u_hi[FOUR_TURNING_WS_MNU_];   /* the speed limits in force (the spec's; 0 for
                                                    * a robot held still, set_still) */
    int qp_cap;                /* active-set changes of one feedback, over its QPs */
    int use_plan;              /* the capped iterate was not safe: the shifted plan */
    int relaxations;           /* QPs solved with relaxed rows, since init */
    int capped;                /* feedbacks the cap ended, since init */
#if !FOUR_TURNING_WS_STRUCTURED
    four_turning_qp qp;
    double qp_dwork[FOUR_TURNING_QP_DWORK(FOUR_TURNING_WS_NQ_, FOUR_TURNING_WS_NCA_)];
    int qp_iwork[FOUR_TURNING_QP_IWORK(FOUR_TURNING_WS_NQ_, FOUR_TURNING_WS_NCA_)];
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

#undef FOUR_TURNING_WS_MNX_
#undef FOUR_TURNING_WS_MNU_
#undef FOUR_TURNING_WS_NBLK_
#undef FOUR_TURNING_WS_NV_
#undef FOUR_TURNING_WS_NQ_
#undef FOUR_TURNING_WS_NCA_
#undef FOUR_TURNING_WS_RS_
#undef FOUR_TURNING_WS_NWS_
#undef FOUR_TURNING_WS_TYPE
#undef FOUR_TURNING_WS_M
#undef FOUR_TURNING_WS_NX
#undef FOUR_TURNING_WS_NU
#undef FOUR_TURNING_WS_MNU
#undef FOUR_TURNING_WS_NXI
#undef FOUR_TURNING_WS_N
#undef FOUR_TURNING_WS_NCS
#undef FOUR_TURNING_WS_NS
#undef FOUR_TURNING_WS_NB
#undef FOUR_TURNING_WS_STRUCTURED
#undef FOUR_TURNING_WS_QS
#undef FOUR_TURNING_WS_NR
#undef FOUR_TURNING_WS_NW
