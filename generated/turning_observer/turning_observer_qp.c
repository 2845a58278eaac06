/* Dual active-set QP solver of Goldfarb and Idnani (Math. Programming 27, 1983), in the
 * factorised form of QuadProg: with H = L L' and N the active normals (constraints written
 * as n'x >= b0), J = L^-T Q and R upper triangular satisfy J' N = [R; 0], so that
 * J1 = J[:, 0..q) spans H^-1 N and J2 = J[:, q..n) its H-orthogonal complement.
 *
 * Structure exploited:
 *  - H block-diagonal: Cholesky factor and inverse per block; J starts as the block upper-
 *    triangular L^-T and every column of J carries the row range [lo, hi) outside which it is
 *    zero, so that rotations and products only touch the rows that can be nonzero;
 *  - bounds have unit normals: J' e_i is row i of J, restricted to the columns covering i;
 *  - each general row stores the column segments holding its nonzeros (block granularity);
 *  - A x is updated along the step (whose support is one column of J), not recomputed.
 * Columns of J are permuted through colp instead of being moved. */
#include "turning_observer_qp.h"

#include <math.h>
#include <string.h>

static const double piv_tol = 1e-14;   /* relative Cholesky pivot below which H is not PD */
static const double blk_tol = 1e-12;   /* relative size of r_j below which j does not block */
static const int seg_gap = 8;          /* zero gap of a row worth a separate segment */

/* ---------------------------------------------------------------- kernels */

/* Dot product with four partial sums: breaks the chain of dependent additions, which the
 * compiler may not reorder itself. */
static double dot(const double *a, const double *b, int len)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int i;
    for (i = 0; i + 3 < len; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < len; ++i) s0 += a[i] * b[i];
    return (s0 + s1) + (s2 + s3);
}

static int finite_vec(int n, const double *v)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int no_nan(int n, const double *v)
{
    int i;
    if (v == NULL) return 1;
    for (i = 0; i < n; ++i)
        if (isnan(v[i])) return 0;
    return 1;
}

/* ---------------------------------------------------------------- constraint data */

static int present(const turning_observer_qp *qp, int code, const double *b, const double *lb,
                   const double *ub)
{
    const int n = qp->n;
    if (code < n) return lb != NULL && fabs(lb[code]) < TURNING_OBSERVER_QP_INF;
    if (code < 2 * n) return ub != NULL && fabs(ub[code - n]) < TURNING_OBSERVER_QP_INF;
    return b[code - 2 * n] < TURNING_OBSERVER_QP_INF;
}

/* Slack n'x - b0 of a constraint at qp->x (uses qp->ax for rows): >= 0 when satisfied. */
static double slack(const turning_observer_qp *qp, int code, const double *b, const double *lb,
                    const double *ub)
{
    const int n = qp->n;
    if (code < n) return qp->x[code] - lb[code];
    if (code < 2 * n) return ub[code - n] - qp->x[code - n];
    return b[code - 2 * n] - qp->ax[code - 2 * n];
}

/* sum a[j] v[j] over the row's segments intersected with [lo, hi). */
static double row_dot(const double *a, const int *seg, int ns, const double *v, int lo, int hi)
{
    double s = 0.0;
    int k;
    for (k = 0; k < ns; ++k) {
        const int j0 = seg[2 * k] > lo ? seg[2 * k] : lo;
        const int j1 = seg[2 * k + 1] < hi ? seg[2 * k + 1] : hi;
        if (j1 > j0) s += dot(a + j0, v + j0, j1 - j0);
    }
    return s;
}

static double row_dot_qp(const turning_observer_qp *qp, const double *A, int i, const double *v, int lo,
                         int hi)
{
    return row_dot(A + (size_t)i * qp->n, qp->seg + 2 * TURNING_OBSERVER_QP_NSEG * i, qp->nseg[i], v, lo, hi);
}

