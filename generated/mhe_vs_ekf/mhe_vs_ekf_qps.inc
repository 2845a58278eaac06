/* Structured dual active-set QP (Goldfarb-Idnani, range-space form) of the condensed team NMPC:
 *
 *   minimize    0.5 x'Hx + g'x
 *   subject to  lb <= x <= ub              (a bound with |value| >= MHE_VS_EKF_QP_INF is absent)
 *               row_r'x <= b_r, r < nrow   (live collision rows; b >= MHE_VS_EKF_QP_INF: absent)
 *
 * H is block-diagonal, one NBLK x NBLK block per robot, each its lower triangle packed by rows
 * (entry (i, j), j <= i, at i (i + 1) / 2 + j: QS_HB doubles a block); the factorisation
 * overwrites it with its lower Cholesky factor. A row acts on one or two robots
 * at one stage through the state sensitivities: row'x = ja' dX_a,k + jb' dX_b,k with
 * dX_i,k = sum_j<k Gam_i,k,j x_i,j; it is never stored dense. With C_W the working set's
 * normals (bounds as unit normals) the Schur complement S = C_W H^-1 C_W' is kept as its
 * Cholesky factor, grown by one row per added constraint (O(nw^2 + nw NBLK)) and shrunk by
 * Givens rotations (O(nw^2)); per-block solves with H cost O(NBLK^2). Memory grows with the
 * team: O(M NBLK^2) for H, O(nrow) for the rows, O(NW (NW + NBLK)) for the working set.
 * Nothing is O(n^2) over the whole team.
 *
 * Same problem, statuses, tolerances and multipliers as mhe_vs_ekf_qp.h (stationarity
 * H x + g - lam_lb + lam_ub + sum_r lam_r row_r = 0); the working set is capped at QS_NW
 * constraints: adding one more ends the solve like its iteration cap (MHE_VS_EKF_QP_MAX_ITER).
 *
 * Included after the definitions of:
 *   QS            the state's type (mhe_vs_ekf_qps_workspace.inc);  QS_FN(name)  a function's name
 *   QS_M QS_NX QS_NU QS_N QS_NR QS_NW   robots, states, speeds, stages, row and set capacities
 *   QS_IG(i, k, j)  offset of Gam_i,k,j (NX x NU, row-major) for k = 1..N, j < k
 *   QS_ROW_GAMMA(J, G, c)  sum_l J[l] G[l][c] (optional: a kernel on the states J can touch)
 * Codes: [0,NV) lower bound of x[c], [NV,2NV) upper bound of x[c-NV], 2NV + r live row r. */
#include <math.h>
#include <string.h>

#define QS_NBLK (QS_N * QS_NU)
#define QS_NV (QS_M * QS_NBLK)
#define QS_CODES (2 * QS_NV + QS_NR)
#define QS_HB (QS_NBLK * (QS_NBLK + 1) / 2)
#define QS_ROW(L, i) ((L) + (i) * ((i) + 1) / 2)

#ifndef QS_ROW_GAMMA
#define QS_ROW_GAMMA(J, G, c) qs_row_gamma(J, G, c)
static double qs_row_gamma(const double *J, const double *G, int c)
{
    double s = 0.0;
    int l;
    for (l = 0; l < QS_NX; ++l) s += J[l] * G[l * QS_NU + c];
    return s;
}
#endif

static const double qs_piv_tol = 1e-14;  /* relative Cholesky pivot below which H is not PD */
static const double qs_blk_tol = 1e-12;  /* relative size of r_j below which j does not block */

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

/* ---------------------------------------------------------------- blocks of H */

