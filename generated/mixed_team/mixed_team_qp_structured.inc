/* The team NMPC's structured QP back-end (spec: solver.qp "structured"): mixed_team_qps.inc on the
 * linearised robots (A, B and the stage weights; no Gam, no Hessian), with only the collision
 * rows in reach (pruned at preparation, brought back at feedback when the state moved farther).
 * Included by the NMPC's generated source after mixed_team_nmpc_problem.inc, before mixed_team_condense.inc,
 * with the structured QP's parameters (QS, QS_FN, NR NW PRUNE_ALLOWANCE NPOS position_state).
 *
 * The interface every back-end gives the NMPC (mixed_team_qp_dense.inc has the same functions):
 *   qp_init(ws)                         init: the back-end's fixed data
 *   qp_condense_gamma(ws, i, k)         condensing, forward, stage k: the state sensitivities
 *                                       to the controls the back-end keeps (none here)
 *   qp_condense_weights(ws, i, k, W)    ... backward: stage k's Gauss-Newton weights W
 *   qp_condense_hessian(ws, i, k, W, S) ... backward: S_k and the Hessian's column k - 1 (none)
 *   qp_condense_rows(ws)                the collision rows of the linearisation (and checks)
 *   qp_factor_warm(ws)                  preparation: factor, then the warm working set
 *   qp_rows_for_state(ws)               feedback: the rows' b for the state's move ws->dx0
 *   qp_live_rows(ws) qp_row_reach(ws, r)   rows in the QP; row r's minimum over the bound box
 *   qp_solve(ws, cap) qp_iter(ws)       one QP, at most cap active-set changes; its changes
 *   qp_solution(ws)                     the QP's point (NQ)
 *   qp_keep_working_set(ws)             the working set reached, as the next warm start
 *   qp_model_at(ws, y, cost, violation) the QP model's cost and row violation at y
 *   qp_kkt_residual(ws)                 KKT residual of the last QP at its linearisation
 *   qp_merit_weight(ws, mu) qp_pair_active(ws)   the converged mode's row multipliers
 * Working-set codes (ws->work, shifted by mixed_team_nmpc.inc): 2 NQ + (k - 1)*NCS + s for row s of
 * stage k, bounds as mixed_team_qp.h's; the QP's own live codes are translated here. */
#include "mixed_team_qps.inc"

/* The structured QP's view of the linearised robots: A, B, state and speed weights. */
static qs_model structured_model(NMPC const *ws)
{
    qs_model md;
    md.A = ws->A;
    md.B = ws->B;
    md.W = ws->Wd;
    md.R = Rw;
    return md;
}

/* ---- the live rows */

#if NCS > 0
/* How far the bound box can move each robot's linearised position at each stage: a bound on
 * each state's move, e_k+1 = |A_k| e_k + |B_k| box_k (box: the speeds' largest |change|),
 * then the norm of its positions (m). */
static void position_reach(NMPC *ws)
{
    int i, k, c, l, q;
    for (i = 0; i < M; ++i) {
        const int nu = NUR(i);
        double e[NX], en[NX];
        for (l = 0; l < NX; ++l) e[l] = 0.0;
        for (k = 0; k < N; ++k) {
            const double *A = ws->A + IA(i, k), *B = ws->B + IB(i, k);
            double box[NU], s2 = 0.0;
            for (c = 0; c < nu; ++c) {
                const int v = VO(i) + k * nu + c;
                box[c] = fabs(ws->lb[v]) > fabs(ws->ub[v]) ? fabs(ws->lb[v]) : fabs(ws->ub[v]);
            }
            for (l = 0; l < NX; ++l) {
                double w = 0.0;
                for (q = 0; q < NX; ++q) w += fabs(A[l * NX + q]) * e[q];
                for (c = 0; c < nu; ++c) w += fabs(B[l * nu + c]) * box[c];
                en[l] = w;
            }
            memcpy(e, en, sizeof(e));
            for (l = 0; l < NPOS; ++l) s2 += e[position_state[l]] * e[position_state[l]];
            ws->pos_reach[i * N + k] = sqrt(s2);
        }
    }
}

