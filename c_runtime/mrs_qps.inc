/* Structured dual active-set QP (Goldfarb-Idnani, range-space form) of the condensed team NMPC:
 *
 *   minimize    0.5 x'Hx + g'x
 *   subject to  lb <= x <= ub              (a bound with |value| >= MRS_QP_INF is absent)
 *               row_r'x <= b_r, r < nrow   (live collision rows; b >= MRS_QP_INF: absent)
 *
 * x holds each robot's speed changes u_0..u_N-1; robot i's linearised states follow
 * dX_k+1 = A_k dX_k + B_k u_k from dX_0 = 0, and H is block-diagonal: robot i's block is the
 * Hessian of sum_k=1..N 0.5 dX_k' W_k dX_k + sum_k 0.5 u_k' R u_k (W_k, R diagonal), i.e. the
 * condensed Gamma' W Gamma + R, never formed: H_i^-1 v is one Riccati sweep back and forth over
 * the stages, O(N (NX + NU)^2), factored once per preparation in O(N (NX + NU)^3). A row acts on
 * one or two robots at one stage: row'x = ja' dX_a,k + jb' dX_b,k; its normal on a robot is
 * B_j' A_j+1' ... A_k-1' J, by a backward recursion, and row values come from forward state
 * responses: nothing is O(N^2) per robot or O(n^2) over the team. With C_W the working set's
 * normals (bounds as unit normals) the Schur complement S = C_W H^-1 C_W' is kept as its
 * Cholesky factor (the lower triangle, packed), grown by one row per added constraint and
 * shrunk by Givens rotations (O(nw^2)). H^-1 C_W' is never stored: a new normal's couplings
 * C_W H^-1 c_p are C_W applied to H^-1 c_p (a bound reads it, a row the states it drives), and
 * a step H^-1 C_W' r is one backward sweep gathering the rows' weights and one Riccati solve per
 * robot it touches; so the memory that grows with the working set is its factor alone.
 *
 * Same problem, statuses, tolerances and multipliers as mrs_qp.h (stationarity
 * H x + g - lam_lb + lam_ub + sum_r lam_r row_r = 0); the working set is capped at NW
 * constraints: adding one more ends the solve like its iteration cap (MRS_QP_MAX_ITER).
 *
 * Included after <math.h>, <string.h> and the definitions of (the NMPC's own names: the
 * NMPC's generated source includes this file through mrs_qp_structured.inc):
 *   QS            the state's type (mrs_qps_workspace.inc);  QS_FN(name)  a function's name
 *   M NX NU N NR NW   robots, states, most speeds of a robot, stages, row and set capacities
 *   NUR(i)        robot i's own speeds;  VO(i)  its first variable;  NBLKR(i) = N NUR(i)
 *   NV            variables (sum of NBLKR(i));  QS_BLOCK_OF(v)  (optional) the robot of
 *                 variable v, e.g. v / (N NU) when all robots have the same speeds (default:
 *                 a search over VO)
 *   QS_ASSERT(c)  (optional) checks an index against a capacity (default: nothing; the tests
 *                 count what fails)
 *   QS_LQO(i)     (optional, with MRS_WS_NLQ of the state) the first of robot i's Riccati
 *                 factors in lq: N times the squares of the earlier robots' own speeds (default
 *                 i N NU^2: every robot in slots of the most speeds)
 * Variables: robot i, stage j, speed c at VO(i) + j NUR(i) + c.
 * The model (qs_model): A[(i N + k) NX NX] row-major for stage k = 0..N-1; B in slots of
 * NX NU, robot i's at (i N + k) NX NU, row-major NX x NUR(i); W[(i N + k - 1) NX] the
 * state weights of stage k = 1..N; R the speed weights, robot i's at VO(i) / N.
 * Codes: [0,NV) lower bound of x[c], [NV,2NV) upper bound of x[c-NV], 2NV + r live row r. */
#define QS_NBLK (N * NU)   /* most variables of a robot: the slots' stride */
#define QS_CODES (2 * NV + NR)
#define QS_A(md, i, k) ((md)->A + (size_t)((i) * N + (k)) * NX * NX)
#define QS_B(md, i, k) ((md)->B + (size_t)((i) * N + (k)) * NX * NU)
#define QS_W(md, i, k) ((md)->W + (size_t)((i) * N + (k) - 1) * NX)
#define QS_R(md, i) ((md)->R + VO(i) / N)
#ifndef QS_LQO
#define QS_LQO(i) ((i) * N * NU * NU)
#endif
#ifndef QS_ASSERT
#define QS_ASSERT(c) ((void)0)
#endif
/* Robot i's Riccati factors of stage k: (R + B'PB)^-1 (its own NUR(i) x NUR(i)) and K. */
#define QS_LQ(q, i, k) ((q)->lq + (size_t)QS_LQO(i) + (size_t)(k) * NUR(i) * NUR(i))
#define QS_QUX(q, i, k) ((q)->qux + (size_t)(VO(i) + (k) * NUR(i)) * NX)
/* Row i of the working set's Schur factor (i + 1 entries, rows packed one after the other). */
#define QS_LROW(q, i) ((q)->L + (size_t)(i) * ((size_t)(i) + 1) / 2)

typedef struct {
    const double *A, *B, *W, *R;
} qs_model;


