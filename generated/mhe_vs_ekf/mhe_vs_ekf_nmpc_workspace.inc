/* The team NMPC's workspace struct, for the dimensions the including header defines:
 *   MHE_VS_EKF_WS_TYPE  the struct's tag (a typedef of the same name must exist)
 *   MHE_VS_EKF_WS_M, _NX, _NU, _NXI  robots, states, most speeds of a robot, observer speeds
 *   MHE_VS_EKF_WS_MNU        the team's speeds (sum of the robots' own; team control vectors)
 *   MHE_VS_EKF_WS_N          horizon (stages);  MHE_VS_EKF_WS_NCS  collision rows per stage
 *   MHE_VS_EKF_WS_NS         slacks (soft constraints: one per row of the horizon, else 0)
 *   MHE_VS_EKF_WS_NB         blocks of the QP Hessian
 *   MHE_VS_EKF_WS_STRUCTURED 1: the structured QP (mhe_vs_ekf_qp_structured.inc), then also MHE_VS_EKF_WS_QS (its
 *                     state's type, mhe_vs_ekf_qps_workspace.inc), MHE_VS_EKF_WS_NR, MHE_VS_EKF_WS_NW (capacities of
 *                     live rows and working set); 0: the dense one (mhe_vs_ekf_qp_dense.inc)
 * Included once by the generated header; the parameters are undefined at the end.
 * Team vectors are stage-major, robot-major inside a stage; linearisations robot-major, in slots
 * of the most speeds (B, Gam) so that a robot-stage's slot is found without a table. */
#define MHE_VS_EKF_WS_MNX_ (MHE_VS_EKF_WS_M * MHE_VS_EKF_WS_NX)
#define MHE_VS_EKF_WS_MNU_ MHE_VS_EKF_WS_MNU
#define MHE_VS_EKF_WS_NBLK_ (MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_NU)   /* most condensed variables of a robot */
#define MHE_VS_EKF_WS_NV_ (MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_MNU)
#define MHE_VS_EKF_WS_NQ_ (MHE_VS_EKF_WS_NV_ + MHE_VS_EKF_WS_NS)
#define MHE_VS_EKF_WS_NCA_ (MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_NCS > 0 ? MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_NCS : 1)
#define MHE_VS_EKF_WS_RS_ (MHE_VS_EKF_WS_M * MHE_VS_EKF_WS_N)   /* robot-stage blocks */
#if MHE_VS_EKF_WS_STRUCTURED
#define MHE_VS_EKF_WS_NWS_ MHE_VS_EKF_WS_NW   /* working set codes at most */
#else
#define MHE_VS_EKF_WS_NWS_ (2 * MHE_VS_EKF_WS_NQ_ + MHE_VS_EKF_WS_NCA_)
#endif

