/* The structured QP (c_runtime/mrs_qps.inc) with a working set smaller than its variables
 * (NW = 6 of NV = 24), as a team whose working-set capacity is WORKING_SET_MAX: QPs whose
 * solution needs more active constraints than that end as the iteration cap does
 * (MRS_QP_MAX_ITER, which the NMPC reports as CAPPED), before the count runs out, with a
 * working set that is consistent (its packed Schur factor is C_W H^-1 C_W', its multipliers
 * non-negative) and goes on being used: warm starts from it and from more codes than fit;
 * drops from the middle, front and end keep the packed factor the working set's; a later QP
 * that fits solves, from a wrong warm set as from none. Every index into the capacity-sized
 * arrays is checked (QS_ASSERT); test_c_runtime.py also runs this program under
 * AddressSanitizer and UBSan. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "mrs_qp.h"
#include "mrs_status.h"

#define T_M 2
#define T_NX 3
#define T_NU 2
#define T_N 6
#define T_NV (T_M * T_N * T_NU)
#define T_NR 8
#define T_NW 6   /* the working set's capacity, a quarter of the variables */

static int assert_failures = 0;

#define MRS_WS_M T_M
#define MRS_WS_NX T_NX
#define MRS_WS_NU T_NU
#define MRS_WS_NV T_NV
#define MRS_WS_N T_N
#define MRS_WS_NR T_NR
#define MRS_WS_QS_TYPE small_qs
#define MRS_WS_NW T_NW
#include "mrs_qps_workspace.inc"

typedef struct small_qs small_qs;
#define QS small_qs
#define QS_FN(name) small_##name
#define M T_M
#define NX T_NX
#define NU T_NU
#define NUR(i) T_NU
#define VO(i) ((i) * T_N * T_NU)
#define NBLKR(i) (T_N * T_NU)
#define NV T_NV
#define N T_N
#define NR T_NR
#define NW T_NW
#define QS_ASSERT(c) ((void)((c) ? 0 : ++assert_failures))
#include "mrs_qps.inc"

#define RS (T_M * T_N)

static double A[RS * T_NX * T_NX], B[RS * T_NX * T_NU], W[RS * T_NX], R[T_M * T_NU];
static double g[T_NV], lb[T_NV], ub[T_NV], b[T_NR];
static unsigned long long lcg = 12345;

static double rnd(void)   /* uniform in [-1, 1) */
{
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(lcg >> 11) / 4503599627370496.0 - 1.0;
}

static void model(void)
{
    int i, l;
    for (i = 0; i < RS; ++i) {
        for (l = 0; l < T_NX * T_NX; ++l) A[i * T_NX * T_NX + l] = (l % (T_NX + 1) == 0) + 0.2 * rnd();
        for (l = 0; l < T_NX * T_NU; ++l) B[i * T_NX * T_NU + l] = 0.5 * rnd();
        for (l = 0; l < T_NX; ++l) W[i * T_NX + l] = 1.0 + 0.5 * rnd();
    }
    for (l = 0; l < T_M * T_NU; ++l) R[l] = 0.2;
}

/* rows: each robot's states at a stage, pairs and single robots */
static void rows(int *ra, int *rb, int *rk, double *ja, double *jb)
{
    int r, l;
    for (r = 0; r < T_NR; ++r) {
        ra[r] = r % T_M;
        rb[r] = r % 3 == 0 ? -1 : 1 - ra[r];
        rk[r] = 1 + r % T_N;
        for (l = 0; l < T_NX; ++l) {
            ja[r * T_NX + l] = rnd();
            jb[r * T_NX + l] = rnd();
        }
        b[r] = 1e3;   /* far: the bounds are what the solutions need */
    }
}

/* |(L L')_jl - c_j' H^-1 c_l| over the working set, relative to the largest entry */
static double factor_error(small_qs *q, const qs_model *md)
{
    double cj[2 * T_N * T_NU], cl[2 * T_N * T_NU], worst = 0.0, scale = 0.0;
    int j, l, s, t, k;
    for (j = 0; j < q->nact; ++j) {
        for (l = 0; l <= j; ++l) {
            const double *lj = q->L + (size_t)j * (j + 1) / 2, *ll = q->L + (size_t)l * (l + 1) / 2;
            double ref = 0.0, got = 0.0;
            for (k = 0; k <= l; ++k) got += lj[k] * ll[k];
            qs_normal(q, md, q->active[j], cj);
            qs_normal(q, md, q->active[l], cl);
            for (s = 0; s < 2; ++s) {   /* c_j' H^-1 c_l over the blocks both touch */
                const int bj = qs_block(q, q->active[j], s);
                if (bj < 0) continue;
                for (t = 0; t < 2; ++t) {
                    double w[T_N * T_NU];
                    if (qs_block(q, q->active[l], t) != bj) continue;
                    memcpy(w, cl + t * T_N * T_NU, sizeof(w));
                    qs_blk_solve(q, md, bj, w);
                    for (k = 0; k < T_N * T_NU; ++k) ref += cj[s * T_N * T_NU + k] * w[k];
                }
            }
            if (fabs(ref) > scale) scale = fabs(ref);
            if (fabs(got - ref) > worst) worst = fabs(got - ref);
        }
    }
    return scale > 0.0 ? worst / scale : worst;
}

