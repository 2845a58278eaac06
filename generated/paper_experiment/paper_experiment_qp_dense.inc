/* The team NMPC's dense QP back-end (spec: solver.qp "dense", and every soft-row problem):
 * paper_experiment_qp.h's block-diagonal dual active-set QP on the condensed problem: per robot Gam_k,j =
 * dx_k/du_j and its Hessian block (packed, robot i's NBLKR(i)^2 at hess_offset(i)), every
 * collision row dense over the QP's variables (Acon), soft rows' slacks after the speeds.
 * Included by the NMPC's generated source after paper_experiment_nmpc_problem.inc, before paper_experiment_condense.inc;
 * its kernels mul_A_X, mul_At_X, mul_Bt_X, row_gamma come from the generated functions.
 * The functions are the interface paper_experiment_qp_structured.inc describes (the same names); the
 * working-set codes are paper_experiment_qp.h's own. */

/* Offset of robot i's Hessian block in H (blocks packed, robot i's NBLKR(i) x NBLKR(i));
 * hess_offset(M): the slacks' diagonal. */
static size_t hess_offset(int i)
{
    size_t o = 0;
    int j;
    for (j = 0; j < i; ++j) o += (size_t)NBLKR(j) * NBLKR(j);
    return o;
}

/* ---- condensing */

/* Gam_k,j = A_k-1 Gam_k-1,j for j < k - 1, and Gam_k,k-1 = B_k-1. */
static void qp_condense_gamma(NMPC *ws, int i, int k)
{
    int j;
    const double *Ak = ws->A + IA(i, k - 1);
    for (j = 0; j < k - 1; ++j) {
        mul_A_X(i, Ak, ws->Gam + IG(i, k - 1, j), ws->Gam + IG(i, k, j));
    }
    memcpy(ws->Gam + IG(i, k, k - 1), ws->B + IB(i, k - 1), sizeof(double) * NX * NUR(i));
}

static void qp_condense_weights(NMPC *ws, int i, int k, const double *W)
{
    (void)ws; (void)i; (void)k; (void)W;
}

/* S_k = W_k + A_k' S_k+1 A_k (S_N = W_N), then the Hessian's column j = k - 1 of robot i's
 * block: Z = S_k B_j, H_jj = R + B_j' Z; then H_ij = B_i' A_i+1' ... A_j' Z. */
static void qp_condense_hessian(NMPC *ws, int i, int k, const double *W, double *S)
{
    const int nu = NUR(i), nb = NBLKR(i), jj = k - 1;
    const double *A = ws->A, *B = ws->B, *Bj = B + IB(i, jj);
    double *H = ws->H + hess_offset(i);
    double Z[NX * NU], Zn[NX * NU];
    int j, l;
    if (k == N) {
        for (l = 0; l < NX; ++l) {
            int m2;
            for (m2 = 0; m2 < NX; ++m2) S[l * NX + m2] = (l == m2) ? W[l] : 0.0;
        }
    } else {
        const double *Ak = A + IA(i, k);
        double T[NX * NX], Ln[NX * NX];
        paper_experiment_mat_mul(NX, NX, NX, S, Ak, T);
        for (l = 0; l < NX; ++l) {
            int m2, q;
            for (m2 = 0; m2 < NX; ++m2) {
                double w = (l == m2) ? W[l] : 0.0;
                for (q = 0; q < NX; ++q) w += Ak[q * NX + l] * T[q * NX + m2];
                Ln[l * NX + m2] = w;
            }
        }
        memcpy(S, Ln, sizeof(Ln));
    }
    paper_experiment_mat_mul(NX, NX, nu, S, Bj, Z);
    for (j = jj; j >= 0; --j) {
        double Hb[NU * NU];
        int a, bb;
        if (j < jj) {
            mul_At_X(i, A + IA(i, j + 1), Z, Zn);
            memcpy(Z, Zn, sizeof(double) * NX * nu);
        }
        mul_Bt_X(i, B + IB(i, j), Z, Hb);
        if (j == jj) {
            for (a = 0; a < nu; ++a) Hb[a * nu + a] += Rw[UO(i) + a];
        }
        for (a = 0; a < nu; ++a) {
            for (bb = 0; bb < nu; ++bb) {
                H[(size_t)(j * nu + a) * nb + jj * nu + bb] = Hb[a * nu + bb];
                H[(size_t)(jj * nu + bb) * nb + j * nu + a] = Hb[a * nu + bb];
            }
        }
    }
}

/* ---- the rows */

/* Each collision row's minimum over the bound box, over the controls it depends on (its two
 * robots up to its stage; a soft row's slack has no upper bound): how far the controls can move
 * it, known before the state arrives. */