/* Merges the two closest of TURNING_OBSERVER_QP_NSEG + 1 segments. */
static void merge_closest(int *seg, int *cnt)
{
    int k, best = 1;
    for (k = 2; k < *cnt; ++k)
        if (seg[2 * k] - seg[2 * k - 1] < seg[2 * best] - seg[2 * best - 1]) best = k;
    seg[2 * best - 1] = seg[2 * best + 1];
    for (k = best; k + 1 < *cnt; ++k) {
        seg[2 * k] = seg[2 * k + 2];
        seg[2 * k + 1] = seg[2 * k + 3];
    }
    --*cnt;
}

/* Segments of one row: per touched block, its nonzeros' hull; close segments merged. */
static void row_segments(const turning_observer_qp *qp, const double *a, int *seg, int *ns, double *nrm)
{
    int tmp[2 * (TURNING_OBSERVER_QP_NSEG + 1)];
    int b, cnt = 0;
    double ss = 0.0;
    for (b = 0; b < qp->nblk; ++b) {
        int first = qp->bstart[b], last = qp->bstart[b + 1] - 1;
        while (first <= last && a[first] == 0.0) ++first;
        if (first > last) continue;
        while (a[last] == 0.0) --last;
        ss += dot(a + first, a + first, last - first + 1);
        if (cnt > 0 && first - tmp[2 * cnt - 1] <= seg_gap) {
            tmp[2 * cnt - 1] = last + 1;
            continue;
        }
        tmp[2 * cnt] = first;
        tmp[2 * cnt + 1] = last + 1;
        if (++cnt > TURNING_OBSERVER_QP_NSEG) merge_closest(tmp, &cnt);
    }
    memcpy(seg, tmp, (size_t)(2 * cnt) * sizeof(int));
    *ns = cnt;
    *nrm = sqrt(ss);
}

/* ---------------------------------------------------------------- factorisation */

/* In-place Cholesky of a column-major block (lower triangle); -1 if not positive definite. */
static int chol(double *L, int bs)
{
    int i, j, k;
    for (j = 0; j < bs; ++j) {
        double *cj = L + (size_t)j * bs;
        const double h = cj[j];
        double piv;
        for (k = 0; k + 1 < j; k += 2) { /* two columns per pass over cj */
            const double *c0 = L + (size_t)k * bs, *c1 = c0 + bs;
            const double f0 = c0[j], f1 = c1[j];
            for (i = j; i < bs; ++i) cj[i] -= c0[i] * f0 + c1[i] * f1;
        }
        for (; k < j; ++k) {
            const double *ck = L + (size_t)k * bs;
            const double f = ck[j];
            for (i = j; i < bs; ++i) cj[i] -= ck[i] * f;
        }
        piv = cj[j];
        if (!(h > 0.0) || !(piv > piv_tol * h)) return -1;
        piv = sqrt(piv);
        cj[j] = piv;
        piv = 1.0 / piv;
        for (i = j + 1; i < bs; ++i) cj[i] *= piv;
    }
    return 0;
}

/* Columns s..s+bs of J = L^-T: column j solves L' y = e_j by back substitution in axpy
 * form, which reads L' by columns, i.e. L by rows: Lt (scratch, bs x bs) is L transposed,
 * rd (scratch, bs) the reciprocal diagonal. J must be zero on entry. */
static void inv_block(turning_observer_qp *qp, int s, int bs, const double *L, double *Lt, double *rd)
{
    int j, c, k;
    for (c = 0; c < bs; ++c) {
        for (k = 0; k <= c; ++k) Lt[(size_t)c * bs + k] = L[(size_t)k * bs + c];
        rd[c] = 1.0 / L[(size_t)c * bs + c];
    }
    for (j = 0; j < bs; ++j) {
        double *y = qp->J + (size_t)(s + j) * qp->n + s;
        y[j] = 1.0;
        for (c = j; c >= 1; c -= 2) { /* unknowns c, c-1 per pass over y */
            const double *l0 = Lt + (size_t)c * bs, *l1 = l0 - bs;
            const double y0 = y[c] * rd[c], y1 = (y[c - 1] - l0[c - 1] * y0) * rd[c - 1];
            y[c] = y0;
            y[c - 1] = y1;
            for (k = 0; k + 1 < c; ++k) y[k] -= l0[k] * y0 + l1[k] * y1;
        }
        if (c == 0) y[0] *= rd[0];
        qp->lo[s + j] = s;
        qp->hi[s + j] = s + j + 1;
    }
}

