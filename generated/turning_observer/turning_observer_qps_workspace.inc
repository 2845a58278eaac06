/* The structured QP's state (turning_observer_qps.inc), for the dimensions the including header defines
 * (the names turning_observer_nmpc_workspace.inc reads too):
 *   TURNING_OBSERVER_WS_QS_TYPE  the struct's tag;  TURNING_OBSERVER_WS_M, _NX, _NU, _N  blocks (robots), states, most
 *                speeds of a robot, stages;  TURNING_OBSERVER_WS_NV  variables (the robots' own speeds times N)
 *   TURNING_OBSERVER_WS_NR    capacity of live rows;  TURNING_OBSERVER_WS_NW  capacity of the working set
 *   TURNING_OBSERVER_WS_NLQ   (optional) doubles of the Riccati factors (R + B'PB)^-1: N times the sum of the
 *                robots' own speeds squared (default M N NU^2, robot i's at i N NU^2: QS_LQO)
 * Included by the NMPC's header before turning_observer_nmpc_workspace.inc (and by tests); TURNING_OBSERVER_WS_QS_TYPE,
 * TURNING_OBSERVER_WS_NV and TURNING_OBSERVER_WS_NLQ are undefined at the end, the others are left to
 * turning_observer_nmpc_workspace.inc (which undefines them).
 * Variables: robot i, stage j, speed c at QS_VO(i) + j*QS_NUR(i) + c (turning_observer_qps.inc); the
 * Riccati factors are each robot's own sizes (lq at QS_LQO(i), qux at NX QS_VO(i)), wp in
 * slots of the most speeds. A live row r acts on robot ra[r]
 * (and rb[r] >= 0) through the states of stage rk[r]: row'x = ja' dX_a + jb' dX_b, dX the
 * robot's linearised states driven by its speeds.
 * Memory: the working set's Schur factor is its lower triangle only, NW (NW + 1) / 2 doubles;
 * H^-1 of the working normals is never stored (the Riccati sweeps give it when needed), so
 * nothing but L grows with NW faster than NW. */
#define TURNING_OBSERVER_WS_QS_NBLK_ (TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NU)
#ifndef TURNING_OBSERVER_WS_NLQ
#define TURNING_OBSERVER_WS_NLQ (TURNING_OBSERVER_WS_M * TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NU * TURNING_OBSERVER_WS_NU)
#endif

struct TURNING_OBSERVER_WS_QS_TYPE {
    /* live rows (set by the owner; anrm[r] = -1 for a new row) */
    int nrow;
    int ra[TURNING_OBSERVER_WS_NR], rb[TURNING_OBSERVER_WS_NR], rk[TURNING_OBSERVER_WS_NR];
    double ja[TURNING_OBSERVER_WS_NR * TURNING_OBSERVER_WS_NX], jb[TURNING_OBSERVER_WS_NR * TURNING_OBSERVER_WS_NX];
    double anrm[TURNING_OBSERVER_WS_NR];    /* Euclidean norm of each row's normal (< 0: not computed yet) */
    double ax[TURNING_OBSERVER_WS_NR];      /* row'x at the iterate */
    /* results */
    double x[TURNING_OBSERVER_WS_NV];
    double u[TURNING_OBSERVER_WS_NW];       /* multipliers by working position */
    int active[TURNING_OBSERVER_WS_NW];     /* codes: [0,NV) lower, [NV,2NV) upper bounds, 2NV + live row */
    int nact;
    int iter;                  /* add/drop steps of the last solve */
    /* settings */
    int max_iter;
    double feas_tol, dep_tol;
    /* private */
    int factored;
    int pos[2 * TURNING_OBSERVER_WS_NV    + TURNING_OBSERVER_WS_NR];      /* working position of a code, or -1 */
    double lq[TURNING_OBSERVER_WS_NLQ];                    /* Riccati, per robot, stage: (R + B'PB)^-1 */
    double qux[TURNING_OBSERVER_WS_NV    * TURNING_OBSERVER_WS_NX];       /* ... and K = (R + B'PB)^-1 B'PA */
    double L[TURNING_OBSERVER_WS_NW * (TURNING_OBSERVER_WS_NW + 1) / 2];   /* Cholesky factor of C_W H^-1 C_W': its rows
                                               * 0..i packed one after the other */
    double wp[2 * TURNING_OBSERVER_WS_QS_NBLK_];              /* H^-1 of the normal being added (on its one or
                                               * two blocks); between steps a row's normal */
    double v[TURNING_OBSERVER_WS_NW], r[TURNING_OBSERVER_WS_NW], y[TURNING_OBSERVER_WS_NW];      /* scratch of the working set (r and
                                               * y also hold a drop's Givens rotations) */
    double z[TURNING_OBSERVER_WS_NV];                     /* primal step */
    double dX[TURNING_OBSERVER_WS_M * TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NX];   /* state responses (scratch: of x or a step;
                                               * a step's row weights) */
    double dXp[2 * TURNING_OBSERVER_WS_N * TURNING_OBSERVER_WS_NX];     /* ... of wp, on its one or two robots */
    unsigned char touched[TURNING_OBSERVER_WS_M];          /* blocks a step changed */
};

#undef TURNING_OBSERVER_WS_QS_NBLK_
#undef TURNING_OBSERVER_WS_QS_TYPE
#undef TURNING_OBSERVER_WS_NV
#undef TURNING_OBSERVER_WS_NLQ
