/* The structured QP's state (twenty_crossing_qps.inc), for the dimensions the including header defines
 * (the names twenty_crossing_nmpc_workspace.inc reads too):
 *   TWENTY_CROSSING_WS_QS_TYPE  the struct's tag;  TWENTY_CROSSING_WS_M, _NX, _NU, _N  blocks (robots), states, most
 *                speeds of a robot, stages;  TWENTY_CROSSING_WS_NV  variables (the robots' own speeds times N)
 *   TWENTY_CROSSING_WS_NR    capacity of live rows;  TWENTY_CROSSING_WS_NW  capacity of the working set
 *   TWENTY_CROSSING_WS_NLQ   (optional) doubles of the Riccati factors (R + B'PB)^-1: N times the sum of the
 *                robots' own speeds squared (default M N NU^2, robot i's at i N NU^2: QS_LQO)
 * Included by the NMPC's header before twenty_crossing_nmpc_workspace.inc (and by tests); TWENTY_CROSSING_WS_QS_TYPE,
 * TWENTY_CROSSING_WS_NV and TWENTY_CROSSING_WS_NLQ are undefined at the end, the others are left to
 * twenty_crossing_nmpc_workspace.inc (which undefines them).
 * Variables: robot i, stage j, speed c at QS_VO(i) + j*QS_NUR(i) + c (twenty_crossing_qps.inc); the
 * Riccati factors are each robot's own sizes (lq at QS_LQO(i), qux at NX QS_VO(i)), wp in
 * slots of the most speeds. A live row r acts on robot ra[r]
 * (and rb[r] >= 0) through the states of stage rk[r]: row'x = ja' dX_a + jb' dX_b, dX the
 * robot's linearised states driven by its speeds.
 * Memory: the working set's Schur factor is its lower triangle only, NW (NW + 1) / 2 doubles;
 * H^-1 of the working normals is never stored (the Riccati sweeps give it when needed), so
 * nothing but L grows with NW faster than NW. */
#define TWENTY_CROSSING_WS_QS_NBLK_ (TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NU)
#ifndef TWENTY_CROSSING_WS_NLQ
#define TWENTY_CROSSING_WS_NLQ (TWENTY_CROSSING_WS_M * TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NU * TWENTY_CROSSING_WS_NU)
#endif

struct TWENTY_CROSSING_WS_QS_TYPE {
    /* live rows (set by the owner; anrm[r] = -1 for a new row) */
    int nrow;
    int ra[TWENTY_CROSSING_WS_NR], rb[TWENTY_CROSSING_WS_NR], rk[TWENTY_CROSSING_WS_NR];
    double ja[TWENTY_CROSSING_WS_NR * TWENTY_CROSSING_WS_NX], jb[TWENTY_CROSSING_WS_NR * TWENTY_CROSSING_WS_NX];
    double anrm[TWENTY_CROSSING_WS_NR];    /* Euclidean norm of each row's normal (< 0: not computed yet) */
    double ax[TWENTY_CROSSING_WS_NR];      /* row'x at the iterate */
    /* results */
    double x[TWENTY_CROSSING_WS_NV];
    double u[TWENTY_CROSSING_WS_NW];       /* multipliers by working position */
    int active[TWENTY_CROSSING_WS_NW];     /* codes: [0,NV) lower, [NV,2NV) upper bounds, 2NV + live row */
    int nact;
    int iter;                  /* add/drop steps of the last solve */
    /* settings */
    int max_iter;
    double feas_tol, dep_tol;
    /* private */
    int factored;
    int pos[2 * TWENTY_CROSSING_WS_NV    + TWENTY_CROSSING_WS_NR];      /* working position of a code, or -1 */
    double lq[TWENTY_CROSSING_WS_NLQ];                    /* Riccati, per robot, stage: (R + B'PB)^-1 */
    double qux[TWENTY_CROSSING_WS_NV    * TWENTY_CROSSING_WS_NX];       /* ... and K = (R + B'PB)^-1 B'PA */
    double L[TWENTY_CROSSING_WS_NW * (TWENTY_CROSSING_WS_NW + 1) / 2];   /* Cholesky factor of C_W H^-1 C_W': its rows
                                               * 0..i packed one after the other */
    double wp[2 * TWENTY_CROSSING_WS_QS_NBLK_];              /* H^-1 of the normal being added (on its one or
                                               * two blocks); between steps a row's normal */
    double v[TWENTY_CROSSING_WS_NW], r[TWENTY_CROSSING_WS_NW], y[TWENTY_CROSSING_WS_NW];      /* scratch of the working set (r and
                                               * y also hold a drop's Givens rotations) */
    double z[TWENTY_CROSSING_WS_NV];                     /* primal step */
    double dX[TWENTY_CROSSING_WS_M * TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NX];   /* state responses (scratch: of x or a step;
                                               * a step's row weights) */
    double dXp[2 * TWENTY_CROSSING_WS_N * TWENTY_CROSSING_WS_NX];     /* ... of wp, on its one or two robots */
    unsigned char touched[TWENTY_CROSSING_WS_M];          /* blocks a step changed */
};

#undef TWENTY_CROSSING_WS_QS_NBLK_
#undef TWENTY_CROSSING_WS_QS_TYPE
#undef TWENTY_CROSSING_WS_NV
#undef TWENTY_CROSSING_WS_NLQ