/* Block inverse Hi = J0 J0' (column-major, symmetric) from the columns of J0 = L^-T, whose
 * column j holds rows 0..j: x0 = -H^-1 g then costs one vectorisable pass per block. */
static void inv_gram(const turning_observer_qp *qp, int s, int bs, double *Hi)
{
    int j, k, i;
    memset(Hi, 0, (size_t)bs * bs * sizeof(double));
    for (j = 0; j + 1 < bs; j += 2) { /* columns j, j+1 of J0 per pass over Hi */
        const double *y0 = qp->J + (size_t)(s + j) * qp->n + s, *y1 = y0 + qp->n;
        for (k = 0; k <= j; ++k) {
            double *c = Hi + (size_t)k * bs;
            const double f0 = y0[k], f1 = y1[k];
            for (i = k; i <= j; ++i) c[i] += y0[i] * f0 + y1[i] * f1;
            c[j + 1] += y1[j + 1] * f1;
        }
        Hi[(size_t)(j + 1) * bs + j + 1] += y1[j + 1] * y1[j + 1];
    }
    for (; j < bs; ++j) {
        const double *y = qp->J + (size_t)(s + j) * qp->n + s;
        for (k = 0; k <= j; ++k) {
            double *c = Hi + (size_t)k * bs;
            const double f = y[k];
            for (i = k; i <= j; ++i) c[i] += y[i] * f;
        }
    }
    for (k = 0; k < bs; ++k)
        for (i = k + 1; i < bs; ++i) Hi[(size_t)i * bs + k] = Hi[(size_t)k * bs + i];
}

/* ---------------------------------------------------------------- J and R updates */

/* Rotates stored columns pa, pc of J: pc <- cs pc + sn pa, pa <- cs pa - sn pc. */
static void rot_cols(turning_observer_qp *qp, int pa, int pc, double cs, double sn)
{
    const int lo = qp->lo[pa] < qp->lo[pc] ? qp->lo[pa] : qp->lo[pc];
    const int hi = qp->hi[pa] > qp->hi[pc] ? qp->hi[pa] : qp->hi[pc];
    double *a = qp->J + (size_t)pa * qp->n, *c = qp->J + (size_t)pc * qp->n;
    int i;
    for (i = lo; i < hi; ++i) {
        const double va = a[i], vc = c[i];
        a[i] = cs * va - sn * vc;
        c[i] = cs * vc + sn * va;
    }
    qp->lo[pa] = qp->lo[pc] = lo;
    qp->hi[pa] = qp->hi[pc] = hi;
}

/* Rotates logical columns a, c of J so that d[a] becomes 0 (its weight moves to d[c]). */
static void merge(turning_observer_qp *qp, double *d, int a, int c)
{
    const double h = sqrt(d[a] * d[a] + d[c] * d[c]);
    rot_cols(qp, qp->colp[a], qp->colp[c], d[c] / h, d[a] / h);
    d[c] = h;
    d[a] = 0.0;
}

static int overlap(const turning_observer_qp *qp, int a, int c)
{
    const int pa = qp->colp[a], pc = qp->colp[c];
    return qp->lo[pa] < qp->hi[pc] && qp->lo[pc] < qp->hi[pa];
}

/* Rotates J2 so that J2' n_p = (delta, 0, ..., 0) and returns delta. Columns whose row
 * ranges overlap are merged first, so that normals touching few blocks keep J sparse. */