static const double qs_piv_tol = 1e-14;  /* relative Cholesky pivot below which H is not PD */
static const double qs_blk_tol = 1e-12;  /* relative size of r_j below which j does not block */
static const double qs_cancel_tol = 1e-13;   /* rounding of sigma - |y|^2, relative to sigma */

static double qs_dot(const double *a, const double *b, int len)
{
    double s0 = 0.0, s1 = 0.0;
    int i;
    for (i = 0; i + 1 < len; i += 2) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
    }
    if (i < len) s0 += a[i] * b[i];
    return s0 + s1;
}

/* ---------------------------------------------------------------- blocks of H: Riccati */

/* In-place Cholesky factor of a small row-major SPD matrix (lower triangle); -1 if not PD. */
static int qs_small_chol(double *S, int n)
{
    int i, j, k;
    for (j = 0; j < n; ++j) {
        double d = S[j * n + j];
        const double h = d;
        for (k = 0; k < j; ++k) d -= S[j * n + k] * S[j * n + k];
        if (!(h > 0.0) || !(d > qs_piv_tol * h)) return -1;
        d = sqrt(d);
        S[j * n + j] = d;
        for (i = j + 1; i < n; ++i) {
            double t = S[i * n + j];
            for (k = 0; k < j; ++k) t -= S[i * n + k] * S[j * n + k];
            S[i * n + j] = t / d;
        }
    }
    return 0;
}

/* v <- S^-1 v with S's factor (lower, row-major n x n). */
static void qs_small_solve(const double *L, int n, double *v)
{
    int i, k;
    for (i = 0; i < n; ++i) {
        double t = v[i];
        for (k = 0; k < i; ++k) t -= L[i * n + k] * v[k];
        v[i] = t / L[i * n + i];
    }
    for (i = n - 1; i >= 0; --i) {
        double t = v[i];
        for (k = i + 1; k < n; ++k) t -= L[k * n + i] * v[k];
        v[i] = t / L[i * n + i];
    }
}

/* Robot i's Riccati factors: P_N = W_N; Quu_k = R + B'P B, Qux_k = B'P A, kept as Quu^-1 (lq)
 * and K = Quu^-1 Qux (qux), P_k = W_k + A'P A - Qux' K (W_0 = 0: the first state is given). */
static int qs_riccati(QS *q, const qs_model *md, int i)
{
    double P[NX * NX], PA[NX * NX], PB[NX * NU], Qux[NU * NX];
    double Quu[NU * NU];
    const int nu = NUR(i);   /* B's rows, Quu's order: the robot's own speeds */
    const double *WN = QS_W(md, i, N), *R = QS_R(md, i);
    int k, a, b, l;
    for (a = 0; a < NX * NX; ++a) P[a] = 0.0;
    for (a = 0; a < NX; ++a) P[a * NX + a] = WN[a];
    for (k = N - 1; k >= 0; --k) {
        const double *A = QS_A(md, i, k), *B = QS_B(md, i, k);
        double *Qi = QS_LQ(q, i, k);
        double *K = QS_QUX(q, i, k);
        for (a = 0; a < NX; ++a) {
            for (b = 0; b < NX; ++b) {
                double s = 0.0;
                for (l = 0; l < NX; ++l) s += P[a * NX + l] * A[l * NX + b];
                PA[a * NX + b] = s;
            }
            for (b = 0; b < nu; ++b) {
                double s = 0.0;
                for (l = 0; l < NX; ++l) s += P[a * NX + l] * B[l * nu + b];
                PB[a * nu + b] = s;
            }
        }
        for (a = 0; a < nu; ++a) {
            for (b = 0; b < nu; ++b) {
                double s = a == b ? R[a] : 0.0;
                for (l = 0; l < NX; ++l) s += B[l * nu + a] * PB[l * nu + b];
                Quu[a * nu + b] = s;
            }
            for (b = 0; b < NX; ++b) {
                double s = 0.0;
                for (l = 0; l < NX; ++l) s += B[l * nu + a] * PA[l * NX + b];
                Qux[a * NX + b] = s;
            }
        }
        if (qs_small_chol(Quu, nu) != 0) return -1;
        for (b = 0; b < NX; ++b) {   /* K = Quu^-1 Qux, column by column */
            double col[NU];
            for (a = 0; a < nu; ++a) col[a] = Qux[a * NX + b];
            qs_small_solve(Quu, nu, col);
            for (a = 0; a < nu; ++a) K[a * NX + b] = col[a];
        }
        for (b = 0; b < nu; ++b) {   /* Quu^-1, column by column, kept exactly symmetric */
            double col[NU];
            for (a = 0; a < nu; ++a) col[a] = a == b ? 1.0 : 0.0;
            qs_small_solve(Quu, nu, col);
            for (a = 0; a < nu; ++a) Qi[a * nu + b] = col[a];
        }
        for (a = 0; a < nu; ++a)
            for (b = 0; b < a; ++b) Qi[a * nu + b] = Qi[b * nu + a] = 0.5 * (Qi[a * nu + b] + Qi[b * nu + a]);
        for (a = 0; a < NX; ++a) {
            for (b = 0; b < NX; ++b) {
                double s = (k >= 1 && a == b) ? QS_W(md, i, k)[a] : 0.0;
                for (l = 0; l < NX; ++l) s += A[l * NX + a] * PA[l * NX + b];
                for (l = 0; l < nu; ++l) s -= Qux[l * NX + a] * K[l * NX + b];
                P[a * NX + b] = s;
            }
        }
        for (a = 0; a < NX; ++a)   /* keep P exactly symmetric */
            for (b = 0; b < a; ++b) P[a * NX + b] = P[b * NX + a] = 0.5 * (P[a * NX + b] + P[b * NX + a]);
    }
    return 0;
}

