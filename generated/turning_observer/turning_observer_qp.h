/* Dual active-set QP solver (Goldfarb-Idnani) for the NMPC of a robot team.
 *
 * Usage (no memory is allocated; nothing is global):
 *   once:        turning_observer_qp_init(&qp, n, m, nblk, bsz, dwork, iwork),
 *   preparation: turning_observer_qp_factor(H) then turning_observer_qp_warm(A, previous active set),
 *   feedback:    turning_observer_qp_solve(g, A, b, lb, ub) with the very A given to turning_observer_qp_warm (the
 *                working set's factorisation and the rows' block pattern are built from it).
 * Calling turning_observer_qp_solve again without turning_observer_qp_factor warm-starts from the last active set
 * (valid while H and A are unchanged). A warm working set that is exactly the optimal one
 * costs one pass: x0 = -H^-1 g by blocks, O(n nact) for the working set, A x, a scan.
 *
 * The problem:
 *   minimize    0.5 x'Hx + g'x
 *   subject to  lb <= x <= ub   (a bound with |value| >= TURNING_OBSERVER_QP_INF is absent)
 *               A x <= b        (m dense rows, row-major m x n; b >= TURNING_OBSERVER_QP_INF: row absent)
 *
 * H is symmetric positive definite and block-diagonal: nblk blocks of sizes bsz[], packed one
 * after the other, each row-major; only the lower triangle of a block is read.
 *
 * Constraint codes: c in [0,n) is the lower bound of x[c], [n,2n) the upper bound of x[c-n],
 * [2n,2n+m) the general row c-2n.
 *
 * Multipliers (all >= 0) satisfy the stationarity condition
 *   H x + g - lam[0..n) + lam[n..2n) + A' lam[2n..2n+m) = 0.
 *
 * Tolerances: a constraint is violated when, with its normal a (unit for bounds) and bound
 * value b, a'x - b > feas_tol * (|a| + |b|) (default feas_tol = 1e-9, i.e. relative to the row
 * scale); a new normal is taken as linearly dependent on the working set when its component
 * outside the span of the active normals, measured in the H^-1 metric, is below dep_tol
 * (default 1e-10) times its full size. */
#ifndef TURNING_OBSERVER_QP_H
#define TURNING_OBSERVER_QP_H

#include <stddef.h>

#include "turning_observer_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TURNING_OBSERVER_QP_INF 1e20
/* At most this many column segments per general row are kept to skip zero blocks. */
#define TURNING_OBSERVER_QP_NSEG 4
/* Workspace sizes (compile-time constants for literal n, m): doubles and ints. */
#define TURNING_OBSERVER_QP_DWORK(n, m) (3 * (n) * (n) + 8 * (n) + 3 * (m) + 8)
#define TURNING_OBSERVER_QP_IWORK(n, m) (10 * (n) + (2 * TURNING_OBSERVER_QP_NSEG + 2) * (m) + 8)

typedef struct turning_observer_qp turning_observer_qp;

/* Lays the solver out in dwork[TURNING_OBSERVER_QP_DWORK(n, m)] and iwork[TURNING_OBSERVER_QP_IWORK(n, m)]; bsz is copied.
 * Bad dimensions leave it unusable: every later call returns TURNING_OBSERVER_QP_BAD_INPUT. */
void turning_observer_qp_init(turning_observer_qp *qp, int n, int m, int nblk, const int *bsz, double *dwork, int *iwork);
/* Cholesky factorisation of each block of H, J = L^-T and the block inverses; clears the
 * working set. TURNING_OBSERVER_QP_NOT_CONVEX if a block is not (numerically) positive definite: a pivot
 * below 1e-14 times its diagonal entry.
 * Returns TURNING_OBSERVER_OK, TURNING_OBSERVER_QP_NOT_CONVEX, TURNING_OBSERVER_QP_BAD_INPUT (H NULL or not finite). */
