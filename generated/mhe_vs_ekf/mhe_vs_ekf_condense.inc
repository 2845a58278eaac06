/* The condensing of the team NMPC: per robot, the linearised dynamics along the plan give the
 * state sensitivities Phi_k = dx_k/dx_0 and propagated defects c_k; the gradient and its change
 * with dx_0 follow by one backward pass. What the QP back-end keeps besides (the dense one:
 * Gam_k,j = dx_k/du_j, S_k = W_k + A_k' S_k+1 A_k and the Hessian; the structured one: the stage
 * weights) it adds through its qp_condense_* functions, and it builds the collision rows
 * (qp_condense_rows). Included by the NMPC's generated source after the QP back-end (same
 * parameters). */

/* Robot i's Jacobians A_k, B_k and defects d_k = f(x_k, u_k) - x_k+1 along the plan. */
static int linearise_robot(NMPC *ws, int i)
{
    int k, l;
    for (k = 0; k < N; ++k) {
        double xn[NX];
        const double *xk1 = ws->xbar + (k + 1) * MNX + i * NX;
        dynamics(i, ws->xbar + k * MNX + i * NX, ws->ubar + k * MNU + UO(i),
                 ws->xi + k * NXI, xn, ws->A + IA(i, k), ws->B + IB(i, k));
        for (l = 0; l < NX; ++l) ws->d[ID(i, k) + l] = xn[l] - xk1[l];
    }
    return mhe_vs_ekf_all_finite(N * NX, ws->d + ID(i, 0)) ? MHE_VS_EKF_OK : MHE_VS_EKF_NOT_FINITE;
}

/* Forward: Phi_k, c_k (and the back-end's sensitivities) for k = 1..N. */
static void forward_pass(NMPC *ws, int i)
{
    int k, l;
    for (k = 1; k <= N; ++k) {
        const double *Ak = ws->A + IA(i, k - 1);
        double *Phik = ws->Phi + ID(i, k - 1) * NX, *ck = ws->c + ID(i, k - 1);
        if (k == 1) {
            memcpy(Phik, Ak, sizeof(double) * NX * NX);
            memcpy(ck, ws->d + ID(i, 0), sizeof(double) * NX);
        } else {
            const double *Php = ws->Phi + ID(i, k - 2) * NX, *cp = ws->c + ID(i, k - 2);
            mhe_vs_ekf_mat_mul(NX, NX, NX, Ak, Php, Phik);
            for (l = 0; l < NX; ++l) {
                int m2;
                double v = ws->d[ID(i, k - 1) + l];
                for (m2 = 0; m2 < NX; ++m2) v += Ak[l * NX + m2] * cp[m2];
                ck[l] = v;
            }
        }
        qp_condense_gamma(ws, i, k);
    }
}

/* The gradient lam_k and its dx0 part Lam_k one stage back: lam_k = W_k (e_k + c_k)
 * + A_k' lam_k+1 (from k = N, where A_k' lam_k+1 is absent), Lam_k = W_k Phi_k + A_k' Lam_k+1. */
static void costate_step(NMPC const *ws, int i, int k, const double *W, const double *e,
                         double *lam, double *Lam)
{
    const double *ck = ws->c + ID(i, k - 1), *Phik = ws->Phi + ID(i, k - 1) * NX;
    int l;
    if (k == N) {
        for (l = 0; l < NX; ++l) {
            int m2;
            lam[l] = W[l] * (e[l] + ck[l]);
            for (m2 = 0; m2 < NX; ++m2) Lam[l * NX + m2] = W[l] * Phik[l * NX + m2];
        }
    } else {
        /* A_k' lam_k+1 etc. with A_k the step k -> k+1 */
        const double *Ak = ws->A + IA(i, k);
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
        memcpy(lam, ln, sizeof(ln));
        memcpy(Lam, Ln, sizeof(Ln));
    }
}

/* Backward: per stage k = N..1 the costates, then stage j = k - 1's gradient g0 and its change
 * per dx0 (Gx), and the back-end's part (its Hessian column j). */
static void backward_pass(NMPC *ws, int i)
{
    const int nu = NUR(i);
    double lam[NX], S[NX * NX], Lam[NX * NX];
    int k, l;
    memset(lam, 0, sizeof(lam));
    memset(S, 0, sizeof(S));
    memset(Lam, 0, sizeof(Lam));
    for (k = N; k >= 1; --k) {
        const int jj = k - 1;
        const double *Bj = ws->B + IB(i, jj);
        double W[NX], e[NX];
        stage_residual(ws, i, k, ws->xbar + k * MNX + i * NX, W, e);
        qp_condense_weights(ws, i, k, W);
        costate_step(ws, i, k, W, e, lam, Lam);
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
        qp_condense_hessian(ws, i, k, W, S);
    }
}

/* Robot i's QP bounds (the speed limits about the plan's speeds) and its QP point y = 0. */
static void robot_bounds(NMPC *ws, int i)
{
    const int nu = NUR(i);
    int l;
    for (l = 0; l < N * nu; ++l) {
        const int v = VO(i) + l, c = UO(i) + l % nu;
        ws->lb[v] = ws->u_lo[c] - ws->ubar[(l / nu) * MNU + c];
        ws->ub[v] = ws->u_hi[c] - ws->ubar[(l / nu) * MNU + c];
        ws->y[v] = 0.0;
    }
}

/* Linearisation, condensing of each robot, bounds, collision rows. A non-finite H (or model)
 * fails the QP's factorisation. */
static int linearise_condense(NMPC *ws)
{
    int i;
    for (i = 0; i < M; ++i) {
        const int status = linearise_robot(ws, i);
        if (status != MHE_VS_EKF_OK) return status;
        forward_pass(ws, i);
        backward_pass(ws, i);
        robot_bounds(ws, i);
    }
    return qp_condense_rows(ws);
}
