/* The team NMPC's workspace struct, for the dimensions the including header defines:
 *   MRS_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   MRS_WS_M, _NX, _NU, _NXI  robots, states, most speeds of a robot, observer speeds
 *   MRS_WS_MNU        the team's speeds (sum of the robots' own; team control vectors)
 *   MRS_WS_N          horizon (stages);  MRS_WS_NCS  collision rows per stage
 *   MRS_WS_NS         slacks (soft constraints: one per row of the horizon, else 0)
 *   MRS_WS_NB         blocks of the QP Hessian
 *   MRS_WS_STRUCTURED 1: the structured QP (mrs_qp_structured.inc), then also MRS_WS_QS (its
 *                     state's type, mrs_qps_workspace.inc), MRS_WS_NR, MRS_WS_NW (capacities of
 *                     live rows and working set); 0: the dense one (mrs_qp_dense.inc)
 * Included once by the generated header; the parameters are undefined at the end.
 * Team vectors are stage-major, robot-major inside a stage; linearisations robot-major, in slots
 * of the most speeds (B, Gam) so that a robot-stage's slot is found without a table. */
#define MRS_WS_MNX_ (MRS_WS_M * MRS_WS_NX)
#define MRS_WS_MNU_ MRS_WS_MNU
#define MRS_WS_NBLK_ (MRS_WS_N * MRS_WS_NU)   /* most condensed variables of a robot */
#define MRS_WS_NV_ (MRS_WS_N * MRS_WS_MNU)
#define MRS_WS_NQ_ (MRS_WS_NV_ + MRS_WS_NS)
#define MRS_WS_NCA_ (MRS_WS_N * MRS_WS_NCS > 0 ? MRS_WS_N * MRS_WS_NCS : 1)
#define MRS_WS_RS_ (MRS_WS_M * MRS_WS_N)   /* robot-stage blocks */
#if MRS_WS_STRUCTURED
#define MRS_WS_NWS_ MRS_WS_NW   /* working set codes at most */
#else
#define MRS_WS_NWS_ (2 * MRS_WS_NQ_ + MRS_WS_NCA_)
#endif

struct MRS_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int initialized;           /* 1 once initialize accepted a state */
    /* settings */
    int iterations;            /* Gauss-Newton steps per sample (1 = RTI) */
    double kkt_tolerance;
    /* plan: the linearisation point */
    double t;                  /* time of stage 0 */
    double xbar[(MRS_WS_N + 1) * MRS_WS_MNX_];
    double ubar[MRS_WS_N * MRS_WS_MNU_];
    double sbar[MRS_WS_NS + 1];       /* slacks (soft mode) */
    /* data of the horizon */
    double xref[(MRS_WS_N + 1) * MRS_WS_MNX_];   /* headings continuous along the horizon */
    double hweight[(MRS_WS_N + 1) * MRS_WS_M];    /* the share of each heading weight kept */
    double uref[MRS_WS_N * MRS_WS_MNU_];
    double xi[MRS_WS_N * MRS_WS_NXI];
    /* linearisation, per robot: [robot][stage] */
    double A[MRS_WS_RS_ * MRS_WS_NX * MRS_WS_NX];
    double B[MRS_WS_RS_ * MRS_WS_NX * MRS_WS_NU];
    double d[MRS_WS_RS_ * MRS_WS_NX];              /* defects f(x_k, u_k) - x_k+1 */
#if !MRS_WS_STRUCTURED
    double Gam[MRS_WS_M * MRS_WS_N * (MRS_WS_N + 1) / 2 * MRS_WS_NX * MRS_WS_NU];  /* dx_k / du_j,
                                                       * k = 1..N, j < k (packed) */
#endif
    double Phi[MRS_WS_RS_ * MRS_WS_NX * MRS_WS_NX];  /* dx_k / dx_0, k = 1..N */
    double c[MRS_WS_RS_ * MRS_WS_NX];              /* propagated defects at k = 1..N */
    /* condensed QP */
#if MRS_WS_STRUCTURED
    double Wd[MRS_WS_RS_ * MRS_WS_NX];   /* state weights of stages 1..N (Gauss-Newton) */
#else
    double H[MRS_WS_M * MRS_WS_NBLK_ * MRS_WS_NBLK_ + MRS_WS_NS];
#endif
    double g0[MRS_WS_NQ_];          /* gradient at dx_0 = 0 */
    double Gx[MRS_WS_NV_ * MRS_WS_NX];  /* its change per dx_0 of the variable's robot */
