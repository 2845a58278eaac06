/* The structured QP's state (four_turning_qps.inc), for the dimensions the including header defines
 * (the names four_turning_nmpc_workspace.inc reads too):
 *   FOUR_TURNING_WS_QS_TYPE  the struct's tag;  FOUR_TURNING_WS_M, _NX, _NU, _N  blocks (robots), states, most
 *                speeds of a robot, stages;  FOUR_TURNING_WS_NV  variables (the robots' own speeds times N)
 *   FOUR_TURNING_WS_NR    capacity of live rows;  FOUR_TURNING_WS_NW  capacity of the working set
 *   FOUR_TURNING_WS_NLQ   (optional) doubles of the Riccati factors (R + B'PB)^-1: N times the sum of the
 *                robots' own speeds squared (default M N NU^2, robot i's at i N NU^2: QS_LQO)
 * Included by the NMPC's header before four_turning_nmpc_workspace.inc (and by tests); FOUR_TURNING_WS_QS_TYPE,
 * FOUR_TURNING_WS_NV and FOUR_TURNING_WS_NLQ are undefined at the end, the others are left to
 * four_turning_nmpc_workspace.inc (which undefines them).
 * Variables: robot i, stage j, speed c at QS_VO(i) + j*QS_NUR(i) + c (four_turning_qps.inc); the
 * Riccati factors are each robot's own sizes (lq at QS_LQO(i), qux at NX QS_VO(i)), wp in
 * slots of the most speeds. A live row r acts on robot ra[r]
 * (and rb[r] >= 0) through the states of stage rk[r]: row'x = ja' dX_a + jb' dX_b, dX the
 * robot's linearised states driven by its speeds.
 * Memory: the working set's Schur factor is its lower triangle only, NW (NW + 1) / 2 doubles;
 * H^-1 of the working normals is never stored (the Riccati sweeps give it when needed), so
 * nothing but L grows with NW faster than NW. */
#define FOUR_TURNING_WS_QS_NBLK_ (FOUR_TURNING_WS_N * FOUR_TURNING_WS_NU)
#ifndef FOUR_TURNING_WS_NLQ
#define FOUR_TURNING_WS_NLQ (FOUR_TURNING_WS_M * FOUR_TURNING_WS_N * FOUR_TURNING_WS_NU * FOUR_TURNING_WS_NU)
#endif

struct FOUR_TURNING_WS_QS_TYPE {
    /* live rows (set by the owner; anrm[r] = -1 for a new row) */
    int nrow;
    int ra[FOUR_TURNING_WS_NR], rb[FOUR_TURNING_WS_NR], rk[FOUR_TURNING_WS_NR];
    double ja[FOUR_TURNING_WS_NR * FOUR_TURNING_WS_NX], jb[FOUR_TURNING_WS_NR * FOUR_TURNING_WS_NX];
    double anrm[FOUR_TURNING_WS_NR];    /* Euclidean norm of each row's normal (< 0: not computed yet) */
    double ax[FOUR_TURNING_WS_NR];      /* row'x at the iterate */
    /* results */
    double x[FOUR_TURNING_WS_NV];
    double u[FOUR_TURNING_WS_NW];       /* multipliers by working position */
    int active[FOUR_TURNING_WS_NW];     /* codes: [0,NV) lower, [NV,2NV) upper bounds, 2NV + live row */
    int nact;
    int iter;                  /* add/drop steps of the last solve */
    /* settings */
    int max_iter;
    double feas_tol, dep_tol;
    /* private */
    int factored;
    int pos[2 * FOUR_TURNING_WS_NV    + FOUR_TURNING_WS_NR];      /* working position of a code, or -1 */
    double lq[FOUR_TURNING_WS_NLQ];                    /* Riccati, per robot, stage: (R + B'PB)^-1 */
    double qux[FOUR_TURNING_WS_NV    * FOUR_TURNING_WS_NX];       /* ... and K = (R + B'PB)^-1 B'PA */
    double L[FOUR_TURNING_WS_NW * (FOUR_TURNING_WS_NW + 1) / 2];   /* Cholesky factor of C_W H^-1 C_W': its rows
                                               * 0..i packed one after the other */
    double wp[2 * FOUR_TURNING_WS_QS_NBLK_];              /* H^-1 of the normal being added (on its one or
                                               * two blocks); between steps a row's normal */
    double v[FOUR_TURNING_WS_NW], r[FOUR_TURNING_WS_NW], y[FOUR_TURNING_WS_NW];      /* scratch of the working set (r and
                                               * y also hold a drop's Givens rotations) */
    double z[FOUR_TURNING_WS_NV];                     /* primal step */
    double dX[FOUR_TURNING_WS_M * FOUR_TURNING_WS_N * FOUR_TURNING_WS_NX];   /* state responses (scratch: of x or a step;
                                               * a step's row weights) */
    double dXp[2 * FOUR_TURNING_WS_N * FOUR_TURNING_WS_NX];     /* ... of wp, on its one or two robots */
    unsigned char touched[FOUR_TURNING_WS_M];          /* blocks a step changed */
};

#undef FOUR_TURNING_WS_QS_NBLK_
#undef FOUR_TURNING_WS_QS_TYPE
#undef FOUR_TURNING_WS_NV
#undef FOUR_TURNING_WS_NLQ