static double concentrate(turning_observer_qp *qp, double *d)
{
    const int q = qp->nact;
    int *acc = qp->acc;
    int j, k, na = 0, t;
    double td;
    for (j = q; j < qp->n; ++j) {
        if (d[j] == 0.0) continue;
        for (k = 0; k < na && !overlap(qp, acc[k], j); ++k) {
        }
        if (k < na) {
            merge(qp, d, acc[k], j);
            acc[k] = j;
        } else {
            acc[na++] = j;
        }
    }
    if (na == 0) return 0.0;
    for (k = 1; k < na; ++k) merge(qp, d, acc[k - 1], acc[k]);
    j = acc[na - 1];
    t = qp->colp[j];
    qp->colp[j] = qp->colp[q];
    qp->colp[q] = t;
    td = d[j];
    d[j] = d[q];
    d[q] = td;
    return td;
}

/* d = J' n_p for the normal of a constraint (n'x >= b0 form: +e_i, -e_i or -a). */
static void normal_dot(const turning_observer_qp *qp, int code, const double *A, double *d)
{
    const int n = qp->n;
    int j;
    if (code < 2 * n) {
        const int i = code < n ? code : code - n;
        const double sg = code < n ? 1.0 : -1.0;
        for (j = 0; j < n; ++j) {
            const int p = qp->colp[j];
            d[j] = (qp->lo[p] <= i && i < qp->hi[p]) ? sg * qp->J[(size_t)p * n + i] : 0.0;
        }
        return;
    }
    for (j = 0; j < n; ++j) {
        const int p = qp->colp[j];
        d[j] = -row_dot_qp(qp, A, code - 2 * n, qp->J + (size_t)p * n, qp->lo[p], qp->hi[p]);
    }
}

/* True when the part of the normal outside the active span (delta) is negligible. */
static int dependent(const turning_observer_qp *qp, const double *d, double delta)
{
    double s = delta * delta;
    int k;
    for (k = 0; k < qp->nact; ++k) s += d[k] * d[k];
    return delta * delta <= qp->dep_tol * qp->dep_tol * s;
}

/* Appends a constraint whose J' n is d (already concentrated) to the active set. */
static void append(turning_observer_qp *qp, int code, const double *d, double up)
{
    const int q = qp->nact;
    memcpy(qp->R + (size_t)q * qp->n, d, (size_t)(q + 1) * sizeof(double));
    qp->active[q] = code;
    qp->pos[code] = q;
    qp->u[q] = up;
    qp->nact = q + 1;
}

/* Removes active position k: shifts R's columns, then Givens rotations restore the upper
 * triangle; the same rotations act on J's columns and, if given, on d = J' n_p. */
static void drop(turning_observer_qp *qp, int k, double *d)
{
    const int n = qp->n, q = qp->nact;
    double *R = qp->R;
    int j, l;
    qp->pos[qp->active[k]] = -1;
    for (j = k; j + 1 < q; ++j) {
        memcpy(R + (size_t)j * n, R + (size_t)(j + 1) * n, (size_t)(j + 2) * sizeof(double));
        qp->active[j] = qp->active[j + 1];
        qp->u[j] = qp->u[j + 1];
        qp->pos[qp->active[j]] = j;
    }
    for (j = k; j + 1 < q; ++j) {
        double *cj = R + (size_t)j * n;
        const double h = sqrt(cj[j] * cj[j] + cj[j + 1] * cj[j + 1]);
        const double cs = cj[j] / h, sn = cj[j + 1] / h;
        cj[j] = h;
        cj[j + 1] = 0.0;
        for (l = j + 1; l + 1 < q; ++l) {
            double *cl = R + (size_t)l * n;
            const double a = cl[j], b = cl[j + 1];
            cl[j] = cs * a + sn * b;
            cl[j + 1] = cs * b - sn * a;
        }
        rot_cols(qp, qp->colp[j + 1], qp->colp[j], cs, sn);
        if (d != NULL) {
            const double a = d[j], b = d[j + 1];
            d[j] = cs * a + sn * b;
            d[j + 1] = cs * b - sn * a;
        }
    }
    qp->nact = q - 1;
}

