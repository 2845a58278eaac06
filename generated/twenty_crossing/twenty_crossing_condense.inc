/* The condensing of the team NMPC: per robot, the linearised dynamics along the plan give the
 * state sensitivities Phi_k = dx_k/dx_0, Gam_k,j = dx_k/du_j and propagated defects c_k; the
 * robot's block of the condensed Hessian, its gradient and the gradient's change with dx_0 follow
 * by one backward pass (S_k = W_k + A_k' S_k+1 A_k). The collision rows couple two robots at one
 * stage: h(x_k) + J (Phi_k dx_0 + Gam_k du + c_k) <= s. Included by the NMPC's generated source
 * after twenty_crossing_nmpc.inc (same parameters). */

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
            for (v = robots[side] * NBLK; v < robots[side] * NBLK + k * NU; ++v)
                m += row[v] > 0.0 ? row[v] * ws->lb[v] : row[v] * ws->ub[v];
        }
        ws->reach[r] = SOFT ? -QP_INF : m;
    }
#else
    (void)ws;
#endif
}

/* Linearisation, condensing of each robot, collision rows, bounds. */
static int linearise_condense(NMPC *ws)
{
    int i, k, j, l, r, s;
    for (i = 0; i < M; ++i) {
        double *A = ws->A, *B = ws->B;
        double *H = ws->H + (size_t)i * NBLK * NBLK;
        double lam[NX], S[NX * NX], Lam[NX * NX];
        memset(lam, 0, sizeof(lam));
        memset(S, 0, sizeof(S));
        memset(Lam, 0, sizeof(Lam));
        for (k = 0; k < N; ++k) {
            double xn[NX];
            const double *xk1 = ws->xbar + (k + 1) * MNX + i * NX;
            dynamics(i, ws->xbar + k * MNX + i * NX, ws->ubar + k * MNU + i * NU,
                     ws->xi + k * NXI, xn, A + IA(i, k), B + IB(i, k));
            for (l = 0; l < NX; ++l) ws->d[ID(i, k) + l] = xn[l] - xk1[l];
        }
        if (!twenty_crossing_all_finite(N * NX, ws->d + ID(i, 0))) return TWENTY_CROSSING_NOT_FINITE;
        /* forward: Phi_k, c_k, Gam_k,j for k = 1..N */
        for (k = 1; k <= N; ++k) {
            const double *Ak = A + IA(i, k - 1);
            double *Phik = ws->Phi + ID(i, k - 1) * NX, *ck = ws->c + ID(i, k - 1);
            if (k == 1) {
                memcpy(Phik, Ak, sizeof(double) * NX * NX);
                memcpy(ck, ws->d + ID(i, 0), sizeof(double) * NX);
            } else {
                const double *Php = ws->Phi + ID(i, k - 2) * NX, *cp = ws->c + ID(i, k - 2);
                twenty_crossing_mat_mul(NX, NX, NX, Ak, Php, Phik);
                for (l = 0; l < NX; ++l) {
                    int m2;
                    double v = ws->d[ID(i, k - 1) + l];
                    for (m2 = 0; m2 < NX; ++m2) v += Ak[l * NX + m2] * cp[m2];
                    ck[l] = v;
                }
                for (j = 0; j < k - 1; ++j) {
                    mul_A_X(Ak, ws->Gam + IG(i, k - 1, j), ws->Gam + IG(i, k, j));
                }
            }
            memcpy(ws->Gam + IG(i, k, k - 1), B + IB(i, k - 1), sizeof(double) * NX * NU);
        }
        /* backward: gradient (lam), its dx0 part (Lam) and S_k = W_k + A_k' S_k+1 A_k */
        for (k = N; k >= 1; --k) {
            double W[NX], e[NX], T[NX * NX];
            const double *ck = ws->c + ID(i, k - 1), *Phik = ws->Phi + ID(i, k - 1) * NX;
            stage_residual(ws, i, k, ws->xbar + k * MNX + i * NX, W, e);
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
                /* S = W + A' S A */
                twenty_crossing_mat_mul(NX, NX, NX, S, Ak, T);
                for (l = 0; l < NX; ++l) {
                    int m2, q;
                    for (m2 = 0; m2 < NX; ++m2) {
                        double w = (l == m2) ? W[l] : 0.0;
                        for (q = 0; q < NX; ++q) w += Ak[q * NX + l] * T[q * NX + m2];
                        Ln[l * NX + m2] = w;
                    }
                }
                memcpy(S, Ln, sizeof(S));
            }
            /* stage j = k - 1: gradient, dx0 part, Hessian column j */
            {
                const int jj = k - 1;
                const double *Bj = B + IB(i, jj);
                double Z[NX * NU], Zn[NX * NU];
                for (l = 0; l < NU; ++l) {
                    const int v = i * NBLK + jj * NU + l;
                    int q, m2;
                    double gv = Rw[l] * (ws->ubar[jj * MNU + i * NU + l] - ws->uref[jj * MNU + i * NU + l]);
                    for (q = 0; q < NX; ++q) gv += Bj[q * NU + l] * lam[q];
                    ws->g0[v] = gv;
                    for (m2 = 0; m2 < NX; ++m2) {
                        double w = 0.0;
                        for (q = 0; q < NX; ++q) w += Bj[q * NU + l] * Lam[q * NX + m2];
                        ws->Gx[(size_t)v * NX + m2] = w;
                    }
                }
                /* Z = S_k B_j, H_jj = R + B_j' Z; then H_ij = B_i' A_i+1' ... A_j' Z */
                twenty_crossing_mat_mul(NX, NX, NU, S, Bj, Z);
                for (j = jj; j >= 0; --j) {
                    double Hb[NU * NU];
                    int a, bb;
                    if (j < jj) {
                        mul_At_X(A + IA(i, j + 1), Z, Zn);
                        memcpy(Z, Zn, sizeof(Z));
                    }
                    mul_Bt_X(B + IB(i, j), Z, Hb);
                    if (j == jj) {
                        for (a = 0; a < NU; ++a) Hb[a * NU + a] += Rw[a];
                    }
                    for (a = 0; a < NU; ++a) {
                        for (bb = 0; bb < NU; ++bb) {
                            H[(size_t)(j * NU + a) * NBLK + jj * NU + bb] = Hb[a * NU + bb];
                            H[(size_t)(jj * NU + bb) * NBLK + j * NU + a] = Hb[a * NU + bb];
                        }
                    }
                }
            }
        }
        /* a non-finite H fails its Cholesky factorisation */
        for (l = 0; l < NBLK; ++l) {
            const int v = i * NBLK + l, c = i * NU + l % NU;
            ws->lb[v] = u_min[c] - ws->ubar[(l / NU) * MNU + c];
            ws->ub[v] = u_max[c] - ws->ubar[(l / NU) * MNU + c];
            ws->y[v] = 0.0;
        }
    }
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
                row = ws->Acon + (size_t)r * NQ + rob * NBLK;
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
                    for (a = 0; a < NU; ++a) {
                        row[j * NU + a] = row_gamma(J[side], G, a);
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
    if (!twenty_crossing_all_finite(NQ, ws->g0) || !twenty_crossing_all_finite(NC, ws->b0)) return TWENTY_CROSSING_NOT_FINITE;
    row_reach(ws);
    (void)r; (void)s;
    return TWENTY_CROSSING_OK;
}