static void row_reach(NMPC *ws)
{
#if NCS > 0
    int r;
    for (r = 0; r < NC; ++r) {
        const int s = r % NCS, k = r / NCS + 1;
        const int robots[2] = { row_a[s], row_b[s] };
        const double *row = ws->Acon + (size_t)r * NQ;
        double m = 0.0;
        int side, v;
        for (side = 0; side < 2; ++side) {
            if (robots[side] < 0) continue;
            for (v = VO(robots[side]); v < VO(robots[side]) + k * NUR(robots[side]); ++v)
                m += row[v] > 0.0 ? row[v] * ws->lb[v] : row[v] * ws->ub[v];
        }
        ws->reach[r] = SOFT ? -QP_INF : m;
    }
#else
    (void)ws;
#endif
}

/* The collision rows of the linearisation, h(x_k) + J (Phi_k dx0 + Gam_k du + c_k) <= s: b0,
 * its change per dx0 of each robot (bxa, bxb) and the dense row (Acon); the soft rows'
 * slacks; the gradient and b0 finite; each row's reach over the bound box. */
static int qp_condense_rows(NMPC *ws)
{
    int k, j, l, r, s;
    /* collision rows: h(x_k) + J (Phi_k dx0 + Gam_k du + c_k) <= s */
    for (k = 1; k <= N; ++k) {
        for (s = 0; s < NCS; ++s) {
            double J[2][NX];
            double h;
            int side;
            r = (k - 1) * NCS + s;
            h = constraint(s, ws->row_scale, ws->xbar + k * MNX, J[0], J[1]);
            ws->b0[r] = -h;
            for (side = 0; side < 2; ++side) {
#if NCS > 0
                const int rob = side == 0 ? row_a[s] : row_b[s];
#else
                const int rob = -1;
#endif
                double *bx = side == 0 ? ws->bxa + (size_t)r * NX : ws->bxb + (size_t)r * NX;
                double *row;
                if (rob < 0) {
                    for (l = 0; l < NX; ++l) bx[l] = 0.0;
                    continue;
                }
                row = ws->Acon + (size_t)r * NQ + VO(rob);
                for (l = 0; l < NX; ++l) {
                    int q;
                    double w = 0.0;
                    for (q = 0; q < NX; ++q) w += J[side][q] * ws->Phi[ID(rob, k - 1) * NX + q * NX + l];
                    bx[l] = w;
                    ws->b0[r] -= J[side][l] * ws->c[ID(rob, k - 1) + l];
                }
                for (j = 0; j < k; ++j) {
                    const double *G = ws->Gam + IG(rob, k, j);
                    int a;
                    for (a = 0; a < NUR(rob); ++a) {
                        row[j * NUR(rob) + a] = row_gamma(rob, J[side], G, a);
                    }
                }
            }
        }
    }
#if SOFT
    for (r = 0; r < NS; ++r) {
        ws->g0[NV + r] = 0.5 * SOFT_WEIGHT;
        ws->lb[NV + r] = 0.0;
        ws->ub[NV + r] = QP_INF;
        ws->y[NV + r] = ws->sbar[r];
    }
#endif
    if (!paper_experiment_all_finite(NQ, ws->g0) || !paper_experiment_all_finite(NC, ws->b0)) return PAPER_EXPERIMENT_NOT_FINITE;
    row_reach(ws);
    (void)r; (void)s;
    return PAPER_EXPERIMENT_OK;
}

/* ---- preparation and feedback */

/* The QP's blocks; with soft rows, each row's slack column and the slacks' Hessian diagonal. */
static void qp_init(NMPC *ws)
{
    paper_experiment_qp_init(&ws->qp, NQ, NC, NB, ws->bsz, ws->qp_dwork, ws->qp_iwork);
#if SOFT
    {
        int i;
        for (i = 0; i < NC; ++i) {
            ws->Acon[(size_t)i * NQ + NV + i] = -1.0;
            ws->H[hess_offset(M) + i] = SOFT_QUAD;
        }
    }
#endif
}


/* The factorisation of the prepared QP and its warm working set (also when empty: the QP then
 * scans the rows here, not in the feedback); a warm set that fails is dropped. */
static int qp_factor_warm(NMPC *ws)
{
    int status = paper_experiment_qp_factor(&ws->qp, ws->H);
    if (status == PAPER_EXPERIMENT_OK) {
        status = paper_experiment_qp_warm(&ws->qp, ws->Acon, ws->nwork, ws->work);
        if (status != PAPER_EXPERIMENT_OK) {
            ws->nwork = 0;
            status = paper_experiment_qp_factor(&ws->qp, ws->H);
            if (status == PAPER_EXPERIMENT_OK) status = paper_experiment_qp_warm(&ws->qp, ws->Acon, 0, ws->work);
        }
    }
    return status;
}


/* The rows' b for the state's move ws->dx0: b = b0 - bxa dx0_a - bxb dx0_b. */
static void qp_rows_for_state(NMPC *ws)
{
#if NCS > 0
    int r;
    for (r = 0; r < NC; ++r) {
        const int s = r % NCS;
        const double *dxa = ws->dx0 + row_a[s] * NX;
        double w = ws->b0[r];
        int q;
        for (q = 0; q < NX; ++q) w -= ws->bxa[(size_t)r * NX + q] * dxa[q];
        if (row_b[s] >= 0) {
            const double *dxb = ws->dx0 + row_b[s] * NX;
            for (q = 0; q < NX; ++q) w -= ws->bxb[(size_t)r * NX + q] * dxb[q];
        }
        ws->b[r] = w;
    }
#else
    (void)ws;
#endif
}