/* r = R^-1 v (R upper triangular, column-oriented back substitution). */
static void back_solve(const turning_observer_qp *qp, const double *v, double *r)
{
    int k, i;
    memcpy(r, v, (size_t)qp->nact * sizeof(double));
    for (k = qp->nact - 1; k >= 0; --k) {
        const double *ck = qp->R + (size_t)k * qp->n;
        r[k] /= ck[k];
        for (i = 0; i < k; ++i) r[i] -= ck[i] * r[k];
    }
}

/* y = R^-T v in place (forward substitution with the columns of R). */
static void fwd_solve_t(const turning_observer_qp *qp, double *y)
{
    int k, i;
    for (k = 0; k < qp->nact; ++k) {
        const double *ck = qp->R + (size_t)k * qp->n;
        double s = y[k];
        for (i = 0; i < k; ++i) s -= ck[i] * y[i];
        y[k] = s / ck[k];
    }
}

/* ---------------------------------------------------------------- solve phases */

/* qp->ax = A x over the rows' segments. */
static void full_ax(turning_observer_qp *qp, const double *A)
{
    int i;
    for (i = 0; i < qp->m; ++i) qp->ax[i] = row_dot_qp(qp, A, i, qp->x, 0, qp->n);
}

/* x += t J[:, q], ax += t A J[:, q]: the step only touches that column's rows. */
static void step(turning_observer_qp *qp, const double *A, double t)
{
    const int p = qp->colp[qp->nact], lo = qp->lo[p], hi = qp->hi[p];
    const double *v = qp->J + (size_t)p * qp->n;
    int i;
    for (i = lo; i < hi; ++i) qp->x[i] += t * v[i];
    for (i = 0; i < qp->m; ++i) qp->ax[i] += t * row_dot_qp(qp, A, i, v, lo, hi);
}

/* Violated inactive bounds of one side (sg = 1: lower, codes off + i; sg = -1: upper). */
static void scan_bounds(const turning_observer_qp *qp, const double *bd, double sg, int off, double *best,
                        int *p, double *sp)
{
    int i;
    if (bd == NULL) return;
    for (i = 0; i < qp->n; ++i) {
        const double bv = bd[i], s = sg * (qp->x[i] - bv);
        if (-s > *best && -s > qp->feas_tol * (1.0 + fabs(bv)) && fabs(bv) < TURNING_OBSERVER_QP_INF &&
            qp->pos[off + i] < 0) {
            *best = -s;
            *p = off + i;
            *sp = s;
        }
    }
}

/* Most violated inactive constraint (violation scaled by the normal's norm), or -1. */
static int most_violated(const turning_observer_qp *qp, const double *b, const double *lb, const double *ub,
                         double *sp)
{
    const int off = 2 * qp->n;
    double best = 0.0;
    int i, p = -1;
    scan_bounds(qp, lb, 1.0, 0, &best, &p, sp);
    scan_bounds(qp, ub, -1.0, qp->n, &best, &p, sp);
    for (i = 0; i < qp->m; ++i) {
        const double nrm = qp->anrm[i], s = b[i] - qp->ax[i];
        double v;
        if (!(-s > qp->feas_tol * (nrm + fabs(b[i]))) || b[i] >= TURNING_OBSERVER_QP_INF) continue;
        if (qp->pos[off + i] >= 0) continue;
        v = nrm > 0.0 ? -s / nrm : HUGE_VAL;
        if (v > best) {
            best = v;
            p = off + i;
            *sp = s;
        }
    }
    return p;
}

/* Equality-constrained optimum on the working set: x = x0 + J1 R^-T (b0 - N'x0) with
 * x0 = -H^-1 g, multipliers u = R^-1 R^-T (b0 - N'x0); drops the most negative multiplier
 * until none is left. */