static int all_finite(int n, const double *v)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

int main(void)
{
    static small_qs sq;
    const qs_model md = { A, B, W, R };
    int codes[T_NV + 4], k, st;
    double xcold[T_NV];

    model();
    small_init(&sq);
    rows(sq.ra, sq.rb, sq.rk, sq.ja, sq.jb);
    sq.nrow = T_NR;
    for (k = 0; k < T_NR; ++k) sq.anrm[k] = -1.0;
    sq.max_iter = 1000;
    /* a far optimum (every speed pushed out) and a tight box: every variable's bound active */
    for (k = 0; k < T_NV; ++k) {
        g[k] = 20.0 * (k % 2 ? 1.0 : -1.0) + rnd();
        lb[k] = -0.1;
        ub[k] = 0.1;
    }

    /* 1. the working set fills: the capacity ends the QP, long before the count would */
    CHECK_INT(small_factor(&sq, &md), MRS_OK);
    st = small_solve(&sq, &md, g, b, lb, ub);
    CHECK_INT(st, MRS_QP_MAX_ITER);
    CHECK_INT(sq.nact, T_NW);
    CHECK(sq.iter < 1000);
    CHECK(factor_error(&sq, &md) < 1e-10);
    CHECK(all_finite(T_NV, sq.x));
    for (k = 0; k < sq.nact; ++k) CHECK(sq.u[k] >= 0.0);
    /* 2. warm from the full set (the NMPC's next sample): again the capacity, safely */
    st = small_solve(&sq, &md, g, b, lb, ub);
    CHECK_INT(st, MRS_QP_MAX_ITER);
    CHECK(sq.nact <= T_NW);
    CHECK(factor_error(&sq, &md) < 1e-10);
    /* 3. a warm start with more codes than fit keeps the first that fit */
    for (k = 0; k < T_NV + 4; ++k) codes[k] = k < T_NV ? (k % 2 ? k : T_NV + k) : 2 * T_NV + k - T_NV;
    CHECK_INT(small_factor(&sq, &md), MRS_OK);
    CHECK_INT(small_warm(&sq, &md, T_NV + 4, codes), MRS_OK);
    CHECK_INT(sq.nact, T_NW);
    CHECK(factor_error(&sq, &md) < 1e-10);

    /* 4. drops from the middle, the front and the end of a full set: the packed factor's rows
     * turned by Givens rotations stay the factor of the codes left, in their order */
    {
        static const int drop_at[3] = { 2, 0, 3 };
        int left[T_NW], n, d, j;
        CHECK_INT(sq.nact, T_NW);
        for (d = 0; d < 3; ++d) {
            n = sq.nact;
            for (j = 0, k = 0; j < n; ++j)
                if (j != drop_at[d]) left[k++] = sq.active[j];
            qs_drop(&sq, drop_at[d], NULL);
            CHECK_INT(sq.nact, n - 1);
            for (j = 0; j < sq.nact; ++j) CHECK_INT(sq.active[j], left[j]);
            for (j = 0; j < sq.nact; ++j) CHECK_INT(sq.pos[sq.active[j]], j);
            CHECK(factor_error(&sq, &md) < 1e-10);
        }
    }

    /* 5. a QP that fits (five bounded variables, tight rows) after the full ones: from the
     * wrong warm set left there and from a wrong one of its own (each bound on the other side)
     * the drops of the packed factor lead to the cold solution */
    for (k = 0; k < T_NV; ++k) {
        lb[k] = k % 5 == 0 ? -0.1 : -MRS_QP_INF;
        ub[k] = k % 5 == 0 ? 0.1 : MRS_QP_INF;
    }
    CHECK_INT(small_factor(&sq, &md), MRS_OK);
    CHECK_INT(small_solve(&sq, &md, g, b, lb, ub), MRS_OK);
    CHECK(sq.nact >= 3 && sq.nact <= T_NW);
    memcpy(xcold, sq.x, sizeof(xcold));
    for (k = 0; k < sq.nact; ++k) {
        const int c = sq.active[k];
        codes[k] = c < T_NV ? c + T_NV : (c < 2 * T_NV ? c - T_NV : c);
    }
    codes[sq.nact] = 2 * T_NV + 1;   /* and a row the solution does not need */
    st = sq.nact + 1;
    CHECK_INT(small_factor(&sq, &md), MRS_OK);
    CHECK_INT(small_warm(&sq, &md, st, codes), MRS_OK);
    CHECK(sq.nact >= 3);
    CHECK(factor_error(&sq, &md) < 1e-10);
    CHECK_INT(small_solve(&sq, &md, g, b, lb, ub), MRS_OK);
    CHECK(sq.iter > 0);
    CHECK(factor_error(&sq, &md) < 1e-10);   /* after the drops */
    CHECK(small_half_quad(&sq, &md, sq.x) > 0.0);
    CHECK_ARRAY_NEAR(T_NV, sq.x, xcold, 1e-9, "warm from a wrong set = cold");
    CHECK_INT(assert_failures, 0);
    return check_report("test_qps_capacity");
}