/* In-place lower Cholesky factor of a packed block; -1 if not positive definite. */
static int qs_chol(double *L)
{
    int i, j;
    for (j = 0; j < QS_NBLK; ++j) {
        double *lj = QS_ROW(L, j);
        const double h = lj[j];
        double piv = h - qs_dot(lj, lj, j);
        if (!(h > 0.0) || !(piv > qs_piv_tol * h)) return -1;
        piv = sqrt(piv);
        lj[j] = piv;
        for (i = j + 1; i < QS_NBLK; ++i) {
            double *li = QS_ROW(L, i);
            li[j] = (li[j] - qs_dot(li, lj, j)) / piv;
        }
    }
    return 0;
}

/* v <- H_b^-1 v with the block's factor L (forward, then backward in axpy form). */
static void qs_blk_solve(const double *L, double *v)
{
    int i, k;
    for (i = 0; i < QS_NBLK; ++i) {
        const double *li = QS_ROW(L, i);
        v[i] = (v[i] - qs_dot(li, v, i)) / li[i];
    }
    for (i = QS_NBLK - 1; i >= 0; --i) {
        const double *li = QS_ROW(L, i);
        v[i] /= li[i];
        for (k = 0; k < i; ++k) v[k] -= li[k] * v[i];
    }
}

/* ---------------------------------------------------------------- rows */

/* Block (robot) of side 0 or 1 of a code; -1 when it has none. */
static int qs_block(QS const *q, int code, int side)
{
    if (code < 2 * QS_NV) return side == 0 ? (code % QS_NV) / QS_NBLK : -1;
    return side == 0 ? q->ra[code - 2 * QS_NV] : q->rb[code - 2 * QS_NV];
}

/* v[NBLK] = Gam_i,k' J: a row's normal on one robot (zero from stage k on). */
static void qs_row_side(const double *Gam, int i, int k, const double *J, double *v)
{
    int j, c;
    memset(v, 0, sizeof(double) * QS_NBLK);
    for (j = 0; j < k; ++j) {
        const double *G = Gam + QS_IG(i, k, j);
        for (c = 0; c < QS_NU; ++c) v[j * QS_NU + c] = QS_ROW_GAMMA(J, G, c);
    }
}

/* The normal of a code (n'x <= beta form) on its blocks: cp[0..NBLK) on side 0, then side 1. */
static void qs_normal(QS const *q, const double *Gam, int code, double *cp)
{
    memset(cp, 0, sizeof(double) * 2 * QS_NBLK);
    if (code < 2 * QS_NV) {
        cp[(code % QS_NV) % QS_NBLK] = code < QS_NV ? -1.0 : 1.0;
        return;
    }
    code -= 2 * QS_NV;
    qs_row_side(Gam, q->ra[code], q->rk[code], q->ja + code * QS_NX, cp);
    if (q->rb[code] >= 0) qs_row_side(Gam, q->rb[code], q->rk[code], q->jb + code * QS_NX, cp + QS_NBLK);
}

/* dX of robot i: dX_k = sum_j<k Gam_k,j v_j for k = 1..N (stored at k - 1). */
static void qs_response(const double *Gam, int i, const double *v, double *dX)
{
    int k, j, l, c;
    for (k = 1; k <= QS_N; ++k) {
        double *d = dX + (k - 1) * QS_NX;
        for (l = 0; l < QS_NX; ++l) d[l] = 0.0;
        for (j = 0; j < k; ++j) {
            const double *G = Gam + QS_IG(i, k, j), *vj = v + j * QS_NU;
            for (l = 0; l < QS_NX; ++l) {
                double s = 0.0;
                for (c = 0; c < QS_NU; ++c) s += G[l * QS_NU + c] * vj[c];
                d[l] += s;
            }
        }
    }
}

/* row_r'v for every row touching a robot marked in `mark`, from the state responses of v on
 * those robots, added to ax with factor t; with mark NULL every row, and ax is set to it. */
