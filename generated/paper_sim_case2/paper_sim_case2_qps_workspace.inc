/* The structured QP's state (paper_sim_case2_qps.inc), for the dimensions the including header defines
 * (the names paper_sim_case2_nmpc_workspace.inc reads too):
 *   PAPER_SIM_CASE2_WS_QS_TYPE  the struct's tag;  PAPER_SIM_CASE2_WS_M, _NX, _NU, _N  blocks (robots), states, most
 *                speeds of a robot, stages;  PAPER_SIM_CASE2_WS_NV  variables (the robots' own speeds times N)
 *   PAPER_SIM_CASE2_WS_NR    capacity of live rows;  PAPER_SIM_CASE2_WS_NW  capacity of the working set
 *   PAPER_SIM_CASE2_WS_NLQ   (optional) doubles of the Riccati factors (R + B'PB)^-1: N times the sum of the
 *                robots' own speeds squared (default M N NU^2, robot i's at i N NU^2: QS_LQO)
 * Included by the NMPC's header before paper_sim_case2_nmpc_workspace.inc (and by tests); PAPER_SIM_CASE2_WS_QS_TYPE,
 * PAPER_SIM_CASE2_WS_NV and PAPER_SIM_CASE2_WS_NLQ are undefined at the end, the others are left to
 * paper_sim_case2_nmpc_workspace.inc (which undefines them).
 * Variables: robot i, stage j, speed c at QS_VO(i) + j*QS_NUR(i) + c (paper_sim_case2_qps.inc); the
 * Riccati factors are each robot's own sizes (lq at QS_LQO(i), qux at NX QS_VO(i)), wp in
 * slots of the most speeds. A live row r acts on robot ra[r]
 * (and rb[r] >= 0) through the states of stage rk[r]: row'x = ja' dX_a + jb' dX_b, dX the
 * robot's linearised states driven by its speeds.
 * Memory: the working set's Schur factor is its lower triangle only, NW (NW + 1) / 2 doubles;
 * H^-1 of the working normals is never stored (the Riccati sweeps give it when needed), so
 * nothing but L grows with NW faster than NW. */
#define PAPER_SIM_CASE2_WS_QS_NBLK_ (PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NU)
#ifndef PAPER_SIM_CASE2_WS_NLQ
#define PAPER_SIM_CASE2_WS_NLQ (PAPER_SIM_CASE2_WS_M * PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NU * PAPER_SIM_CASE2_WS_NU)
#endif

struct PAPER_SIM_CASE2_WS_QS_TYPE {
    /* live rows (set by the owner; anrm[r] = -1 for a new row) */
    int nrow;
    int ra[PAPER_SIM_CASE2_WS_NR], rb[PAPER_SIM_CASE2_WS_NR], rk[PAPER_SIM_CASE2_WS_NR];
    double ja[PAPER_SIM_CASE2_WS_NR * PAPER_SIM_CASE2_WS_NX], jb[PAPER_SIM_CASE2_WS_NR * PAPER_SIM_CASE2_WS_NX];
    double anrm[PAPER_SIM_CASE2_WS_NR];    /* Euclidean norm of each row's normal (< 0: not computed yet) */
    double ax[PAPER_SIM_CASE2_WS_NR];      /* row'x at the iterate */
    /* results */
    double x[PAPER_SIM_CASE2_WS_NV];
    double u[PAPER_SIM_CASE2_WS_NW];       /* multipliers by working position */
    int active[PAPER_SIM_CASE2_WS_NW];     /* codes: [0,NV) lower, [NV,2NV) upper bounds, 2NV + live row */
    int nact;
    int iter;                  /* add/drop steps of the last solve */
    /* settings */
    int max_iter;
    double feas_tol, dep_tol;
    /* private */
    int factored;
    int pos[2 * PAPER_SIM_CASE2_WS_NV    + PAPER_SIM_CASE2_WS_NR];      /* working position of a code, or -1 */
    double lq[PAPER_SIM_CASE2_WS_NLQ];                    /* Riccati, per robot, stage: (R + B'PB)^-1 */
    double qux[PAPER_SIM_CASE2_WS_NV    * PAPER_SIM_CASE2_WS_NX];       /* ... and K = (R + B'PB)^-1 B'PA */
    double L[PAPER_SIM_CASE2_WS_NW * (PAPER_SIM_CASE2_WS_NW + 1) / 2];   /* Cholesky factor of C_W H^-1 C_W': its rows
                                               * 0..i packed one after the other */
    double wp[2 * PAPER_SIM_CASE2_WS_QS_NBLK_];              /* H^-1 of the normal being added (on its one or
                                               * two blocks); between steps a row's normal */
    double v[PAPER_SIM_CASE2_WS_NW], r[PAPER_SIM_CASE2_WS_NW], y[PAPER_SIM_CASE2_WS_NW];      /* scratch of the working set (r and
                                               * y also hold a drop's Givens rotations) */
    double z[PAPER_SIM_CASE2_WS_NV];                     /* primal step */
    double dX[PAPER_SIM_CASE2_WS_M * PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NX];   /* state responses (scratch: of x or a step;
                                               * a step's row weights) */
    double dXp[2 * PAPER_SIM_CASE2_WS_N * PAPER_SIM_CASE2_WS_NX];     /* ... of wp, on its one or two robots */
    unsigned char touched[PAPER_SIM_CASE2_WS_M];          /* blocks a step changed */
};

#undef PAPER_SIM_CASE2_WS_QS_NBLK_
#undef PAPER_SIM_CASE2_WS_QS_TYPE
#undef PAPER_SIM_CASE2_WS_NV
#undef PAPER_SIM_CASE2_WS_NLQ