/* |position part| of a state vector. */
static double position_norm(const double *x)
{
    double s = 0.0;
    int l;
    for (l = 0; l < NPOS; ++l) s += x[position_state[l]] * x[position_state[l]];
    return sqrt(s);
}

/* 1 when row s of stage k may be violated for some controls in the box: its robots' plan
 * positions are closer than rho + sqrt(rho^2 + d^2), rho bounding how far the row's linearised
 * positions can move apart (the box's reach, the defects c_k, the fed-back state's move e).
 * Farther, the linearisation of 1 - |p_a - p_b|^2 / d^2 <= 0 (the pair and observer functions
 * of the spec) holds for every such move: the row can never be active. */
static int row_in_reach(NMPC const *ws, int s, int k, const double *e)
{
    const int a = row_a[s], b = row_b[s];
    const double d2 = row_distance[s] * row_distance[s] / ws->row_scale[s];
    const double *xa = ws->xbar + k * MNX + a * NX;
    double rho = ws->pos_reach[a * N + k - 1] + position_norm(ws->c + ID(a, k - 1)) + e[a];
    double gap = 0.0;
    int l;
    if (b >= 0) {
        rho += ws->pos_reach[b * N + k - 1] + position_norm(ws->c + ID(b, k - 1)) + e[b];
        for (l = 0; l < NPOS; ++l) {
            const double dl = xa[position_state[l]] - ws->xbar[k * MNX + b * NX + position_state[l]];
            gap += dl * dl;
        }
    } else {
        for (l = 0; l < NPOS; ++l) gap += xa[position_state[l]] * xa[position_state[l]];
    }
    return sqrt(gap) <= rho + sqrt(rho * rho + d2);
}

/* Row s of stage k made live (capacity permitting): gradients and b0 at dx0 = 0; its
 * normal's norm and its minimum over the bound box are computed when needed. */
static int add_row(NMPC *ws, int s, int k)
{
    QS *q = &ws->qs;
    const int r = q->nrow, g = (k - 1) * NCS + s;
    double h;
    int l;
    if (r >= NR) return MIXED_TEAM_QP_MAX_ITER;
    h = constraint(s, ws->row_scale, ws->xbar + k * MNX, q->ja + r * NX, q->jb + r * NX);
    q->ra[r] = row_a[s];
    q->rb[r] = row_b[s];
    q->rk[r] = k;
    ws->b0[r] = -h;
    for (l = 0; l < NX; ++l) {
        ws->b0[r] -= q->ja[r * NX + l] * ws->c[ID(row_a[s], k - 1) + l];
        if (row_b[s] >= 0) ws->b0[r] -= q->jb[r * NX + l] * ws->c[ID(row_b[s], k - 1) + l];
    }
    q->nrow = r + 1;
    q->anrm[r] = -1.0;
    ws->reach[r] = QP_INF;
    ws->row_id[r] = g;
    ws->row_live[g] = r;
    return MIXED_TEAM_OK;
}
#endif

/* Live row r's minimum over the bound box (computed once per preparation). */
static double row_box_min(NMPC *ws, int r)
{
    if (ws->reach[r] >= QP_INF) {
        double cp[2 * NBLK], m = 0.0;
        int side, l;
        const qs_model md = structured_model(ws);
        qs_normal(&ws->qs, &md, 2 * NV + r, cp);
        for (side = 0; side < 2; ++side) {
            const int rob = side == 0 ? ws->qs.ra[r] : ws->qs.rb[r];
            if (rob < 0) continue;
            for (l = 0; l < ws->qs.rk[r] * NUR(rob); ++l) {   /* stages before the row's */
                const double a = cp[side * NBLK + l];
                m += a > 0.0 ? a * ws->lb[VO(rob) + l] : a * ws->ub[VO(rob) + l];
            }
        }
        ws->reach[r] = m;
    }
    return ws->reach[r];
}