static void qs_rows_times(QS *q, const double *Gam, const double *v, const unsigned char *mark,
                          double t)
{
    int i, r, l;
    for (i = 0; i < QS_M; ++i)
        if (!mark || mark[i]) qs_response(Gam, i, v + i * QS_NBLK, q->dX + i * QS_N * QS_NX);
    for (r = 0; r < q->nrow; ++r) {
        const int a = q->ra[r], b = q->rb[r], k = q->rk[r];
        const int ma = !mark || mark[a], mb = b >= 0 && (!mark || mark[b]);
        double s = 0.0;
        if (!ma && !mb) continue;
        if (ma) {
            const double *d = q->dX + (a * QS_N + k - 1) * QS_NX, *J = q->ja + r * QS_NX;
            for (l = 0; l < QS_NX; ++l) s += J[l] * d[l];
        }
        if (mb) {
            const double *d = q->dX + (b * QS_N + k - 1) * QS_NX, *J = q->jb + r * QS_NX;
            for (l = 0; l < QS_NX; ++l) s += J[l] * d[l];
        }
        q->ax[r] = mark ? q->ax[r] + t * s : s;
    }
}

/* ---------------------------------------------------------------- the working set's factor */

static int qs_present(int code, const double *b, const double *lb, const double *ub)
{
    if (code < QS_NV) return lb != NULL && fabs(lb[code]) < MHE_VS_EKF_QP_INF;
    if (code < 2 * QS_NV) return ub != NULL && fabs(ub[code - QS_NV]) < MHE_VS_EKF_QP_INF;
    return b[code - 2 * QS_NV] < MHE_VS_EKF_QP_INF;
}

/* n'x - beta of a code at q->x (rows through q->ax): > 0 when violated. */
static double qs_excess(QS const *q, int code, const double *b, const double *lb, const double *ub)
{
    if (code < QS_NV) return lb[code] - q->x[code];
    if (code < 2 * QS_NV) return q->x[code - QS_NV] - ub[code - QS_NV];
    return q->ax[code - 2 * QS_NV] - b[code - 2 * QS_NV];
}

/* cp and wp = H^-1 cp of a code, its blocks in blk; returns sigma = cp'wp. */
static double qs_load(QS *q, const double *L, const double *Gam, int code, int *blk)
{
    double s = 0.0;
    int side;
    qs_normal(q, Gam, code, q->cp);
    for (side = 0; side < 2; ++side) {
        double *wp = q->wp + side * QS_NBLK;
        blk[side] = qs_block(q, code, side);
        if (blk[side] < 0) continue;
        memcpy(wp, q->cp + side * QS_NBLK, sizeof(double) * QS_NBLK);
        qs_blk_solve(L + (size_t)blk[side] * QS_HB, wp);
        s += qs_dot(q->cp + side * QS_NBLK, wp, QS_NBLK);
    }
    return s;
}

/* v_j = c_j' H^-1 c_p = cp' w_j for every working slot j. */
static void qs_couplings(QS *q, const int *blk)
{
    int j, s, t;
    for (j = 0; j < q->nact; ++j) {
        double sum = 0.0;
        for (s = 0; s < 2; ++s) {
            if (blk[s] < 0) continue;
            for (t = 0; t < 2; ++t)
                if (q->wblk[2 * j + t] == blk[s])
                    sum += qs_dot(q->cp + s * QS_NBLK, q->w + (size_t)(2 * j + t) * QS_NBLK, QS_NBLK);
        }
        q->v[j] = sum;
    }
}

/* y = L^-1 v (forward substitution with the working set's factor). */
static void qs_fwd(QS const *q, const double *v, double *y)
{
    int i;
    for (i = 0; i < q->nact; ++i) {
        const double *li = q->L + i * QS_NW;
        y[i] = (v[i] - qs_dot(li, y, i)) / li[i];
    }
}

/* x = L^-T y in place. */
static void qs_bwd(QS const *q, double *y)
{
    int i, k;
    for (i = q->nact - 1; i >= 0; --i) {
        const double *li = q->L + i * QS_NW;
        y[i] /= li[i];
        for (k = 0; k < i; ++k) y[k] -= li[k] * y[i];
    }
}