static int eqp(turning_observer_qp *qp, const double *g, const double *A, const double *b, const double *lb,
               const double *ub)
{
    double *x = qp->x, *bw = qp->w, *y = qp->r;
    int blk, k, i;
    for (blk = 0; blk < qp->nblk; ++blk) {
        const int s = qp->bstart[blk], bs = qp->bstart[blk + 1] - s;
        const double *Hi = qp->Hinv + qp->loff[blk];
        memset(x + s, 0, (size_t)bs * sizeof(double));
        for (k = 0; k < bs; ++k) {
            const double f = -g[s + k], *c = Hi + (size_t)k * bs;
            for (i = 0; i < bs; ++i) x[s + i] += c[i] * f;
        }
    }
    for (k = 0; k < qp->nact; ++k) {
        const int c = qp->active[k], n = qp->n;
        if (c < 2 * n) {
            bw[k] = -slack(qp, c, b, lb, ub);
        } else {
            bw[k] = row_dot_qp(qp, A, c - 2 * n, x, 0, n) - b[c - 2 * n];
        }
    }
    for (;;) {
        int kmin = -1;
        memcpy(y, bw, (size_t)qp->nact * sizeof(double));
        fwd_solve_t(qp, y);
        back_solve(qp, y, qp->u);
        for (k = 0; k < qp->nact; ++k)
            if (qp->u[k] < 0.0 && (kmin < 0 || qp->u[k] < qp->u[kmin])) kmin = k;
        if (kmin < 0) break;
        if (qp->iter >= qp->max_iter) return TURNING_OBSERVER_QP_MAX_ITER;
        ++qp->iter;
        drop(qp, kmin, NULL);
        memmove(bw + kmin, bw + kmin + 1, (size_t)(qp->nact - kmin) * sizeof(double));
    }
    for (k = 0; k < qp->nact; ++k) {
        const int p = qp->colp[k];
        const double *v = qp->J + (size_t)p * qp->n;
        for (i = qp->lo[p]; i < qp->hi[p]; ++i) x[i] += y[k] * v[i];
    }
    return TURNING_OBSERVER_OK;
}

/* Blocking active constraint of the dual step r (smallest u_k / r_k over r_k > 0), or -1. */
static int blocking(const turning_observer_qp *qp, const double *r, double *t1)
{
    double rmax = 0.0;
    int k, kb = -1;
    for (k = 0; k < qp->nact; ++k)
        if (fabs(r[k]) > rmax) rmax = fabs(r[k]);
    for (k = 0; k < qp->nact; ++k) {
        if (!(r[k] > blk_tol * rmax)) continue;
        if (kb < 0 || qp->u[k] / r[k] < *t1) {
            kb = k;
            *t1 = qp->u[k] / r[k];
        }
    }
    return kb;
}

/* GI step 2 for the violated constraint p with slack sp < 0: partial steps (each dropping
 * the blocking constraint) until a full step makes p active. */
static int add_step(turning_observer_qp *qp, int p, double sp, const double *A)
{
    double *d = qp->d, *r = qp->r, *u = qp->u;
    double up = 0.0, delta;
    normal_dot(qp, p, A, d);
    delta = concentrate(qp, d);
    for (;;) {
        const int dep = dependent(qp, d, delta);
        double t1 = 0.0, t;
        int kb, k, full;
        back_solve(qp, d, r);
        kb = blocking(qp, r, &t1);
        if (dep && kb < 0) return TURNING_OBSERVER_QP_INFEASIBLE;
        if (qp->iter >= qp->max_iter) return TURNING_OBSERVER_QP_MAX_ITER;
        ++qp->iter;
        t = dep ? t1 : -sp / (delta * delta);
        full = !dep && (kb < 0 || t <= t1);
        if (!full) t = t1;
        for (k = 0; k < qp->nact; ++k) {
            u[k] -= t * r[k];
            if (u[k] < 0.0) u[k] = 0.0;
        }
        up += t;
        if (!dep) {
            step(qp, A, t * delta);
            sp += t * delta * delta;
        }
        if (full) {
            append(qp, p, d, up);
            return TURNING_OBSERVER_OK;
        }
        u[kb] = 0.0;
        drop(qp, kb, d);
        delta = concentrate(qp, d);
    }
}