#if MRS_WS_STRUCTURED
    /* live collision rows (those the controls can bring within their distance), in the QP */
    int row_live[MRS_WS_NCA_];     /* row (k - 1)*NCS + s -> live index, or -1 (pruned) */
    int row_id[MRS_WS_NR];         /* live index -> row */
    double b0[MRS_WS_NR];
    double b[MRS_WS_NR];
    double reach[MRS_WS_NR];       /* each live row's minimum over the bound box */
    double pos_reach[MRS_WS_RS_];  /* m: how far the bound box moves a robot's position at k */
    double shift_dist[MRS_WS_M];   /* m: max_k |position part of Phi_k dx_0| (feedback) */
    int wlive[MRS_WS_NW];          /* the warm working set in live codes */
    MRS_WS_QS qs;
#else
    double Acon[MRS_WS_NCA_ * MRS_WS_NQ_];
    double b0[MRS_WS_NCA_];
    double bxa[MRS_WS_NCA_ * MRS_WS_NX];  /* right-hand side change per dx_0 of robot a */
    double bxb[MRS_WS_NCA_ * MRS_WS_NX];  /* ... of robot b */
    double b[MRS_WS_NCA_];
    double reach[MRS_WS_NCA_];  /* each row's minimum over the bound box (keep_reachable) */
#endif
    double g[MRS_WS_NQ_];
    double lb[MRS_WS_NQ_];
    double ub[MRS_WS_NQ_];
    double dx0[MRS_WS_MNX_];
#if MRS_WS_STRUCTURED
    int lcode[MRS_WS_NW];      /* the last QP's working set (codes as work's, kept as work shifts) */
    double lmul[MRS_WS_NW];    /* ... its multipliers */
    int nlam;
#else
    double lam[2 * MRS_WS_NQ_ + MRS_WS_NCA_];   /* multipliers of the last QP, by code */
#endif
    double y[MRS_WS_NQ_];           /* QP variables at the linearisation point (0, slacks) */
    /* scratch of phases that never overlap (mrs_nmpc_problem.inc's TRIAL_X, TRIAL_U, PDX): a plan to
     * try (a robot's turn candidate in initialize and restart_turns, the converged mode's line
     * search), and a feedback's Phi_k dx_0 per robot and stage (the rows' right-hand sides) */
    union {
        struct {
            double x[(MRS_WS_N + 1) * MRS_WS_MNX_];
            double u[MRS_WS_N * MRS_WS_MNU_];
        } trial;
#if MRS_WS_STRUCTURED
        double pdx[MRS_WS_RS_ * MRS_WS_NX];
#endif
    } scratch;
    double usave[MRS_WS_N * MRS_WS_MNU_];      /* best plan of solve() */
    double xsave[(MRS_WS_N + 1) * MRS_WS_MNX_];
    double ssave[MRS_WS_NS + 1];
    int wsave[MRS_WS_NWS_];
    double ugood[MRS_WS_N * MRS_WS_MNU_];      /* the plan a call started from (guard_plan) */
    double xgood[(MRS_WS_N + 1) * MRS_WS_MNX_];
    double sgood[MRS_WS_NS + 1];
    int work[MRS_WS_NWS_];    /* working set for the next QP */
    int nwork;
    int bsz[MRS_WS_NB];
    double row_scale[MRS_WS_NCS + 1];   /* (spec distance / distance kept)^2 per stage row */
    double u_lo[MRS_WS_MNU_], u_hi[MRS_WS_MNU_];   /* the speed limits in force (the spec's; 0 for
                                                    * a robot held still, set_still) */
    int qp_cap;                /* active-set changes of one feedback, over its QPs */
    int use_plan;              /* the capped iterate was not safe: the shifted plan */
    int relaxations;           /* QPs solved with relaxed rows, since init */
    int capped;                /* feedbacks the cap ended, since init */
#if !MRS_WS_STRUCTURED
    mrs_qp qp;
    double qp_dwork[MRS_QP_DWORK(MRS_WS_NQ_, MRS_WS_NCA_)];
    int qp_iwork[MRS_QP_IWORK(MRS_WS_NQ_, MRS_WS_NCA_)];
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

#undef MRS_WS_MNX_
#undef MRS_WS_MNU_
#undef MRS_WS_NBLK_
#undef MRS_WS_NV_
#undef MRS_WS_NQ_
#undef MRS_WS_NCA_
#undef MRS_WS_RS_
#undef MRS_WS_NWS_
#undef MRS_WS_TYPE
#undef MRS_WS_M
#undef MRS_WS_NX
#undef MRS_WS_NU
#undef MRS_WS_MNU
#undef MRS_WS_NXI
#undef MRS_WS_N
#undef MRS_WS_NCS
#undef MRS_WS_NS
#undef MRS_WS_NB
#undef MRS_WS_STRUCTURED
#undef MRS_WS_QS
#undef MRS_WS_NR
#undef MRS_WS_NW
