/* The structured QP's state (mhe_vs_ekf_qps.inc), for the dimensions the including header defines:
 *   MHE_VS_EKF_QS_TYPE  the struct's tag;  MHE_VS_EKF_QS_M, _NX, _NU, _N  blocks (robots), states, most speeds
 *                of a robot, stages;  MHE_VS_EKF_QS_NV  variables (the robots' own speeds times N)
 *   MHE_VS_EKF_QS_NR    capacity of live rows;  MHE_VS_EKF_QS_NW  capacity of the working set
 *   MHE_VS_EKF_QS_NLQ   (optional) doubles of the Riccati factors (R + B'PB)^-1: N times the sum of the
 *                robots' own speeds squared (default M N NU^2, robot i's at i N NU^2: QS_LQO)
 * Included by the NMPC's header (and by tests); the parameters are undefined at the end.
 * Variables: robot i, stage j, speed c at QS_VO(i) + j*QS_NUR(i) + c (mhe_vs_ekf_qps.inc); the
 * Riccati factors are each robot's own sizes (lq at QS_LQO(i), qux at NX QS_VO(i)), wp in
 * slots of the most speeds. A live row r acts on robot ra[r]
 * (and rb[r] >= 0) through the states of stage rk[r]: row'x = ja' dX_a + jb' dX_b, dX the
 * robot's linearised states driven by its speeds.
 * Memory: the working set's Schur factor is its lower triangle only, NW (NW + 1) / 2 doubles;
 * H^-1 of the working normals is never stored (the Riccati sweeps give it when needed), so
 * nothing but L grows with NW faster than NW. */
#define MHE_VS_EKF_QS_NBLK_ (MHE_VS_EKF_QS_N * MHE_VS_EKF_QS_NU)
#define MHE_VS_EKF_QS_NV_ MHE_VS_EKF_QS_NV
#ifndef MHE_VS_EKF_QS_NLQ
#define MHE_VS_EKF_QS_NLQ (MHE_VS_EKF_QS_M * MHE_VS_EKF_QS_N * MHE_VS_EKF_QS_NU * MHE_VS_EKF_QS_NU)
#endif

struct MHE_VS_EKF_QS_TYPE {
    /* live rows (set by the owner; anrm[r] = -1 for a new row) */
    int nrow;
    int ra[MHE_VS_EKF_QS_NR], rb[MHE_VS_EKF_QS_NR], rk[MHE_VS_EKF_QS_NR];
    double ja[MHE_VS_EKF_QS_NR * MHE_VS_EKF_QS_NX], jb[MHE_VS_EKF_QS_NR * MHE_VS_EKF_QS_NX];
    double anrm[MHE_VS_EKF_QS_NR];    /* Euclidean norm of each row's normal (< 0: not computed yet) */
    double ax[MHE_VS_EKF_QS_NR];      /* row'x at the iterate */
    /* results */
    double x[MHE_VS_EKF_QS_NV_];
    double u[MHE_VS_EKF_QS_NW];       /* multipliers by working position */
    int active[MHE_VS_EKF_QS_NW];     /* codes: [0,NV) lower, [NV,2NV) upper bounds, 2NV + live row */
    int nact;
    int iter;                  /* add/drop steps of the last solve */
    /* settings */
    int max_iter;
    double feas_tol, dep_tol;
    /* private */
    int factored;
    int pos[2 * MHE_VS_EKF_QS_NV_ + MHE_VS_EKF_QS_NR];      /* working position of a code, or -1 */
    double lq[MHE_VS_EKF_QS_NLQ];                    /* Riccati, per robot, stage: (R + B'PB)^-1 */
    double qux[MHE_VS_EKF_QS_NV_ * MHE_VS_EKF_QS_NX];       /* ... and K = (R + B'PB)^-1 B'PA */
    double L[MHE_VS_EKF_QS_NW * (MHE_VS_EKF_QS_NW + 1) / 2];   /* Cholesky factor of C_W H^-1 C_W': its rows
                                               * 0..i packed one after the other */
    double wp[2 * MHE_VS_EKF_QS_NBLK_];              /* H^-1 of the normal being added (on its one or
                                               * two blocks); between steps a row's normal */
    double v[MHE_VS_EKF_QS_NW], r[MHE_VS_EKF_QS_NW], y[MHE_VS_EKF_QS_NW];      /* scratch of the working set (r and
                                               * y also hold a drop's Givens rotations) */
    double z[MHE_VS_EKF_QS_NV_];                     /* primal step */
    double dX[MHE_VS_EKF_QS_M * MHE_VS_EKF_QS_N * MHE_VS_EKF_QS_NX];   /* state responses (scratch: of x or a step;
                                               * a step's row weights) */
    double dXp[2 * MHE_VS_EKF_QS_N * MHE_VS_EKF_QS_NX];     /* ... of wp, on its one or two robots */
    unsigned char touched[MHE_VS_EKF_QS_M];          /* blocks a step changed */
};

#undef MHE_VS_EKF_QS_NBLK_
#undef MHE_VS_EKF_QS_NV_
#undef MHE_VS_EKF_QS_TYPE
#undef MHE_VS_EKF_QS_M
#undef MHE_VS_EKF_QS_NX
#undef MHE_VS_EKF_QS_NU
#undef MHE_VS_EKF_QS_NV
#undef MHE_VS_EKF_QS_N
#undef MHE_VS_EKF_QS_NR
#undef MHE_VS_EKF_QS_NW
#undef MHE_VS_EKF_QS_NLQ