/* Appends a code whose wp, blocks and l = L^-1 v are at hand, with pivot delta and
 * multiplier u0. */
static void qs_append(QS *q, int code, const int *blk, const double *l, double delta, double u0)
{
    const int p = q->nact;
    double *lp = q->L + p * QS_NW;
    memcpy(lp, l, sizeof(double) * p);
    lp[p] = delta;
    memcpy(q->w + (size_t)2 * p * QS_NBLK, q->wp, sizeof(double) * 2 * QS_NBLK);
    q->wblk[2 * p] = blk[0];
    q->wblk[2 * p + 1] = blk[1];
    q->active[p] = code;
    q->pos[code] = p;
    q->u[p] = u0;
    q->nact = p + 1;
}

/* Removes working position k: its row of L goes, Givens rotations on column pairs restore the
 * lower triangle; v (if given) loses entry k. */
static void qs_drop(QS *q, int k, double *v)
{
    const int n = q->nact;
    int j, i;
    q->pos[q->active[k]] = -1;
    for (j = k; j + 1 < n; ++j) {
        q->active[j] = q->active[j + 1];
        q->u[j] = q->u[j + 1];
        q->pos[q->active[j]] = j;
        q->wblk[2 * j] = q->wblk[2 * j + 2];
        q->wblk[2 * j + 1] = q->wblk[2 * j + 3];
        memcpy(q->L + j * QS_NW, q->L + (j + 1) * QS_NW, sizeof(double) * (size_t)(j + 2));
        if (v) v[j] = v[j + 1];
    }
    if (k + 1 < n)
        memmove(q->w + (size_t)2 * k * QS_NBLK, q->w + (size_t)2 * (k + 1) * QS_NBLK,
                sizeof(double) * 2 * QS_NBLK * (size_t)(n - 1 - k));
    for (j = k; j + 1 < n; ++j) {   /* zero L[j][j+1] against L[j][j] */
        double *lj = q->L + j * QS_NW;
        const double a = lj[j], b = lj[j + 1], h = sqrt(a * a + b * b), c = a / h, s = b / h;
        for (i = j; i + 1 < n; ++i) {
            double *li = q->L + i * QS_NW;
            const double x0 = li[j], x1 = li[j + 1];
            li[j] = c * x0 + s * x1;
            li[j + 1] = c * x1 - s * x0;
        }
        lj[j + 1] = 0.0;
    }
    q->nact = n - 1;
}

/* ---------------------------------------------------------------- solve phases */

/* Unconstrained minimiser x = -H^-1 g by blocks. */
static void qs_newton(QS *q, const double *L, const double *g)
{
    int i, l;
    for (i = 0; i < QS_M; ++i) {
        double *xi = q->x + i * QS_NBLK;
        for (l = 0; l < QS_NBLK; ++l) xi[l] = -g[i * QS_NBLK + l];
        qs_blk_solve(L + (size_t)i * QS_HB, xi);
    }
}

/* x += t sum_j coef_j w_j (and t times wp when with_p) on the slots' blocks; marks them. */
static void qs_move(QS *q, const double *coef, int with_p, const int *pblk, double t)
{
    int j, s, l;
    memset(q->touched, 0, sizeof(q->touched));
    for (j = 0; j < q->nact; ++j) {
        if (coef[j] == 0.0) continue;
        for (s = 0; s < 2; ++s) {
            const int b = q->wblk[2 * j + s];
            const double *w = q->w + (size_t)(2 * j + s) * QS_NBLK;
            double *x = q->z + b * QS_NBLK;
            if (b < 0) continue;
            if (!q->touched[b]) memset(x, 0, sizeof(double) * QS_NBLK);
            q->touched[b] = 1;
            for (l = 0; l < QS_NBLK; ++l) x[l] += coef[j] * w[l];
        }
    }
    for (s = 0; with_p && s < 2; ++s) {
        const int b = pblk[s];
        double *x = q->z + b * QS_NBLK;
        if (b < 0) continue;
        if (!q->touched[b]) memset(x, 0, sizeof(double) * QS_NBLK);
        q->touched[b] = 1;
        for (l = 0; l < QS_NBLK; ++l) x[l] -= q->wp[s * QS_NBLK + l];
    }
    for (j = 0; j < QS_M; ++j) {
        if (!q->touched[j]) continue;
        for (l = 0; l < QS_NBLK; ++l) q->x[j * QS_NBLK + l] += t * q->z[j * QS_NBLK + l];
    }
}