/* GI step 1: add the most violated constraint until none is; A x is recomputed from
 * scratch once at the end to confirm (the incremental update drifts by rounding). */
static int gi_loop(turning_observer_qp *qp, const double *A, const double *b, const double *lb,
                   const double *ub)
{
    int fresh = 1;
    full_ax(qp, A);
    for (;;) {
        double sp = 0.0;
        const int p = most_violated(qp, b, lb, ub, &sp);
        int st;
        if (p < 0) {
            if (fresh) return TURNING_OBSERVER_OK;
            full_ax(qp, A);
            fresh = 1;
            continue;
        }
        st = add_step(qp, p, sp, A);
        if (st != TURNING_OBSERVER_OK) return st;
        fresh = 0;
    }
}

static void export_lam(turning_observer_qp *qp)
{
    int k;
    memset(qp->lam, 0, (size_t)(2 * qp->n + qp->m) * sizeof(double));
    for (k = 0; k < qp->nact; ++k) qp->lam[qp->active[k]] = qp->u[k] > 0.0 ? qp->u[k] : 0.0;
}

/* ---------------------------------------------------------------- public API */

void turning_observer_qp_init(turning_observer_qp *qp, int n, int m, int nblk, const int *bsz, double *dwork, int *iwork)
{
    int k, tot = 0, ltot = 0;
    memset(qp, 0, sizeof(*qp));
    qp->n = n;
    qp->m = m;
    qp->nblk = nblk;
    qp->max_iter = 10 * (n + m);
    qp->feas_tol = 1e-9;
    qp->dep_tol = 1e-10;
    if (n < 1 || m < 0 || nblk < 1 || nblk > n || bsz == NULL || dwork == NULL || iwork == NULL)
        return;
    qp->J = dwork;
    qp->R = qp->J + (size_t)n * n;
    qp->Hinv = qp->R + (size_t)n * n;
    qp->x = qp->Hinv + (size_t)n * n;
    qp->lam = qp->x + n;
    qp->u = qp->lam + 2 * n + m;
    qp->d = qp->u + n;
    qp->r = qp->d + n;
    qp->w = qp->r + n;
    qp->ax = qp->w + n;
    qp->anrm = qp->ax + m;
    qp->bstart = iwork;
    qp->loff = qp->bstart + nblk + 1;
    qp->colp = qp->loff + nblk + 1;
    qp->lo = qp->colp + n;
    qp->hi = qp->lo + n;
    qp->acc = qp->hi + n;
    qp->active = qp->acc + n;
    qp->pos = qp->active + n;
    qp->nseg = qp->pos + 2 * n + m;
    qp->seg = qp->nseg + m;
    for (k = 0; k < nblk; ++k) {
        if (bsz[k] < 1) return;
        qp->bstart[k] = tot;
        qp->loff[k] = ltot;
        tot += bsz[k];
        ltot += bsz[k] * bsz[k];
    }
    qp->bstart[nblk] = tot;
    qp->loff[nblk] = ltot;
    qp->valid = tot == n;
}