struct MHE_VS_EKF_WS_TYPE {
    int ready;                 /* READY_MAGIC once init ran */
    int initialized;           /* 1 once initialize accepted a state */
    /* settings */
    int iterations;            /* Gauss-Newton steps per sample (1 = RTI) */
    double kkt_tolerance;
    /* plan: the linearisation point */
    double t;                  /* time of stage 0 */
    double xbar[(MHE_VS_EKF_WS_N + 1) * MHE_VS_EKF_WS_MNX_];
    double ubar[MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_MNU_];
    double sbar[MHE_VS_EKF_WS_NS + 1];       /* slacks (soft mode) */
    /* data of the horizon */
    double xref[(MHE_VS_EKF_WS_N + 1) * MHE_VS_EKF_WS_MNX_];   /* headings continuous along the horizon */
    double hweight[(MHE_VS_EKF_WS_N + 1) * MHE_VS_EKF_WS_M];    /* the share of each heading weight kept */
    double uref[MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_MNU_];
    double xi[MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_NXI];
    /* linearisation, per robot: [robot][stage] */
    double A[MHE_VS_EKF_WS_RS_ * MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];
    double B[MHE_VS_EKF_WS_RS_ * MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NU];
    double d[MHE_VS_EKF_WS_RS_ * MHE_VS_EKF_WS_NX];              /* defects f(x_k, u_k) - x_k+1 */
#if !MHE_VS_EKF_WS_STRUCTURED
    double Gam[MHE_VS_EKF_WS_M * MHE_VS_EKF_WS_N * (MHE_VS_EKF_WS_N + 1) / 2 * MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NU];  /* dx_k / du_j,
                                                       * k = 1..N, j < k (packed) */
#endif
    double Phi[MHE_VS_EKF_WS_RS_ * MHE_VS_EKF_WS_NX * MHE_VS_EKF_WS_NX];  /* dx_k / dx_0, k = 1..N */
    double c[MHE_VS_EKF_WS_RS_ * MHE_VS_EKF_WS_NX];              /* propagated defects at k = 1..N */
    /* condensed QP */
#if MHE_VS_EKF_WS_STRUCTURED
    double Wd[MHE_VS_EKF_WS_RS_ * MHE_VS_EKF_WS_NX];   /* state weights of stages 1..N (Gauss-Newton) */
#else
    double H[MHE_VS_EKF_WS_M * MHE_VS_EKF_WS_NBLK_ * MHE_VS_EKF_WS_NBLK_ + MHE_VS_EKF_WS_NS];
#endif
    double g0[MHE_VS_EKF_WS_NQ_];          /* gradient at dx_0 = 0 */
    double Gx[MHE_VS_EKF_WS_NV_ * MHE_VS_EKF_WS_NX];  /* its change per dx_0 of the variable's robot */
#if MHE_VS_EKF_WS_STRUCTURED
    /* live collision rows (those the controls can bring within their distance), in the QP */
    int row_live[MHE_VS_EKF_WS_NCA_];     /* row (k - 1)*NCS + s -> live index, or -1 (pruned) */
    int row_id[MHE_VS_EKF_WS_NR];         /* live index -> row */
    double b0[MHE_VS_EKF_WS_NR];
    double b[MHE_VS_EKF_WS_NR];
    double reach[MHE_VS_EKF_WS_NR];       /* each live row's minimum over the bound box */
    double pos_reach[MHE_VS_EKF_WS_RS_];  /* m: how far the bound box moves a robot's position at k */
    double shift_dist[MHE_VS_EKF_WS_M];   /* m: max_k |position part of Phi_k dx_0| (feedback) */
    int wlive[MHE_VS_EKF_WS_NW];          /* the warm working set in live codes */
    MHE_VS_EKF_WS_QS qs;
#else
    double Acon[MHE_VS_EKF_WS_NCA_ * MHE_VS_EKF_WS_NQ_];
    double b0[MHE_VS_EKF_WS_NCA_];
    double bxa[MHE_VS_EKF_WS_NCA_ * MHE_VS_EKF_WS_NX];  /* right-hand side change per dx_0 of robot a */
    double bxb[MHE_VS_EKF_WS_NCA_ * MHE_VS_EKF_WS_NX];  /* ... of robot b */
    double b[MHE_VS_EKF_WS_NCA_];
    double reach[MHE_VS_EKF_WS_NCA_];  /* each row's minimum over the bound box (keep_reachable) */
#endif
    double g[MHE_VS_EKF_WS_NQ_];
    double lb[MHE_VS_EKF_WS_NQ_];
    double ub[MHE_VS_EKF_WS_NQ_];
    double dx0[MHE_VS_EKF_WS_MNX_];
#if MHE_VS_EKF_WS_STRUCTURED
    int lcode[MHE_VS_EKF_WS_NW];      /* the last QP's working set (codes as work's, kept as work shifts) */
    double lmul[MHE_VS_EKF_WS_NW];    /* ... its multipliers */
    int nlam;
#else
    double lam[2 * MHE_VS_EKF_WS_NQ_ + MHE_VS_EKF_WS_NCA_];   /* multipliers of the last QP, by code */
#endif
    double y[MHE_VS_EKF_WS_NQ_];           /* QP variables at the linearisation point (0, slacks) */
    /* scratch of phases that never overlap (mhe_vs_ekf_nmpc_problem.inc's TRIAL_X, TRIAL_U, PDX): a plan to
     * try (a robot's turn candidate in initialize and restart_turns, the converged mode's line
     * search), and a feedback's Phi_k dx_0 per robot and stage (the rows' right-hand sides) */
    union {
        struct {
            double x[(MHE_VS_EKF_WS_N + 1) * MHE_VS_EKF_WS_MNX_];
            double u[MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_MNU_];
        } trial;
#if MHE_VS_EKF_WS_STRUCTURED
        double pdx[MHE_VS_EKF_WS_RS_ * MHE_VS_EKF_WS_NX];
#endif
    } scratch;
    double usave[MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_MNU_];      /* best plan of solve() */
    double xsave[(MHE_VS_EKF_WS_N + 1) * MHE_VS_EKF_WS_MNX_];
    double ssave[MHE_VS_EKF_WS_NS + 1];
    int wsave[MHE_VS_EKF_WS_NWS_];
    double ugood[MHE_VS_EKF_WS_N * MHE_VS_EKF_WS_MNU_];      /* the plan a call started from (guard_plan) */
    double xgood[(MHE_VS_EKF_WS_N + 1) * MHE_VS_EKF_WS_MNX_];
    double sgood[MHE_VS_EKF_WS_NS + 1];
    int work[MHE_VS_EKF_WS_NWS_];    /* working set for the next QP */
    int nwork;
    int bsz[MHE_VS_EKF_WS_NB];
    double row_scale[MHE_VS_EKF_WS_NCS + 1];   /* (spec distance / distance kept)^2 per stage row */
    double u_lo[MHE_VS_EKF_WS_MNU_], u_hi[MHE_VS_EKF_WS_MNU_];   /* the speed limits in force (the spec's; 0 for
                                                    * a robot held still, set_still) */
    int qp_cap;                /* active-set changes of one feedback, over its QPs */
    int use_plan;              /* the capped iterate was not safe: the shifted plan */
    int relaxations;           /* QPs solved with relaxed rows, since init */
    int capped;                /* feedbacks the cap ended, since init */
#if !MHE_VS_EKF_WS_STRUCTURED
    mhe_vs_ekf_qp qp;
    double qp_dwork[MHE_VS_EKF_QP_DWORK(MHE_VS_EKF_WS_NQ_, MHE_VS_EKF_WS_NCA_)];
    int qp_iwork[MHE_VS_EKF_QP_IWORK(MHE_VS_EKF_WS_NQ_, MHE_VS_EKF_WS_NCA_)];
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

#undef MHE_VS_EKF_WS_MNX_
#undef MHE_VS_EKF_WS_MNU_
#undef MHE_VS_EKF_WS_NBLK_
#undef MHE_VS_EKF_WS_NV_
#undef MHE_VS_EKF_WS_NQ_
#undef MHE_VS_EKF_WS_NCA_
#undef MHE_VS_EKF_WS_RS_
#undef MHE_VS_EKF_WS_NWS_
#undef MHE_VS_EKF_WS_TYPE
#undef MHE_VS_EKF_WS_M
#undef MHE_VS_EKF_WS_NX
#undef MHE_VS_EKF_WS_NU
#undef MHE_VS_EKF_WS_MNU
#undef MHE_VS_EKF_WS_NXI
#undef MHE_VS_EKF_WS_N
#undef MHE_VS_EKF_WS_NCS
#undef MHE_VS_EKF_WS_NS
#undef MHE_VS_EKF_WS_NB
#undef MHE_VS_EKF_WS_STRUCTURED
#undef MHE_VS_EKF_WS_QS
#undef MHE_VS_EKF_WS_NR
#undef MHE_VS_EKF_WS_NW