/* Equality-constrained optimum on the working set from x0 = -H^-1 g: S u = C_W x0 - beta_W,
 * x = x0 - sum u_j w_j; drops the most negative multiplier until none is left. */
static int qs_eqp(QS *q, const double *L, const double *Gam, const double *g, const double *b,
                  const double *lb, const double *ub)
{
    double *bw = q->v;
    int k;
    qs_newton(q, L, g);
    qs_rows_times(q, Gam, q->x, NULL, 0.0);
    for (k = 0; k < q->nact; ++k) bw[k] = qs_excess(q, q->active[k], b, lb, ub);
    for (;;) {
        int kmin = -1;
        qs_fwd(q, bw, q->y);
        memcpy(q->u, q->y, sizeof(double) * q->nact);
        qs_bwd(q, q->u);
        for (k = 0; k < q->nact; ++k)
            if (q->u[k] < 0.0 && (kmin < 0 || q->u[k] < q->u[kmin])) kmin = k;
        if (kmin < 0) break;
        if (q->iter >= q->max_iter) return MHE_VS_EKF_QP_MAX_ITER;
        ++q->iter;
        qs_drop(q, kmin, bw);
    }
    for (k = 0; k < q->nact; ++k) q->r[k] = -q->u[k];
    qs_move(q, q->r, 0, NULL, 1.0);
    return MHE_VS_EKF_OK;
}

/* The norm of row r's normal (computed once, when first needed: anrm < 0 means not yet). */
static double qs_row_norm(QS *q, const double *Gam, int r)
{
    if (q->anrm[r] < 0.0) {
        qs_normal(q, Gam, 2 * QS_NV + r, q->cp);
        q->anrm[r] = sqrt(qs_dot(q->cp, q->cp, 2 * QS_NBLK));
    }
    return q->anrm[r];
}

/* Most violated inactive constraint (violation scaled by the normal's norm), or -1. A row's
 * norm is only needed once it exceeds b by more than feas_tol |b|. */