/* v <- H_i^-1 (v + sum_k B_k' lam_k), lam_k = rw_k + A_k+1' lam_k+1 (the normal of the row
 * weights rw[k NX] on the states of stage k + 1; rw NULL: none), by the Riccati factors.
 * Backward with sg = s - lam (s the sweep's costate, s_N = 0: the rows' normal rides on it):
 * sg -= rw_k, w = v_k - B'sg, kff_k = Quu^-1 w, sg = A'sg + K'w (K'w = Qux' kff); forward from
 * dX_0 = 0: u_k = kff_k - K dX_k, dX_k+1 = A dX_k + B u_k. The data beyond stage top are zero
 * (those stages are skipped: their kff and sg stay 0). dXo (if given) gets the states the
 * result drives (dX_k+1 at k NX; it may be rw: rw is read before dXo is written). */
static void qs_blk_sweep(QS const *q, const qs_model *md, int i, double *v, int top,
                         const double *rw, double *dXo)
{
    double sg[NX], t[NX], x[NX], w[NU];
    const int nu = NUR(i);
    int k, a, l;
    for (a = 0; a < NX; ++a) sg[a] = 0.0;
    for (k = top; k >= 0; --k) {
        const double *A = QS_A(md, i, k), *B = QS_B(md, i, k);
        const double *Qi = QS_LQ(q, i, k), *K = QS_QUX(q, i, k);
        double *vk = v + k * nu;
        if (rw)
            for (l = 0; l < NX; ++l) sg[l] -= rw[k * NX + l];
        for (a = 0; a < nu; ++a) {
            double c = vk[a];
            for (l = 0; l < NX; ++l) c -= B[l * nu + a] * sg[l];
            w[a] = c;
        }
        for (a = 0; a < nu; ++a) {   /* kff_k */
            double c = 0.0;
            for (l = 0; l < nu; ++l) c += Qi[a * nu + l] * w[l];
            vk[a] = c;
        }
        for (a = 0; a < NX; ++a) {
            double c = 0.0;
            for (l = 0; l < NX; ++l) c += A[l * NX + a] * sg[l];
            for (l = 0; l < nu; ++l) c += K[l * NX + a] * w[l];
            t[a] = c;
        }
        memcpy(sg, t, sizeof(sg));
    }
    for (a = 0; a < NX; ++a) x[a] = 0.0;
    for (k = 0; k < N; ++k) {
        const double *A = QS_A(md, i, k), *B = QS_B(md, i, k), *K = QS_QUX(q, i, k);
        double *vk = v + k * nu;
        if (k > 0) {
            for (a = 0; a < nu; ++a) {
                double c = vk[a];
                for (l = 0; l < NX; ++l) c -= K[a * NX + l] * x[l];
                vk[a] = c;
            }
        }
        for (a = 0; a < NX; ++a) {
            double c = 0.0;
            for (l = 0; l < NX; ++l) c += A[a * NX + l] * x[l];
            for (l = 0; l < nu; ++l) c += B[a * nu + l] * vk[l];
            t[a] = c;
        }
        memcpy(x, t, sizeof(x));
        if (dXo) memcpy(dXo + k * NX, x, sizeof(x));
    }
}

/* v <- H_i^-1 v. */
static void qs_blk_solve(QS const *q, const qs_model *md, int i, double *v)
{
    qs_blk_sweep(q, md, i, v, N - 1, NULL, NULL);
}

/* ---------------------------------------------------------------- rows */

#ifndef QS_BLOCK_OF
/* The robot of variable v: the last whose first variable is not beyond v. */
static int qs_block_of(int v)
{
    int i = M - 1;
    while (i > 0 && VO(i) > v) --i;
    return i;
}
#define QS_BLOCK_OF(v) qs_block_of(v)
#endif

/* Block (robot) of side 0 or 1 of a code; -1 when it has none. */
static int qs_block(QS const *q, int code, int side)
{
    if (code < 2 * NV) return side == 0 ? QS_BLOCK_OF(code % NV) : -1;
    return side == 0 ? q->ra[code - 2 * NV] : q->rb[code - 2 * NV];
}

/* v[NBLKR(i)] = the normal of J' dX_k on robot i's speeds: B_j' lam_j with lam_k-1 = J,
 * lam_j-1 = A_j' lam_j (zero from stage k on). */