/* The live rows of the prepared plan: those in reach for a fed-back state within
 * PRUNE_ALLOWANCE of the plan. MIXED_TEAM_QP_MAX_ITER when more than NR are. */
static int live_rows(NMPC *ws)
{
#if NCS > 0
    double e[M];
    int i, k, s, status = MIXED_TEAM_OK;
    position_reach(ws);
    for (i = 0; i < M; ++i) e[i] = PRUNE_ALLOWANCE;
    for (i = 0; i < ws->qs.nrow; ++i) ws->row_live[ws->row_id[i]] = -1;
    ws->qs.nrow = 0;
    for (k = 1; k <= N && status == MIXED_TEAM_OK; ++k)
        for (s = 0; s < NCS && status == MIXED_TEAM_OK; ++s)
            if (row_in_reach(ws, s, k, e)) status = add_row(ws, s, k);
    return status;
#else
    ws->qs.nrow = 0;
    return MIXED_TEAM_OK;
#endif
}

/* At feedback: a robot whose linearised positions the fed-back state moved further than
 * PRUNE_ALLOWANCE (ws->shift_dist) brings its pruned rows back in view; those now in reach are
 * made live (a row beyond the capacity stays out: the preparation had room for the rows of a
 * state within the allowance). */
static void late_rows(NMPC *ws)
{
#if NCS > 0
    double e[M];
    int i, k, s, moved = 0;
    for (i = 0; i < M; ++i) {
        e[i] = ws->shift_dist[i] > PRUNE_ALLOWANCE ? ws->shift_dist[i] : PRUNE_ALLOWANCE;
        moved |= ws->shift_dist[i] > PRUNE_ALLOWANCE;
    }
    if (!moved) return;
    for (s = 0; s < NCS; ++s) {
        const int b = row_b[s];
        if (!(ws->shift_dist[row_a[s]] > PRUNE_ALLOWANCE || (b >= 0 && ws->shift_dist[b] > PRUNE_ALLOWANCE)))
            continue;
        for (k = 1; k <= N; ++k)
            if (ws->row_live[(k - 1) * NCS + s] < 0 && row_in_reach(ws, s, k, e) && add_row(ws, s, k) != MIXED_TEAM_OK)
                return;
    }
#else
    (void)ws;
#endif
}

/* ---- condensing: the structured QP works on A, B and the weights (no Gam, no H) */

static void qp_condense_gamma(NMPC *ws, int i, int k)
{
    (void)ws; (void)i; (void)k;
}

/* Stage k's state weights W, kept for the QP's Riccati recursion. */
static void qp_condense_weights(NMPC *ws, int i, int k, const double *W)
{
    memcpy(ws->Wd + ID(i, k - 1), W, sizeof(double) * NX);
}

static void qp_condense_hessian(NMPC *ws, int i, int k, const double *W, double *S)
{
    (void)ws; (void)i; (void)k; (void)W; (void)S;
}

/* The live rows of the linearisation (live_rows), the gradient and the rows' b0 finite. */
static int qp_condense_rows(NMPC *ws)
{
    int status;
    if (!mixed_team_all_finite(NQ, ws->g0)) return MIXED_TEAM_NOT_FINITE;
    status = live_rows(ws);
    if (status == MIXED_TEAM_OK && !mixed_team_all_finite(ws->qs.nrow, ws->b0)) status = MIXED_TEAM_NOT_FINITE;
    return status;
}

/* ---- preparation and feedback */

static void qp_init(NMPC *ws)
{
    int i;
    qs_init(&ws->qs);
    for (i = 0; i < NCS * N; ++i) ws->row_live[i] = -1;
}

/* The warm working set in live codes (rows pruned now cannot be active: left out), then into
 * the factorisation. */
static int warm_structured(NMPC *ws)
{
    int k, n = 0;
    for (k = 0; k < ws->nwork && n < NW; ++k) {
        const int c = ws->work[k];
        if (c < 2 * NQ) {
            ws->wlive[n++] = c;
        } else if (ws->row_live[c - 2 * NQ] >= 0) {
            ws->wlive[n++] = 2 * NQ + ws->row_live[c - 2 * NQ];
        }
    }
    {
        const qs_model md = structured_model(ws);
        return qs_warm(&ws->qs, &md, n, ws->wlive);
    }
}