static int qp_live_rows(NMPC const *ws)
{
    (void)ws;
    return NC;
}

static double qp_row_reach(NMPC *ws, int r)
{
    return ws->reach[r];
}

static double *qp_solution(NMPC *ws)
{
    return ws->qp.x;
}

/* KKT residual of the current linearisation at the QP point y with the stored multipliers:
 * stationarity, primal infeasibility (rows, bounds, defects) and complementarity (inf-norms). */
static double qp_kkt_residual(NMPC const *ws)
{
    double res = 0.0, st[NQ];
    int v, r, l;
    const double *lam = ws->lam;
    for (v = 0; v < NQ; ++v) st[v] = ws->g[v] - lam[v] + lam[NQ + v];
    for (v = NV; v < NQ; ++v) st[v] += SOFT_QUAD * ws->y[v];
    for (r = 0; r < NC; ++r) {
        const double lr = lam[2 * NQ + r];
        const double *a = ws->Acon + (size_t)r * NQ;
        double ay = 0.0, viol;
        for (v = NV; v < NQ; ++v) ay += a[v] * ws->y[v];
        if (lr != 0.0) {
            for (v = 0; v < NQ; ++v) st[v] += a[v] * lr;
        }
        viol = ay - ws->b[r];
        if (viol > res) res = viol;
        if (fabs(lr * viol) > res) res = fabs(lr * viol);
    }
    for (v = 0; v < NQ; ++v) {
        if (fabs(st[v]) > res) res = fabs(st[v]);
        if (ws->lb[v] - ws->y[v] > res) res = ws->lb[v] - ws->y[v];
        if (ws->y[v] - ws->ub[v] > res) res = ws->y[v] - ws->ub[v];
        if (ws->lb[v] > -QP_INF && fabs(lam[v] * (ws->y[v] - ws->lb[v])) > res)
            res = fabs(lam[v] * (ws->y[v] - ws->lb[v]));
        if (ws->ub[v] < QP_INF && fabs(lam[NQ + v] * (ws->ub[v] - ws->y[v])) > res)
            res = fabs(lam[NQ + v] * (ws->ub[v] - ws->y[v]));
    }
    for (l = 0; l < M * N * NX; ++l) {
        if (fabs(ws->d[l]) > res) res = fabs(ws->d[l]);
    }
    return res;
}

/* The QP model's cost and summed collision-row violation at the point y (NQ). */
static void qp_model_at(NMPC const *ws, const double *y, double *cost, double *violation)
{
    double q = 0.0, v = 0.0;
    int i, r, a, c;
    for (i = 0; i < M; ++i) {
        const int nb = NBLKR(i);
        const double *H = ws->H + hess_offset(i), *yi = y + VO(i);
        for (a = 0; a < nb; ++a) {
            double hy = 0.0;
            for (c = 0; c < nb; ++c) hy += H[(size_t)a * nb + c] * yi[c];
            q += yi[a] * (0.5 * hy + ws->g[VO(i) + a]);
        }
    }
    for (a = NV; a < NQ; ++a) q += y[a] * (0.5 * ws->H[hess_offset(M) + a - NV] * y[a] + ws->g[a]);
    for (r = 0; r < NC; ++r) {
        const double *row = ws->Acon + (size_t)r * NQ;
        double ay = 0.0;
        for (c = 0; c < NQ; ++c) ay += row[c] * y[c];
        if (ay > ws->b[r]) v += ay - ws->b[r];
    }
    *cost = q;
    *violation = v;
}

static int qp_solve(NMPC *ws, int cap)
{
    ws->qp.max_iter = cap;
    return paper_experiment_qp_solve(&ws->qp, ws->g, ws->Acon, ws->b, ws->lb, ws->ub);
}

static int qp_iter(NMPC const *ws)
{
    return ws->qp.iter;
}

static void qp_keep_working_set(NMPC *ws)
{
    memcpy(ws->lam, ws->qp.lam, sizeof(double) * (2 * NQ + NC));
    ws->nwork = ws->qp.nact;
    memcpy(ws->work, ws->qp.active, sizeof(int) * (size_t)ws->qp.nact);
}

/* The converged mode's merit weight mu raised to 4 times the rows' multipliers. */
static double qp_merit_weight(NMPC const *ws, double mu)
{
    int l;
    for (l = 2 * NQ; l < 2 * NQ + NC; ++l) {
        if (4.0 * ws->lam[l] > mu) mu = 4.0 * ws->lam[l];
    }
    return mu;
}

#if NCS > 0
/* 1 when a pair collision row has a positive multiplier in the last QP. */
static int qp_pair_active(NMPC const *ws)
{
    int r;
    for (r = 0; r < NC; ++r) {
        if (row_kind[r % NCS] == 0 && ws->lam[2 * NQ + r] > 0.0) return 1;
    }
    return 0;
}
#endif