static void qs_row_side(const qs_model *md, int i, int k, const double *J, double *v)
{
    double lam[NX], t[NX];
    const int nu = NUR(i);
    int j, a, l;
    memset(v, 0, sizeof(double) * (size_t)NBLKR(i));
    memcpy(lam, J, sizeof(lam));
    for (j = k - 1; j >= 0; --j) {
        const double *A = QS_A(md, i, j), *B = QS_B(md, i, j);
        for (a = 0; a < nu; ++a) {
            double w = 0.0;
            for (l = 0; l < NX; ++l) w += B[l * nu + a] * lam[l];
            v[j * nu + a] = w;
        }
        if (j == 0) break;
        for (a = 0; a < NX; ++a) {
            double w = 0.0;
            for (l = 0; l < NX; ++l) w += A[l * NX + a] * lam[l];
            t[a] = w;
        }
        memcpy(lam, t, sizeof(lam));
    }
}

/* The normal of a code (n'x <= beta form) on its blocks: cp[0..NBLKR(a)) on side 0, then side
 * 1 from cp + NBLK (slots of the most variables; the rest stays 0). */
static void qs_normal(QS const *q, const qs_model *md, int code, double *cp)
{
    memset(cp, 0, sizeof(double) * 2 * QS_NBLK);
    if (code < 2 * NV) {
        const int v = code % NV;
        cp[v - VO(QS_BLOCK_OF(v))] = code < NV ? -1.0 : 1.0;
        return;
    }
    code -= 2 * NV;
    qs_row_side(md, q->ra[code], q->rk[code], q->ja + code * NX, cp);
    if (q->rb[code] >= 0) qs_row_side(md, q->rb[code], q->rk[code], q->jb + code * NX, cp + QS_NBLK);
}

/* dX of robot i for speeds v: dX_k+1 = A_k dX_k + B_k v_k from dX_0 = 0 (dX_k at k - 1). */
static void qs_response(const qs_model *md, int i, const double *v, double *dX)
{
    double x[NX];
    const int nu = NUR(i);
    int k, a, l;
    for (a = 0; a < NX; ++a) x[a] = 0.0;
    for (k = 0; k < N; ++k) {
        const double *A = QS_A(md, i, k), *B = QS_B(md, i, k), *vk = v + k * nu;
        double *d = dX + k * NX;
        for (a = 0; a < NX; ++a) {
            double w = 0.0;
            for (l = 0; l < NX; ++l) w += A[a * NX + l] * x[l];
            for (l = 0; l < nu; ++l) w += B[a * nu + l] * vk[l];
            d[a] = w;
        }
        memcpy(x, d, sizeof(x));
    }
}

/* row_r'v for every row touching a robot marked in `mark`, from the state responses of v on
 * those robots in dX, added to ax with factor t; with mark NULL every row, and ax is set to it. */
static void qs_rows_dot(QS *q, const unsigned char *mark, double t)
{
    int r, l;
    for (r = 0; r < q->nrow; ++r) {
        const int a = q->ra[r], b = q->rb[r], k = q->rk[r];
        const int ma = !mark || mark[a], mb = b >= 0 && (!mark || mark[b]);
        double s = 0.0;
        if (!ma && !mb) continue;
        if (ma) {
            const double *d = q->dX + (a * N + k - 1) * NX, *J = q->ja + r * NX;
            for (l = 0; l < NX; ++l) s += J[l] * d[l];
        }
        if (mb) {
            const double *d = q->dX + (b * N + k - 1) * NX, *J = q->jb + r * NX;
            for (l = 0; l < NX; ++l) s += J[l] * d[l];
        }
        q->ax[r] = mark ? q->ax[r] + t * s : s;
    }
}

/* The same from v: its state responses on the robots marked (all with mark NULL) first. */
static void qs_rows_times(QS *q, const qs_model *md, const double *v, const unsigned char *mark,
                          double t)
{
    int i;
    for (i = 0; i < M; ++i)
        if (!mark || mark[i]) qs_response(md, i, v + VO(i), q->dX + i * N * NX);
    qs_rows_dot(q, mark, t);
}

/* ---------------------------------------------------------------- the working set's factor */

static int qs_present(int code, const double *b, const double *lb, const double *ub)
{
    if (code < NV) return lb != NULL && fabs(lb[code]) < MRS_QP_INF;
    if (code < 2 * NV) return ub != NULL && fabs(ub[code - NV]) < MRS_QP_INF;
    return b[code - 2 * NV] < MRS_QP_INF;
}

/* n'x - beta of a code at q->x (rows through q->ax): > 0 when violated. */
static double qs_excess(QS const *q, int code, const double *b, const double *lb, const double *ub)
{
    if (code < NV) return lb[code] - q->x[code];
    if (code < 2 * NV) return q->x[code - NV] - ub[code - NV];
    return q->ax[code - 2 * NV] - b[code - 2 * NV];
}

/* wp = H^-1 c_p of a code on its blocks (blk; wp's slots) and the states it drives (dXp), one
 * sweep a block: a bound's unit normal, a row's J at its stage; returns sigma = c_p' H^-1 c_p
 * (the bound's entry of wp, the row's value at dXp). */