static int qs_most_violated(QS *q, const double *Gam, const double *b, const double *lb,
                            const double *ub, double *excess)
{
    double best = 0.0;
    int i, p = -1;
    for (i = 0; i < QS_NV; ++i) {
        const double x = q->x[i];
        if (lb && lb[i] - x > best && lb[i] - x > q->feas_tol * (1.0 + fabs(lb[i])) &&
            fabs(lb[i]) < MHE_VS_EKF_QP_INF && q->pos[i] < 0) {
            best = lb[i] - x;
            p = i;
        }
        if (ub && x - ub[i] > best && x - ub[i] > q->feas_tol * (1.0 + fabs(ub[i])) &&
            fabs(ub[i]) < MHE_VS_EKF_QP_INF && q->pos[QS_NV + i] < 0) {
            best = x - ub[i];
            p = QS_NV + i;
        }
    }
    for (i = 0; i < q->nrow; ++i) {
        const double e = q->ax[i] - b[i];
        double v, nrm;
        if (!(e > q->feas_tol * fabs(b[i])) || b[i] >= MHE_VS_EKF_QP_INF) continue;
        nrm = qs_row_norm(q, Gam, i);
        if (!(e > q->feas_tol * (nrm + fabs(b[i])))) continue;
        if (q->pos[2 * QS_NV + i] >= 0) continue;
        v = nrm > 0.0 ? e / nrm : HUGE_VAL;
        if (v > best) {
            best = v;
            p = 2 * QS_NV + i;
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
static int qs_add_step(QS *q, const double *L, const double *Gam, int p, double excess)
{
    int blk[2];
    const double sigma = qs_load(q, L, Gam, p, blk);
    double up = 0.0;
    qs_couplings(q, blk);
    for (;;) {
        double t1 = 0.0, t, delta2;
        int kb, k, full, dep;
        qs_fwd(q, q->v, q->y);
        delta2 = sigma - qs_dot(q->y, q->y, q->nact);
        dep = !(delta2 > q->dep_tol * q->dep_tol * sigma);
        memcpy(q->r, q->y, sizeof(double) * q->nact);
        qs_bwd(q, q->r);
        kb = qs_blocking(q, &t1);
        if (dep && kb < 0) return MHE_VS_EKF_QP_INFEASIBLE;
        if (q->iter >= q->max_iter) return MHE_VS_EKF_QP_MAX_ITER;
        ++q->iter;
        t = dep ? t1 : excess / delta2;
        full = !dep && (kb < 0 || t <= t1);
        if (!full) t = t1;
        if (full && q->nact == QS_NW) return MHE_VS_EKF_QP_MAX_ITER;   /* the working set is full */
        for (k = 0; k < q->nact; ++k) {
            q->u[k] -= t * q->r[k];
            if (q->u[k] < 0.0) q->u[k] = 0.0;
        }
        up += t;
        if (!dep) {
            qs_move(q, q->r, 1, blk, t);
            qs_rows_times(q, Gam, q->z, q->touched, t);
            excess -= t * delta2;
        }
        if (full) {
            qs_append(q, p, blk, q->y, sqrt(delta2), up);
            return MHE_VS_EKF_OK;
        }
        q->u[kb] = 0.0;
        qs_drop(q, kb, q->v);
    }
}

/* GI step 1: add the most violated constraint until none is; row'x is recomputed from scratch
 * once at the end to confirm (the incremental update drifts by rounding). */
static int qs_gi(QS *q, const double *L, const double *Gam, const double *b, const double *lb,
                 const double *ub)
{
    int fresh = 1;
    qs_rows_times(q, Gam, q->x, NULL, 0.0);
    for (;;) {
        double excess = 0.0;
        const int p = qs_most_violated(q, Gam, b, lb, ub, &excess);
        int st;
        if (p < 0) {
            if (fresh) return MHE_VS_EKF_OK;
            qs_rows_times(q, Gam, q->x, NULL, 0.0);
            fresh = 1;
            continue;
        }
        st = qs_add_step(q, L, Gam, p, excess);
        if (st != MHE_VS_EKF_OK) return st;
        fresh = 0;
    }
}

/* ---------------------------------------------------------------- entry points */

/* Settings as mhe_vs_ekf_qp_init's; no rows, not factored. */
static void QS_FN(init)(QS *q)
{
    q->nrow = 0;
    q->nact = 0;
    q->iter = 0;
    q->factored = 0;
    q->max_iter = 10 * (QS_NV + QS_NR);
    q->feas_tol = 1e-9;
    q->dep_tol = 1e-10;
}

/* Cholesky factor of each block of H, in place; clears the working set.
 * MHE_VS_EKF_OK, MHE_VS_EKF_QP_NOT_CONVEX, MHE_VS_EKF_QP_BAD_INPUT (not finite). */
static int QS_FN(factor)(QS *q, double *H)
{
    int i;
    q->factored = 0;
    q->nact = 0;
    for (i = 0; i < QS_M * QS_HB; ++i)
        if (!isfinite(H[i])) return MHE_VS_EKF_QP_BAD_INPUT;
    for (i = 0; i < QS_M; ++i)
        if (qs_chol(H + (size_t)i * QS_HB) != 0) return MHE_VS_EKF_QP_NOT_CONVEX;
    for (i = 0; i < QS_CODES; ++i) q->pos[i] = -1;
    q->factored = 1;
    return MHE_VS_EKF_OK;
}

/* Adds working[0..nw) to the factorisation of the working set; codes out of range,
 * duplicate, contradictory or linearly dependent on those already added are skipped, and so
 * are those beyond the capacity QS_NW. MHE_VS_EKF_OK, MHE_VS_EKF_QP_BAD_INPUT (not factored). */
static int QS_FN(warm)(QS *q, const double *L, const double *Gam, int nw, const int *working)
{
    int k;
    if (!q->factored) return MHE_VS_EKF_QP_BAD_INPUT;
    for (k = 0; k < nw && q->nact < QS_NW; ++k) {
        const int c = working[k];
        int blk[2];
        double sigma, delta2;
        if (c < 0 || c >= 2 * QS_NV + q->nrow || q->pos[c] >= 0) continue;
        if (c < 2 * QS_NV && q->pos[c < QS_NV ? c + QS_NV : c - QS_NV] >= 0) continue;
        sigma = qs_load(q, L, Gam, c, blk);
        qs_couplings(q, blk);
        qs_fwd(q, q->v, q->y);
        delta2 = sigma - qs_dot(q->y, q->y, q->nact);
        if (delta2 > q->dep_tol * q->dep_tol * sigma) qs_append(q, c, blk, q->y, sqrt(delta2), 0.0);
    }
    return MHE_VS_EKF_OK;
}

/* Solves from the current working set (lb, ub may be NULL). With MHE_VS_EKF_OK x, u and active are
 * the solution; otherwise x is the last iterate and the working set stays consistent.
 * MHE_VS_EKF_OK, MHE_VS_EKF_QP_INFEASIBLE, MHE_VS_EKF_QP_MAX_ITER, MHE_VS_EKF_QP_BAD_INPUT (not factored, NaN data). */
static int QS_FN(solve)(QS *q, const double *L, const double *Gam, const double *g,
                        const double *b, const double *lb, const double *ub)
{
    int k, st;
    q->iter = 0;
    if (!q->factored) return MHE_VS_EKF_QP_BAD_INPUT;
    for (k = 0; k < QS_NV; ++k)
        if (!isfinite(g[k]) || (lb && isnan(lb[k])) || (ub && isnan(ub[k]))) return MHE_VS_EKF_QP_BAD_INPUT;
    for (k = 0; k < q->nrow; ++k)
        if (isnan(b[k])) return MHE_VS_EKF_QP_BAD_INPUT;
    for (k = q->nact - 1; k >= 0; --k)
        if (!qs_present(q->active[k], b, lb, ub)) qs_drop(q, k, NULL);
    st = qs_eqp(q, L, Gam, g, b, lb, ub);
    if (st == MHE_VS_EKF_OK) st = qs_gi(q, L, Gam, b, lb, ub);
    return st;
}

/* 0.5 y'Hy from the factor (H = L L'). */
static double QS_FN(half_quad)(const double *L, const double *y)
{
    double s = 0.0;
    int i, j, l;
    for (i = 0; i < QS_M; ++i) {
        const double *Li = L + (size_t)i * QS_HB, *yi = y + i * QS_NBLK;
        for (j = 0; j < QS_NBLK; ++j) {   /* (L'y)_j = sum_l>=j L[l][j] y_l */
            double t = 0.0;
            for (l = j; l < QS_NBLK; ++l) t += QS_ROW(Li, l)[j] * yi[l];
            s += t * t;
        }
    }
    return 0.5 * s;
}

#undef QS_NBLK
#undef QS_NV
#undef QS_CODES
#undef QS_HB
#undef QS_ROW
#undef QS_ROW_GAMMA