int turning_observer_qp_factor(turning_observer_qp *qp, const double *H);
/* Records which blocks each row of A touches (called by turning_observer_qp_warm, and by turning_observer_qp_solve
 * when no warm start followed the last factorisation).
 * Returns TURNING_OBSERVER_OK, TURNING_OBSERVER_QP_BAD_INPUT (not factored, A NULL). */
int turning_observer_qp_set_rows(turning_observer_qp *qp, const double *A);
/* Adds the constraints working[0..nw) to the factorisation (uses only A). Codes that are out
 * of range, duplicate, contradictory (both bounds of one variable) or linearly dependent on
 * those already added are skipped.
 * Returns TURNING_OBSERVER_OK, TURNING_OBSERVER_QP_BAD_INPUT (not factored, working NULL). */
int turning_observer_qp_warm(turning_observer_qp *qp, const double *A, int nw, const int *working);
/* Solves from the current working set; lb, ub may be NULL (no bounds), A and b may be NULL if
 * m = 0. With TURNING_OBSERVER_OK x, lam and the active set are the solution; with any other status x is
 * the last iterate (not a solution) and the working set stays consistent for the next call.
 * Returns TURNING_OBSERVER_OK, TURNING_OBSERVER_QP_INFEASIBLE, TURNING_OBSERVER_QP_MAX_ITER, TURNING_OBSERVER_QP_BAD_INPUT (not factored, NULL or
 * NaN data). */
int turning_observer_qp_solve(turning_observer_qp *qp, const double *g, const double *A, const double *b,
                 const double *lb, const double *ub);

/* Sizes for callers that cannot use the macros (e.g. through a foreign function interface). */
size_t turning_observer_qp_sizeof(void);
int turning_observer_qp_dwork_len(int n, int m);
int turning_observer_qp_iwork_len(int n, int m);

/* The solver's state: pointers into the caller's dwork and iwork (set by turning_observer_qp_init). */
struct turning_observer_qp {
    /* public: results */
    double *x;      /* [n] solution */
    double *lam;    /* [2n+m] multiplier of every constraint code, 0 when inactive */
    int *active;    /* [nact] codes of the active (working) set */
    int nact;       /* size of the active set */
    int iter;       /* add/drop steps of the last turning_observer_qp_solve (0: warm set was optimal) */
    /* public: settings (set by turning_observer_qp_init, may be changed afterwards) */
    int max_iter;   /* default 10 (n + m); reaching it is a failure (TURNING_OBSERVER_QP_MAX_ITER) */
    double feas_tol; /* default 1e-9, see above */
    double dep_tol;  /* default 1e-10, see above */
    /* private */
    int n, m, nblk;
    int valid;      /* 0 after bad dimensions in turning_observer_qp_init */
    int factored;   /* H factored since init */
    int rows_ok;    /* row segments computed since the last factorisation */
    double *J;      /* [n*n] column-major, J = L^-T Q, columns addressed through colp */
    double *R;      /* [n*n] column-major upper triangle, R = J1' N */
    double *Hinv;   /* [sum bsz^2] inverses of the blocks (their Cholesky factors in factor) */
    double *u;      /* [n] multipliers by active position */
    double *d;      /* [n] J' n_p of the constraint being added */
    double *r;      /* [n] R^-1 d1, also scratch */
    double *w;      /* [n] scratch */
    double *ax;     /* [m] A x */
    double *anrm;   /* [m] Euclidean norms of the rows of A */
    int *bstart;    /* [nblk+1] first variable of each block */
    int *loff;      /* [nblk+1] offset of each block in Hinv */
    int *colp;      /* [n] logical column of J -> stored column */
    int *lo, *hi;   /* [n] rows outside [lo, hi) of a stored column of J are zero */
    int *acc;       /* [n] scratch */
    int *pos;       /* [2n+m] position of a code in active[], or -1 */
    int *nseg;      /* [m] number of segments of each row */
    int *seg;       /* [2*TURNING_OBSERVER_QP_NSEG*m] [begin, end) column segments holding a row's nonzeros */
};

#ifdef __cplusplus
}
#endif

#endif