static double qs_load(QS *q, const qs_model *md, int code, int *blk)
{
    double s = 0.0;
    int side, l;
    memset(q->wp, 0, sizeof(q->wp));
    for (side = 0; side < 2; ++side) {
        double *wp = q->wp + side * QS_NBLK, *d = q->dXp + side * N * NX;
        const int b = qs_block(q, code, side);
        blk[side] = b;
        if (b < 0) continue;
        if (code < 2 * NV) {
            const int e = code % NV - VO(b);
            const double sign = code < NV ? -1.0 : 1.0;
            wp[e] = sign;
            qs_blk_sweep(q, md, b, wp, e / NUR(b), NULL, d);
            s += sign * wp[e];
        } else {
            const int r = code - 2 * NV, k = q->rk[r] - 1;
            const double *J = (side == 0 ? q->ja : q->jb) + r * NX;
            memset(d, 0, sizeof(double) * N * NX);
            memcpy(d + k * NX, J, sizeof(double) * NX);
            qs_blk_sweep(q, md, b, wp, k, d, d);
            for (l = 0; l < NX; ++l) s += J[l] * d[k * NX + l];
        }
    }
    return s;
}

/* v_j = c_j' H^-1 c_p = c_j' wp for every working slot j, wp on the blocks blk (qs_load): a
 * bound reads wp, a row the states wp drives on its robots (dXp). */
static void qs_couplings(QS *q, const int *blk)
{
    int j, s, l;
    for (j = 0; j < q->nact; ++j) {
        const int c = q->active[j];
        double sum = 0.0;
        if (c < 2 * NV) {
            const int v = c % NV, b = QS_BLOCK_OF(v);
            for (s = 0; s < 2; ++s)
                if (blk[s] == b) sum += c < NV ? -q->wp[s * QS_NBLK + v - VO(b)]
                                                  : q->wp[s * QS_NBLK + v - VO(b)];
        } else {
            const int r = c - 2 * NV, a = q->ra[r], b = q->rb[r];
            const size_t k = (size_t)q->rk[r] - 1;
            for (s = 0; s < 2; ++s) {
                if (blk[s] < 0) continue;
                const double *d = q->dXp + (s * N + k) * NX;
                if (a == blk[s]) {
                    const double *J = q->ja + r * NX;
                    for (l = 0; l < NX; ++l) sum += J[l] * d[l];
                }
                if (b == blk[s]) {
                    const double *J = q->jb + r * NX;
                    for (l = 0; l < NX; ++l) sum += J[l] * d[l];
                }
            }
        }
        q->v[j] = sum;
    }
}

/* 1 when a normal of H^-1-metric size sigma is independent of the working set's: the square
 * of its part outside their span, delta2 = sigma - |L^-1 v|^2, above dep_tol^2 sigma. That
 * difference carries the rounding of sigma and |y|^2 (some ulps of sigma), so below
 * qs_cancel_tol sigma it is taken as 0 (a normal the working set spans exactly, such as a row's
 * opposite, must be found dependent). */
static int qs_independent(QS const *q, double delta2, double sigma)
{
    return delta2 > (q->dep_tol * q->dep_tol + qs_cancel_tol) * sigma;
}

/* y = L^-1 v (forward substitution with the working set's factor). */
static void qs_fwd(QS const *q, const double *v, double *y)
{
    int i;
    QS_ASSERT(q->nact <= NW);
    for (i = 0; i < q->nact; ++i) {
        const double *li = QS_LROW(q, i);
        y[i] = (v[i] - qs_dot(li, y, i)) / li[i];
    }
}

/* x = L^-T y in place. */
static void qs_bwd(QS const *q, double *y)
{
    int i, k;
    for (i = q->nact - 1; i >= 0; --i) {
        const double *li = QS_LROW(q, i);
        y[i] /= li[i];
        for (k = 0; k < i; ++k) y[k] -= li[k] * y[i];
    }
}

/* Appends a code whose l = L^-1 v is at hand, with pivot delta and multiplier u0. */
static void qs_append(QS *q, int code, const double *l, double delta, double u0)
{
    const int p = q->nact;
    double *lp = QS_LROW(q, p);
    QS_ASSERT(p < NW);
    memcpy(lp, l, sizeof(double) * p);
    lp[p] = delta;
    q->active[p] = code;
    q->pos[code] = p;
    q->u[p] = u0;
    q->nact = p + 1;
}

/* Removes working position k: its row of L goes and the rows below move up one, each turned
 * by the Givens rotations on column pairs (j, j+1), j = k.., that restore the lower triangle
 * (rotation j zeroes row j's entry j+1 against its entry j). Row by row: a moved row i gets
 * rotations k..i in turn, row i's own last, then fits in the packed storage (its i + 1 entries
 * where the row it replaces was). The rotations are kept in r (cosines) and y (sines): both
 * are scratch here. v (if given) loses entry k. */
static void qs_drop(QS *q, int k, double *v)
{
    const int n = q->nact;
    int j, i;
    QS_ASSERT(k >= 0 && k < n && n <= NW);
    q->pos[q->active[k]] = -1;
    for (j = k; j + 1 < n; ++j) {
        q->active[j] = q->active[j + 1];
        q->u[j] = q->u[j + 1];
        q->pos[q->active[j]] = j;
        if (v) v[j] = v[j + 1];
    }
    for (i = k; i + 1 < n; ++i) {
        double *li = QS_LROW(q, i + 1);   /* the row that becomes row i: i + 2 entries */
        for (j = k; j <= i; ++j) {
            const double x0 = li[j], x1 = li[j + 1];
            if (j == i) {   /* row i's own rotation */
                const double h = sqrt(x0 * x0 + x1 * x1);
                q->r[j] = x0 / h;
                q->y[j] = x1 / h;
            }
            li[j] = q->r[j] * x0 + q->y[j] * x1;
            li[j + 1] = q->r[j] * x1 - q->y[j] * x0;
        }
        memmove(QS_LROW(q, i), li, sizeof(double) * (size_t)(i + 1));   /* entry i + 1 is 0 */
    }
    q->nact = n - 1;
}