/* The factorisation of the prepared QP and its warm working set. */
static int qp_factor_warm(NMPC *ws)
{
    const qs_model md = structured_model(ws);
    int status = qs_factor(&ws->qs, &md);
    if (status == MIXED_TEAM_OK) status = warm_structured(ws);
    return status;
}

/* The live rows' b for dx0 (set in ws->dx0): Phi_k dx0 per robot and stage, how far it moves
 * each robot's positions (rows pruned for a smaller move are looked at again), then
 * b = b0 - ja' Phi_a,k dx0_a - jb' Phi_b,k dx0_b. */
static void qp_rows_for_state(NMPC *ws)
{
    int i, k, l, q, r;
    for (i = 0; i < M; ++i) {
        double far = 0.0;
        for (k = 1; k <= N; ++k) {
            const double *Phi = ws->Phi + ID(i, k - 1) * NX;
            double *p = PDX(ws) + ID(i, k - 1), s2 = 0.0;
            for (l = 0; l < NX; ++l) {
                double w = 0.0;
                for (q = 0; q < NX; ++q) w += Phi[l * NX + q] * ws->dx0[i * NX + q];
                p[l] = w;
            }
#if NCS > 0
            for (l = 0; l < NPOS; ++l) s2 += p[position_state[l]] * p[position_state[l]];
#endif
            if (sqrt(s2) > far) far = sqrt(s2);
        }
        ws->shift_dist[i] = far;
    }
    late_rows(ws);
    for (r = 0; r < ws->qs.nrow; ++r) {
        const int a = ws->qs.ra[r], b = ws->qs.rb[r], k = ws->qs.rk[r];
        const double *pa = PDX(ws) + ID(a, k - 1), *ja = ws->qs.ja + r * NX;
        double w = ws->b0[r];
        for (l = 0; l < NX; ++l) w -= ja[l] * pa[l];
        if (b >= 0) {
            const double *pb = PDX(ws) + ID(b, k - 1), *jb = ws->qs.jb + r * NX;
            for (l = 0; l < NX; ++l) w -= jb[l] * pb[l];
        }
        ws->b[r] = w;
    }
}

static int qp_live_rows(NMPC const *ws)
{
    return ws->qs.nrow;
}

static double qp_row_reach(NMPC *ws, int r)
{
    return row_box_min(ws, r);
}

static double *qp_solution(NMPC *ws)
{
    return ws->qs.x;
}

/* KKT residual of the current linearisation at the QP point y with the stored multipliers:
 * stationarity, primal infeasibility (rows, bounds, defects) and complementarity (inf-norms).
 * The multipliers are the last QP's working set's (lcode, lmul: codes as work's); the hard
 * rows' QP point is y = 0, where a row's value is 0. */
