/* The condensing of the team NMPC: per robot, the linearised dynamics along the plan give the
 * state sensitivities Phi_k = dx_k/dx_0, Gam_k,j = dx_k/du_j and propagated defects c_k; the
 * robot's block of the condensed Hessian, its gradient and the gradient's change with dx_0 follow
 * by one backward pass (S_k = W_k + A_k' S_k+1 A_k). The collision rows couple two robots at one
 * stage: h(x_k) + J (Phi_k dx_0 + Gam_k du + c_k) <= s. With the structured QP (STRUCTURED) no
 * Gam and no Hessian are formed (the QP works on A, B and the stage weights) and only the rows in
 * reach are built (live_rows). Included by the NMPC's generated source after turning_observer_nmpc.inc (same
 * parameters). */

#if STRUCTURED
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
    if (r >= NR) return TURNING_OBSERVER_QP_MAX_ITER;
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
    return TURNING_OBSERVER_OK;
}
#endif

/* Live row r's minimum over the bound box (computed once per preparation). */
static double row_box_min(NMPC *ws, int r)
{
    if (ws->reach[r] >= QP_INF) {
        double cp[2 * NBLK], m = 0.0;
        int side, l;
        const qs_model md = qp_model(ws);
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
 * PRUNE_ALLOWANCE of the plan. TURNING_OBSERVER_QP_MAX_ITER when more than NR are. */
static int live_rows(NMPC *ws)
{
#if NCS > 0
    double e[M];
    int i, k, s, status = TURNING_OBSERVER_OK;
    position_reach(ws);
    for (i = 0; i < M; ++i) e[i] = PRUNE_ALLOWANCE;
    for (i = 0; i < ws->qs.nrow; ++i) ws->row_live[ws->row_id[i]] = -1;
    ws->qs.nrow = 0;
    for (k = 1; k <= N && status == TURNING_OBSERVER_OK; ++k)
        for (s = 0; s < NCS && status == TURNING_OBSERVER_OK; ++s)
            if (row_in_reach(ws, s, k, e)) status = add_row(ws, s, k);
    return status;
#else
    ws->qs.nrow = 0;
    return TURNING_OBSERVER_OK;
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
            if (ws->row_live[(k - 1) * NCS + s] < 0 && row_in_reach(ws, s, k, e) && add_row(ws, s, k) != TURNING_OBSERVER_OK)
                return;
    }
#else
    (void)ws;
#endif
}
#else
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
#endif

/* Linearisation, condensing of each robot, collision rows, bounds. */
static int linearise_condense(NMPC *ws)
{
    int i, k, j, l, r, s;
#if STRUCTURED
    int status;
#endif
    for (i = 0; i < M; ++i) {
        const int nu = NUR(i);
        double *A = ws->A, *B = ws->B;
#if !STRUCTURED   /* the structured QP works on A, B and the weights: no Gam, no H */
        const int nb = NBLKR(i);
        double *H = ws->H + hess_offset(i);
#endif
        double lam[NX], S[NX * NX], Lam[NX * NX];
        memset(lam, 0, sizeof(lam));
        memset(S, 0, sizeof(S));
        memset(Lam, 0, sizeof(Lam));
        for (k = 0; k < N; ++k) {
            double xn[NX];
            const double *xk1 = ws->xbar + (k + 1) * MNX + i * NX;
            dynamics(i, ws->xbar + k * MNX + i * NX, ws->ubar + k * MNU + UO(i),
                     ws->xi + k * NXI, xn, A + IA(i, k), B + IB(i, k));
            for (l = 0; l < NX; ++l) ws->d[ID(i, k) + l] = xn[l] - xk1[l];
        }
        if (!turning_observer_all_finite(N * NX, ws->d + ID(i, 0))) return TURNING_OBSERVER_NOT_FINITE;
        /* forward: Phi_k, c_k (and Gam_k,j for the dense QP) for k = 1..N */
        for (k = 1; k <= N; ++k) {
            const double *Ak = A + IA(i, k - 1);
            double *Phik = ws->Phi + ID(i, k - 1) * NX, *ck = ws->c + ID(i, k - 1);
            if (k == 1) {
                memcpy(Phik, Ak, sizeof(double) * NX * NX);
                memcpy(ck, ws->d + ID(i, 0), sizeof(double) * NX);
            } else {
                const double *Php = ws->Phi + ID(i, k - 2) * NX, *cp = ws->c + ID(i, k - 2);
                turning_observer_mat_mul(NX, NX, NX, Ak, Php, Phik);
                for (l = 0; l < NX; ++l) {
                    int m2;
                    double v = ws->d[ID(i, k - 1) + l];
                    for (m2 = 0; m2 < NX; ++m2) v += Ak[l * NX + m2] * cp[m2];
                    ck[l] = v;
                }
#if !STRUCTURED
                for (j = 0; j < k - 1; ++j) {
                    mul_A_X(i, Ak, ws->Gam + IG(i, k - 1, j), ws->Gam + IG(i, k, j));
                }
#endif
            }
#if !STRUCTURED
            memcpy(ws->Gam + IG(i, k, k - 1), B + IB(i, k - 1), sizeof(double) * NX * nu);
#endif
        }
        /* backward: gradient (lam), its dx0 part (Lam) and S_k = W_k + A_k' S_k+1 A_k */
        for (k = N; k >= 1; --k) {
            double W[NX], e[NX], T[NX * NX];
            const double *ck = ws->c + ID(i, k - 1), *Phik = ws->Phi + ID(i, k - 1) * NX;
            stage_residual(ws, i, k, ws->xbar + k * MNX + i * NX, W, e);
#if STRUCTURED
            memcpy(ws->Wd + ID(i, k - 1), W, sizeof(W));
            (void)T;
#endif
            if (k == N) {
                for (l = 0; l < NX; ++l) {
                    int m2;
                    lam[l] = W[l] * (e[l] + ck[l]);
                    for (m2 = 0; m2 < NX; ++m2) {
                        Lam[l * NX + m2] = W[l] * Phik[l * NX + m2];
                        S[l * NX + m2] = (l == m2) ? W[l] : 0.0;
                    }
                }
            } else {
                /* A_k' lam_k+1 etc. with A_k the step k -> k+1 */
                const double *Ak = A + IA(i, k);
                double ln[NX], Ln[NX * NX];
                for (l = 0; l < NX; ++l) {
                    int m2, q;
                    double v = W[l] * (e[l] + ck[l]);
                    for (q = 0; q < NX; ++q) v += Ak[q * NX + l] * lam[q];
                    ln[l] = v;
                    for (m2 = 0; m2 < NX; ++m2) {
                        double w = W[l] * Phik[l * NX + m2];
                        for (q = 0; q < NX; ++q) w += Ak[q * NX + l] * Lam[q * NX + m2];
                        Ln[l * NX + m2] = w;
                    }
                }
                memcpy(lam, ln, sizeof(lam));
                memcpy(Lam, Ln, sizeof(Lam));
#if !STRUCTURED
                /* S = W + A' S A */
                turning_observer_mat_mul(NX, NX, NX, S, Ak, T);
                for (l = 0; l < NX; ++l) {
                    int m2, q;
                    for (m2 = 0; m2 < NX; ++m2) {
                        double w = (l == m2) ? W[l] : 0.0;
                        for (q = 0; q < NX; ++q) w += Ak[q * NX + l] * T[q * NX + m2];
                        Ln[l * NX + m2] = w;
                    }
                }
                memcpy(S, Ln, sizeof(S));
#endif
            }
            /* stage j = k - 1: gradient, dx0 part, Hessian column j */
            {
                const int jj = k - 1;
                const double *Bj = B + IB(i, jj);
#if !STRUCTURED
                double Z[NX * NU], Zn[NX * NU];
#endif
                for (l = 0; l < nu; ++l) {
                    const int v = VO(i) + jj * nu + l, c = jj * MNU + UO(i) + l;
                    int q, m2;
                    double gv = Rw[UO(i) + l] * (ws->ubar[c] - ws->uref[c]);
                    for (q = 0; q < NX; ++q) gv += Bj[q * nu + l] * lam[q];
                    ws->g0[v] = gv;
                    for (m2 = 0; m2 < NX; ++m2) {
                        double w = 0.0;
                        for (q = 0; q < NX; ++q) w += Bj[q * nu + l] * Lam[q * NX + m2];
                        ws->Gx[(size_t)v * NX + m2] = w;
                    }
                }
#if !STRUCTURED
                /* Z = S_k B_j, H_jj = R + B_j' Z; then H_ij = B_i' A_i+1' ... A_j' Z */
                turning_observer_mat_mul(NX, NX, nu, S, Bj, Z);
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
#endif
            }
        }
        /* a non-finite H (or model) fails the QP's factorisation */
        for (l = 0; l < N * nu; ++l) {
            const int v = VO(i) + l, c = UO(i) + l % nu;
            ws->lb[v] = ws->u_lo[c] - ws->ubar[(l / nu) * MNU + c];
            ws->ub[v] = ws->u_hi[c] - ws->ubar[(l / nu) * MNU + c];
            ws->y[v] = 0.0;
        }
    }
#if STRUCTURED
    (void)r; (void)s; (void)j;
    if (!turning_observer_all_finite(NQ, ws->g0)) return TURNING_OBSERVER_NOT_FINITE;
    status = live_rows(ws);
    if (status == TURNING_OBSERVER_OK && !turning_observer_all_finite(ws->qs.nrow, ws->b0)) status = TURNING_OBSERVER_NOT_FINITE;
    return status;
#else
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
    if (!turning_observer_all_finite(NQ, ws->g0) || !turning_observer_all_finite(NC, ws->b0)) return TURNING_OBSERVER_NOT_FINITE;
    row_reach(ws);
    (void)r; (void)s;
    return TURNING_OBSERVER_OK;
#endif
}