/* ---------------------------------------------------------------- solve phases */

/* Unconstrained minimiser x = -H^-1 g by blocks. */
static void qs_newton(QS *q, const qs_model *md, const double *g)
{
    int i, l;
    for (i = 0; i < M; ++i) {
        double *xi = q->x + VO(i);
        for (l = 0; l < NBLKR(i); ++l) xi[l] = -g[VO(i) + l];
        qs_blk_solve(q, md, i, xi);
    }
}

/* Marks robot b touched by a step, its part of z and its row weights (in dX) zeroed. */
static void qs_touch(QS *q, int b)
{
    QS_ASSERT(b >= 0 && b < M);
    if (q->touched[b]) return;
    q->touched[b] = 1;
    memset(q->z + VO(b), 0, sizeof(double) * (size_t)NBLKR(b));
    memset(q->dX + b * N * NX, 0, sizeof(double) * N * NX);
}

/* x += t z with z = H^-1 sum_j coef_j c_j (minus wp on the blocks pblk when with_p) on the
 * robots it touches (marked; z holds the step there, dX the states it drives). A robot's part
 * of sum_j coef_j c_j is its bounds' unit normals and its rows' weighted J per stage (gathered
 * in dX), H^-1 of it one sweep (qs_blk_sweep) from the last stage it touches. */
static void qs_move(QS *q, const qs_model *md, const double *coef, int with_p, const int *pblk,
                    double t)
{
    unsigned char has[M];   /* 1: bounds, 2: rows (bits) of the robot in the sum */
    int top[M];             /* the last stage they touch */
    int i, j, s, l;
    memset(q->touched, 0, sizeof(q->touched));
    memset(has, 0, sizeof(has));
    for (i = 0; i < M; ++i) top[i] = -1;
    for (j = 0; j < q->nact; ++j) {
        const int c = q->active[j];
        if (coef[j] == 0.0) continue;
        if (c < 2 * NV) {
            const int v = c % NV, b = QS_BLOCK_OF(v), k = (v - VO(b)) / NUR(b);
            qs_touch(q, b);
            has[b] |= 1;
            if (k > top[b]) top[b] = k;
            q->z[v] += c < NV ? -coef[j] : coef[j];
        } else {
            const int r = c - 2 * NV, k = q->rk[r] - 1;
            for (s = 0; s < 2; ++s) {
                const int b = s == 0 ? q->ra[r] : q->rb[r];
                const double *J = (s == 0 ? q->ja : q->jb) + r * NX;
                double *w;
                if (b < 0) continue;
                qs_touch(q, b);
                has[b] |= 2;
                if (k > top[b]) top[b] = k;
                w = q->dX + (b * N + k) * NX;
                for (l = 0; l < NX; ++l) w[l] += coef[j] * J[l];
            }
        }
    }
    for (s = 0; with_p && s < 2; ++s)
        if (pblk[s] >= 0) qs_touch(q, pblk[s]);
    for (i = 0; i < M; ++i) {
        double *zi = q->z + VO(i), *dXi = q->dX + i * N * NX;
        if (!q->touched[i]) continue;
        if (has[i]) qs_blk_sweep(q, md, i, zi, top[i], (has[i] & 2) ? dXi : NULL, dXi);
        for (s = 0; with_p && s < 2; ++s) {
            if (pblk[s] != i) continue;
            for (l = 0; l < NBLKR(i); ++l) zi[l] -= q->wp[s * QS_NBLK + l];
            for (l = 0; l < N * NX; ++l) dXi[l] -= q->dXp[s * N * NX + l];
        }
        for (l = 0; l < NBLKR(i); ++l) q->x[VO(i) + l] += t * zi[l];
    }
}

/* Equality-constrained optimum on the working set from x0 = -H^-1 g: S u = C_W x0 - beta_W,
 * x = x0 - sum u_j w_j; drops the most negative multiplier until none is left. */
static int qs_eqp(QS *q, const qs_model *md, const double *g, const double *b,
                  const double *lb, const double *ub)
{
    double *bw = q->v;
    int k;
    qs_newton(q, md, g);
    qs_rows_times(q, md, q->x, NULL, 0.0);
    for (k = 0; k < q->nact; ++k) bw[k] = qs_excess(q, q->active[k], b, lb, ub);
    for (;;) {
        int kmin = -1;
        qs_fwd(q, bw, q->y);
        memcpy(q->u, q->y, sizeof(double) * q->nact);
        qs_bwd(q, q->u);
        for (k = 0; k < q->nact; ++k)
            if (q->u[k] < 0.0 && (kmin < 0 || q->u[k] < q->u[kmin])) kmin = k;
        if (kmin < 0) break;
        if (q->iter >= q->max_iter) return MRS_QP_MAX_ITER;
        ++q->iter;
        qs_drop(q, kmin, bw);
    }
    for (k = 0; k < q->nact; ++k) q->r[k] = -q->u[k];
    qs_move(q, md, q->r, 0, NULL, 1.0);
    return MRS_OK;
}