int turning_observer_qp_factor(turning_observer_qp *qp, const double *H)
{
    const int n = qp->n;
    int blk, i, j;
    qp->factored = 0;
    qp->rows_ok = 0;
    qp->nact = 0;
    if (!qp->valid || H == NULL || !finite_vec(qp->loff[qp->nblk], H)) return TURNING_OBSERVER_QP_BAD_INPUT;
    memset(qp->J, 0, (size_t)n * n * sizeof(double));
    for (blk = 0; blk < qp->nblk; ++blk) {
        const int s = qp->bstart[blk], bs = qp->bstart[blk + 1] - s;
        const double *h = H + qp->loff[blk];
        double *L = qp->Hinv + qp->loff[blk];
        for (j = 0; j < bs; ++j)
            for (i = j; i < bs; ++i) L[(size_t)j * bs + i] = h[(size_t)i * bs + j];
        if (chol(L, bs) != 0) return TURNING_OBSERVER_QP_NOT_CONVEX;
        inv_block(qp, s, bs, L, qp->R, qp->r);
        inv_gram(qp, s, bs, L);
    }
    for (j = 0; j < n; ++j) qp->colp[j] = j;
    for (j = 0; j < 2 * n + qp->m; ++j) qp->pos[j] = -1;
    qp->factored = 1;
    return TURNING_OBSERVER_OK;
}

int turning_observer_qp_set_rows(turning_observer_qp *qp, const double *A)
{
    int i;
    if (!qp->factored || (qp->m > 0 && A == NULL)) return TURNING_OBSERVER_QP_BAD_INPUT;
    for (i = 0; i < qp->m; ++i)
        row_segments(qp, A + (size_t)i * qp->n, qp->seg + 2 * TURNING_OBSERVER_QP_NSEG * i, qp->nseg + i,
                     qp->anrm + i);
    qp->rows_ok = 1;
    return TURNING_OBSERVER_OK;
}

int turning_observer_qp_warm(turning_observer_qp *qp, const double *A, int nw, const int *working)
{
    const int n = qp->n, nc = 2 * n + qp->m;
    int k;
    if (!qp->factored || (nw > 0 && working == NULL)) return TURNING_OBSERVER_QP_BAD_INPUT;
    if (turning_observer_qp_set_rows(qp, A) != TURNING_OBSERVER_OK) return TURNING_OBSERVER_QP_BAD_INPUT;
    for (k = 0; k < nw && qp->nact < n; ++k) {
        const int c = working[k];
        double delta;
        if (c < 0 || c >= nc || qp->pos[c] >= 0) continue;
        if (c < 2 * n && qp->pos[c < n ? c + n : c - n] >= 0) continue;
        normal_dot(qp, c, A, qp->d);
        delta = concentrate(qp, qp->d);
        if (!dependent(qp, qp->d, delta)) append(qp, c, qp->d, 0.0);
    }
    return TURNING_OBSERVER_OK;
}

int turning_observer_qp_solve(turning_observer_qp *qp, const double *g, const double *A, const double *b,
                 const double *lb, const double *ub)
{
    const int n = qp->n, m = qp->m;
    int k, st;
    qp->iter = 0;
    if (!qp->factored || g == NULL || (m > 0 && (A == NULL || b == NULL))) return TURNING_OBSERVER_QP_BAD_INPUT;
    if (!finite_vec(n, g) || !no_nan(m, b) || !no_nan(n, lb) || !no_nan(n, ub))
        return TURNING_OBSERVER_QP_BAD_INPUT;
    if (!qp->rows_ok) turning_observer_qp_set_rows(qp, A);
    for (k = qp->nact - 1; k >= 0; --k)
        if (!present(qp, qp->active[k], b, lb, ub)) drop(qp, k, NULL);
    st = eqp(qp, g, A, b, lb, ub);
    if (st == TURNING_OBSERVER_OK) st = gi_loop(qp, A, b, lb, ub);
    export_lam(qp);
    return st;
}

size_t turning_observer_qp_sizeof(void)
{
    return sizeof(turning_observer_qp);
}

int turning_observer_qp_dwork_len(int n, int m)
{
    return TURNING_OBSERVER_QP_DWORK(n, m);
}

int turning_observer_qp_iwork_len(int n, int m)
{
    return TURNING_OBSERVER_QP_IWORK(n, m);
}