static double qp_kkt_residual(NMPC const *ws)
{
    double res = 0.0, st[NQ];
    int v, r, k, l;
    for (v = 0; v < NQ; ++v) st[v] = ws->g[v];
    for (k = 0; k < ws->nlam; ++k) {   /* bounds: a variable has one active at most */
        const int c = ws->lcode[k];
        if (c < NQ) st[c] -= ws->lmul[k];
        else if (c < 2 * NQ) st[c - NQ] += ws->lmul[k];
    }
    for (r = 0; r < ws->qs.nrow; ++r)
        if (-ws->b[r] > res) res = -ws->b[r];
    for (k = 0; k < ws->nlam; ++k) {
        const int c = ws->lcode[k];
        const double m = ws->lmul[k];
        if (c < 2 * NQ) {
            const int b = c % NQ;
            const double gap = c < NQ ? ws->y[b] - ws->lb[b] : ws->ub[b] - ws->y[b];
            if ((c < NQ ? ws->lb[b] > -QP_INF : ws->ub[b] < QP_INF) && fabs(m * gap) > res)
                res = fabs(m * gap);
            continue;
        }
        r = ws->row_live[c - 2 * NQ];   /* the row as the prepared QP has it (pruned: -1) */
        if (r < 0) continue;
        if (m != 0.0) {
            double cp[2 * NBLK];
            int side;
            const qs_model md = structured_model(ws);
            qs_normal(&ws->qs, &md, 2 * NV + r, cp);
            for (side = 0; side < 2; ++side) {
                const int rob = side == 0 ? ws->qs.ra[r] : ws->qs.rb[r];
                if (rob < 0) continue;
                for (l = 0; l < NBLKR(rob); ++l) st[VO(rob) + l] += cp[side * NBLK + l] * m;
            }
        }
        if (fabs(m * ws->b[r]) > res) res = fabs(m * ws->b[r]);
    }
    for (v = 0; v < NQ; ++v) {
        if (fabs(st[v]) > res) res = fabs(st[v]);
        if (ws->lb[v] - ws->y[v] > res) res = ws->lb[v] - ws->y[v];
        if (ws->y[v] - ws->ub[v] > res) res = ws->y[v] - ws->ub[v];
    }
    for (l = 0; l < M * N * NX; ++l) {
        if (fabs(ws->d[l]) > res) res = fabs(ws->d[l]);
    }
    return res;
}

/* The QP model's cost and summed collision-row violation at the point y (NV), from the states
 * y drives (the QP's row values are reused). */
static void qp_model_at(NMPC *ws, const double *y, double *cost, double *violation)
{
    const qs_model md = structured_model(ws);
    double q = qs_half_quad(&ws->qs, &md, y), v = 0.0;
    int a, r;
    for (a = 0; a < NV; ++a) q += ws->g[a] * y[a];
    qs_rows_times(&ws->qs, &md, y, NULL, 0.0);
    for (r = 0; r < ws->qs.nrow; ++r)
        if (ws->qs.ax[r] > ws->b[r]) v += ws->qs.ax[r] - ws->b[r];
    *cost = q;
    *violation = v;
}

/* One QP with at most `cap` active-set changes. */
static int qp_solve(NMPC *ws, int cap)
{
    const qs_model md = structured_model(ws);
    ws->qs.max_iter = cap;
    return qs_solve(&ws->qs, &md, ws->g, ws->b, ws->lb, ws->ub);
}

static int qp_iter(NMPC const *ws)
{
    return ws->qs.iter;
}

/* Multipliers and working set in the rows' numbering (2 NQ + (k - 1)*NCS + s). */
static void qp_keep_working_set(NMPC *ws)
{
    int k;
    for (k = 0; k < ws->qs.nact; ++k) {
        const int c = ws->qs.active[k];
        const int code = c < 2 * NV ? c : 2 * NQ + ws->row_id[c - 2 * NV];
        ws->lmul[k] = ws->qs.u[k] > 0.0 ? ws->qs.u[k] : 0.0;
        ws->lcode[k] = ws->work[k] = code;
    }
    ws->nlam = ws->nwork = ws->qs.nact;
}

/* The converged mode's merit weight mu raised to 4 times the rows' multipliers. */
static double qp_merit_weight(NMPC const *ws, double mu)
{
    int l;
    for (l = 0; l < ws->nlam; ++l) {   /* the rows' multipliers */
        if (ws->lcode[l] >= 2 * NQ && 4.0 * ws->lmul[l] > mu) mu = 4.0 * ws->lmul[l];
    }
    return mu;
}

#if NCS > 0
/* 1 when a pair collision row has a positive multiplier in the last QP. */
static int qp_pair_active(NMPC const *ws)
{
    int r;
    for (r = 0; r < ws->nlam; ++r) {
        const int c = ws->lcode[r] - 2 * NQ;
        if (c >= 0 && row_kind[c % NCS] == 0 && ws->lmul[r] > 0.0) return 1;
    }
    return 0;
}
#endif
