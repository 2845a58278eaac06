/* The structured QP (c_runtime/mrs_qps.inc) instantiated for a small team, with plain entry
 * points for tests/test_c_runtime_qps.py (cffi): M = 4 robots, NX = 3 states, N = 5 stages,
 * room for 48 rows and a working set of 48. Every robot has NU = 2 speeds; built with
 * -DSHIM_OWN_SPEEDS the robots have 2, 1, 3 and 2 (NU = 3 the most), and the robot of a
 * variable is found by mrs_qps.inc's own search instead of the uniform division. */
#include <math.h>
#include <string.h>

#include "mrs_qp.h"
#include "mrs_status.h"

#define SHIM_M 4
#define SHIM_NX 3
#define SHIM_N 5
#define SHIM_NR 48
#define SHIM_NW 48
#ifdef SHIM_OWN_SPEEDS
#define SHIM_NU 3
#define SHIM_MNU 8
int shim_nur[SHIM_M] = { 2, 1, 3, 2 };
static const int shim_uo[SHIM_M] = { 0, 2, 3, 6 };
#define NUR(i) shim_nur[i]
#define VO(i) (SHIM_N * shim_uo[i])
#else
#define SHIM_NU 2
#define SHIM_MNU (SHIM_M * SHIM_NU)
int shim_nur[SHIM_M] = { SHIM_NU, SHIM_NU, SHIM_NU, SHIM_NU };
#define NUR(i) SHIM_NU
#define VO(i) ((i) * SHIM_N * SHIM_NU)
#define QS_BLOCK_OF(v) ((v) / (SHIM_N * SHIM_NU))
#endif
#define SHIM_NV (SHIM_N * SHIM_MNU)

#define MRS_WS_QS_TYPE shim_qs
#define MRS_WS_M SHIM_M
#define MRS_WS_NX SHIM_NX
#define MRS_WS_NU SHIM_NU
#define MRS_WS_NV SHIM_NV
#define MRS_WS_N SHIM_N
#define MRS_WS_NR SHIM_NR
#define MRS_WS_NW SHIM_NW
#include "mrs_qps_workspace.inc"

typedef struct shim_qs shim_qs;
#define QS shim_qs
#define QS_FN(name) qs_##name
#define M SHIM_M
#define NX SHIM_NX
#define NU SHIM_NU
#define NBLKR(i) (SHIM_N * NUR(i))
#define NV SHIM_NV
#define N SHIM_N
#define NR SHIM_NR
#define NW SHIM_NW
#include "mrs_qps.inc"

#define RS (SHIM_M * SHIM_N)

int shim_dims[6] = { SHIM_M, SHIM_NX, SHIM_NU, SHIM_N, SHIM_NR, SHIM_NW };

static shim_qs qs;
static double A[RS * SHIM_NX * SHIM_NX], B[RS * SHIM_NX * SHIM_NU], W[RS * SHIM_NX],
              R[SHIM_MNU];
static const qs_model model = { A, B, W, R };

void shim_init(void) { qs_init(&qs); }

/* The robots' model (layouts of mrs_qps.inc: B in slots of NX x NU, R robot after robot), then
 * the Riccati factors. */
int shim_factor(const double *a, const double *b, const double *w, const double *r)
{
    memcpy(A, a, sizeof(A));
    memcpy(B, b, sizeof(B));
    memcpy(W, w, sizeof(W));
    memcpy(R, r, sizeof(R));
    return qs_factor(&qs, &model);
}

void shim_set(int nrow, const int *ra, const int *rb, const int *rk, const double *ja,
              const double *jb)
{
    int r;
    qs.nrow = nrow;
    memcpy(qs.ra, ra, sizeof(int) * (size_t)nrow);
    memcpy(qs.rb, rb, sizeof(int) * (size_t)nrow);
    memcpy(qs.rk, rk, sizeof(int) * (size_t)nrow);
    memcpy(qs.ja, ja, sizeof(double) * (size_t)nrow * SHIM_NX);
    memcpy(qs.jb, jb, sizeof(double) * (size_t)nrow * SHIM_NX);
    for (r = 0; r < nrow; ++r) qs.anrm[r] = -1.0;   /* computed when needed */
}

int shim_warm(int nw, const int *codes) { return qs_warm(&qs, &model, nw, codes); }

int shim_solve(const double *g, const double *b, const double *lb, const double *ub, int max_iter)
{
    qs.max_iter = max_iter;
    return qs_solve(&qs, &model, g, b, lb, ub);
}

double shim_half_quad(const double *y) { return qs_half_quad(&qs, &model, y); }

/* H^-1 v for robot i (the Riccati sweep), in place. */
void shim_block_solve(int i, double *v) { qs_blk_solve(&qs, &model, i, v); }

int shim_result(double *x, double *u, int *active, int *iter)
{
    memcpy(x, qs.x, sizeof(qs.x));
    memcpy(u, qs.u, sizeof(double) * (size_t)qs.nact);
    memcpy(active, qs.active, sizeof(int) * (size_t)qs.nact);
    *iter = qs.iter;
    return qs.nact;
}