/* The norm of row r's normal (computed once, when first needed: anrm < 0 means not yet; wp,
 * scratch between the steps, holds the normal). */
static double qs_row_norm(QS *q, const qs_model *md, int r)
{
    if (q->anrm[r] < 0.0) {
        qs_normal(q, md, 2 * NV + r, q->wp);
        q->anrm[r] = sqrt(qs_dot(q->wp, q->wp, 2 * QS_NBLK));
    }
    return q->anrm[r];
}

/* Most violated inactive constraint (violation scaled by the normal's norm), or -1. A row's
 * norm is only needed once it exceeds b by more than feas_tol |b|. */
static int qs_most_violated(QS *q, const qs_model *md, const double *b, const double *lb,
                            const double *ub, double *excess)
{
    double best = 0.0;
    int i, p = -1;
    for (i = 0; lb && i < NV; ++i) {   /* lower bounds, upper bounds, rows: mrs_qp's order */
        const double e = lb[i] - q->x[i];
        if (e > best && e > q->feas_tol * (1.0 + fabs(lb[i])) && fabs(lb[i]) < MRS_QP_INF &&
            q->pos[i] < 0) {
            best = e;
            p = i;
        }
    }
    for (i = 0; ub && i < NV; ++i) {
        const double e = q->x[i] - ub[i];
        if (e > best && e > q->feas_tol * (1.0 + fabs(ub[i])) && fabs(ub[i]) < MRS_QP_INF &&
            q->pos[NV + i] < 0) {
            best = e;
            p = NV + i;
        }
    }
    for (i = 0; i < q->nrow; ++i) {
        const double e = q->ax[i] - b[i];
        double v, nrm;
        if (!(e > q->feas_tol * fabs(b[i])) || b[i] >= MRS_QP_INF) continue;
        nrm = qs_row_norm(q, md, i);
        if (!(e > q->feas_tol * (nrm + fabs(b[i])))) continue;
        if (q->pos[2 * NV + i] >= 0) continue;
        v = nrm > 0.0 ? e / nrm : HUGE_VAL;
        if (v > best) {
            best = v;
            p = 2 * NV + i;
        }
    }
    if (p >= 0) *excess = qs_excess(q, p, b, lb, ub);
    return p;
}

/* Blocking working constraint of the dual step r (smallest u_k / r_k over r_k > 0), or -1. */
static int qs_blocking(QS const *q, double *t1)
{
    double rmax = 0.0;
    int k, kb = -1;
    for (k = 0; k < q->nact; ++k)
        if (fabs(q->r[k]) > rmax) rmax = fabs(q->r[k]);
    for (k = 0; k < q->nact; ++k) {
        if (!(q->r[k] > qs_blk_tol * rmax)) continue;
        if (kb < 0 || q->u[k] / q->r[k] < *t1) {
            kb = k;
            *t1 = q->u[k] / q->r[k];
        }
    }
    return kb;
}

/* GI step 2 for the violated constraint p (excess > 0): partial steps, each dropping the
 * blocking constraint, until a full step makes p active. */
static int qs_add_step(QS *q, const qs_model *md, int p, double excess)
{
    int blk[2];
    const double sigma = qs_load(q, md, p, blk);
    double up = 0.0;
    qs_couplings(q, blk);
    for (;;) {
        double t1 = 0.0, t, delta2;
        int kb, k, full, dep;
        qs_fwd(q, q->v, q->y);
        delta2 = sigma - qs_dot(q->y, q->y, q->nact);
        dep = !qs_independent(q, delta2, sigma);
        memcpy(q->r, q->y, sizeof(double) * q->nact);
        qs_bwd(q, q->r);
        kb = qs_blocking(q, &t1);
        if (dep && kb < 0) return MRS_QP_INFEASIBLE;
        if (q->iter >= q->max_iter) return MRS_QP_MAX_ITER;
        ++q->iter;
        t = dep ? t1 : excess / delta2;
        full = !dep && (kb < 0 || t <= t1);
        if (!full) t = t1;
        if (full && q->nact == NW) return MRS_QP_MAX_ITER;   /* the working set is full */
        for (k = 0; k < q->nact; ++k) {
            q->u[k] -= t * q->r[k];
            if (q->u[k] < 0.0) q->u[k] = 0.0;
        }
        up += t;
        if (!dep) {
            qs_move(q, md, q->r, 1, blk, t);
            qs_rows_dot(q, q->touched, t);
            excess -= t * delta2;
        }
        if (full) {
            qs_append(q, p, q->y, sqrt(delta2), up);
            return MRS_OK;
        }
        q->u[kb] = 0.0;
        qs_drop(q, kb, q->v);
    }
}

/* GI step 1: add the most violated constraint until none is; row'x is recomputed from scratch
 * once at the end to confirm (the incremental update drifts by rounding). */
static int qs_gi(QS *q, const qs_model *md, const double *b, const double *lb,
                 const double *ub)
{
    int fresh = 1;
    qs_rows_times(q, md, q->x, NULL, 0.0);
    for (;;) {
        double excess = 0.0;
        const int p = qs_most_violated(q, md, b, lb, ub, &excess);
        int st;
        if (p < 0) {
            if (fresh) return MRS_OK;
            qs_rows_times(q, md, q->x, NULL, 0.0);
            fresh = 1;
            continue;
        }
        st = qs_add_step(q, md, p, excess);
        if (st != MRS_OK) return st;
        fresh = 0;
    }
}

/* ---------------------------------------------------------------- entry points */

/* Settings as mrs_qp_init's; no rows, not factored. */
static void QS_FN(init)(QS *q)
{
    q->nrow = 0;
    q->nact = 0;
    q->iter = 0;
    q->factored = 0;
    q->max_iter = 10 * (NV + NR);
    q->feas_tol = 1e-9;
    q->dep_tol = 1e-10;
}

/* Riccati factors of each robot's block of H; clears the working set.
 * MRS_OK, MRS_QP_NOT_CONVEX (a pivot of R + B'PB below 1e-14 of its diagonal), MRS_QP_BAD_INPUT
 * (a model number not finite). */
static int QS_FN(factor)(QS *q, const qs_model *md)
{
    int i, k, l;
    q->factored = 0;
    q->nact = 0;
    for (i = 0; i < M * N * NX * NX; ++i)
        if (!isfinite(md->A[i])) return MRS_QP_BAD_INPUT;
    for (i = 0; i < M; ++i)   /* robot i's part of each slot of B */
        for (k = 0; k < N; ++k)
            for (l = 0; l < NX * NUR(i); ++l)
                if (!isfinite(QS_B(md, i, k)[l])) return MRS_QP_BAD_INPUT;
    for (i = 0; i < M * N * NX; ++i)
        if (!isfinite(md->W[i])) return MRS_QP_BAD_INPUT;
    for (i = 0; i < M; ++i)
        if (qs_riccati(q, md, i) != 0) return MRS_QP_NOT_CONVEX;
    for (i = 0; i < QS_CODES; ++i) q->pos[i] = -1;
    q->factored = 1;
    return MRS_OK;
}

/* Adds working[0..nw) to the factorisation of the working set; codes out of range,
 * duplicate, contradictory or linearly dependent on those already added are skipped, and so
 * are those beyond the capacity NW. MRS_OK, MRS_QP_BAD_INPUT (not factored). */
static int QS_FN(warm)(QS *q, const qs_model *md, int nw, const int *working)
{
    int k;
    if (!q->factored) return MRS_QP_BAD_INPUT;
    for (k = 0; k < nw && q->nact < NW; ++k) {
        const int c = working[k];
        int blk[2];
        double sigma, delta2;
        if (c < 0 || c >= 2 * NV + q->nrow || q->pos[c] >= 0) continue;
        if (c < 2 * NV && q->pos[c < NV ? c + NV : c - NV] >= 0) continue;
        sigma = qs_load(q, md, c, blk);
        qs_couplings(q, blk);
        qs_fwd(q, q->v, q->y);
        delta2 = sigma - qs_dot(q->y, q->y, q->nact);
        if (qs_independent(q, delta2, sigma)) qs_append(q, c, q->y, sqrt(delta2), 0.0);
    }
    return MRS_OK;
}

/* Solves from the current working set (lb, ub may be NULL). With MRS_OK x, u and active are
 * the solution; otherwise x is the last iterate and the working set stays consistent.
 * MRS_OK, MRS_QP_INFEASIBLE, MRS_QP_MAX_ITER, MRS_QP_BAD_INPUT (not factored, NaN data). */
static int QS_FN(solve)(QS *q, const qs_model *md, const double *g,
                        const double *b, const double *lb, const double *ub)
{
    int k, st;
    q->iter = 0;
    if (!q->factored) return MRS_QP_BAD_INPUT;
    for (k = 0; k < NV; ++k)
        if (!isfinite(g[k]) || (lb && isnan(lb[k])) || (ub && isnan(ub[k]))) return MRS_QP_BAD_INPUT;
    for (k = 0; k < q->nrow; ++k)
        if (isnan(b[k])) return MRS_QP_BAD_INPUT;
    for (k = q->nact - 1; k >= 0; --k)
        if (!qs_present(q->active[k], b, lb, ub)) qs_drop(q, k, NULL);
    st = qs_eqp(q, md, g, b, lb, ub);
    if (st == MRS_OK) st = qs_gi(q, md, b, lb, ub);
    return st;
}

/* 0.5 y'Hy: the states y drives and the weights. */
static double QS_FN(half_quad)(QS *q, const qs_model *md, const double *y)
{
    double s = 0.0;
    int i, k, a;
    for (i = 0; i < M; ++i) {
        const double *yi = y + VO(i), *R = QS_R(md, i);
        qs_response(md, i, yi, q->dX);
        for (k = 1; k <= N; ++k)
            for (a = 0; a < NX; ++a) s += QS_W(md, i, k)[a] * q->dX[(k - 1) * NX + a] * q->dX[(k - 1) * NX + a];
        for (k = 0; k < NBLKR(i); ++k) s += R[k % NUR(i)] * yi[k] * yi[k];
    }
    return 0.5 * s;
}

#undef QS_NBLK
#undef QS_CODES
#undef QS_A
#undef QS_B
#undef QS_W
#undef QS_R
#undef QS_LQ
#undef QS_QUX
#undef QS_LROW
#undef QS_ASSERT
