/* The team NMPC iterated to convergence (the "converged mode", off the real-time path):
 * Gauss-Newton steps with a line search on an L1 merit, from scratch to a KKT tolerance, with a
 * restart against the symmetric saddle of an active pair row. Included after mhe_vs_ekf_nmpc.inc by
 * the NMPC's generated source (same parameters). */

/* Sum of the collision violations max(0, h) of a plan's states; with s != NULL the slacks
 * max(0, h) of each row are stored. */
static double violation(NMPC const *ws, const double *x, double *s)
{
    double v = 0.0;
    int k, c;
    for (k = 1; k <= N; ++k) {
        for (c = 0; c < NCS; ++c) {
            double Ja[NX], Jb[NX];
            const double h = constraint(c, ws->row_scale, x + k * MNX, Ja, Jb);
            if (h > 0.0) v += h;
            if (s) s[(k - 1) * NCS + c] = h > 0.0 ? h : 0.0;
        }
    }
    return v;
}

/* Globalised update of the iterated mode: u += alpha du with the states simulated from x0,
 * alpha halved until the L1 merit (cost + mu * collision violation) decreases enough. */
static void apply_line_search(NMPC *ws, const double *x0)
{
    double mu = SOFT ? SOFT_WEIGHT : 1.0, phi0, dphi = 0.0, alpha = 1.0, v0;
    int l, trial;
    mu = qp_merit_weight(ws, mu);
    simulate_plan(ws, x0, ws->ubar, TRIAL_X(ws));
    v0 = violation(ws, TRIAL_X(ws), NULL);
    phi0 = lsq_cost(ws, TRIAL_X(ws), ws->ubar) + mu * v0;
    for (l = 0; l < NV; ++l) dphi += 2.0 * ws->g[l] * qp_solution(ws)[l];
    dphi -= mu * v0;
    for (trial = 0; trial < 12; ++trial, alpha *= 0.5) {
        double phi;
        int k, i;
        for (k = 0; k < N; ++k) {
            for (i = 0; i < M; ++i) {
                for (l = 0; l < NUR(i); ++l) {
                    const int c = k * MNU + UO(i) + l;
                    TRIAL_U(ws)[c] = clip(ws->ubar[c] + alpha * qp_solution(ws)[VO(i) + k * NUR(i) + l],
                                       ws->u_lo[UO(i) + l], ws->u_hi[UO(i) + l]);
                }
            }
        }
        simulate_plan(ws, x0, TRIAL_U(ws), TRIAL_X(ws));
        phi = lsq_cost(ws, TRIAL_X(ws), TRIAL_U(ws)) + mu * violation(ws, TRIAL_X(ws), NULL);
        if (phi <= phi0 + 1e-4 * alpha * (dphi < 0.0 ? dphi : 0.0)) break;
    }
    memcpy(ws->ubar, TRIAL_U(ws), sizeof(ws->ubar));
    memcpy(ws->xbar, TRIAL_X(ws), sizeof(ws->xbar));
#if SOFT
    violation(ws, ws->xbar, ws->sbar);
#endif
}

/* Gauss-Newton steps from a prepared plan until the KKT residual is below tol. */
static int iterate(NMPC *ws, const double *x0, int max_iter, double tol)
{
    int it, status, qp_total = 0;
    for (it = 0;; ++it) {
        if (it > 0) {
            status = prepare(ws);
            if (status != MHE_VS_EKF_OK) break;
            qp_data(ws, x0);
            ws->kkt = qp_kkt_residual(ws);
            if (ws->kkt < tol) break;
            if (it >= max_iter) {
                status = MHE_VS_EKF_NOT_CONVERGED;
                break;
            }
        }
        status = qp_step(ws, x0, CONVERGED_QP_MAX_ITER);
        qp_total += ws->qp_iterations;
        ws->gn_iterations = it + 1;
        if (status != MHE_VS_EKF_OK) {
            fallback(ws, x0);
            break;
        }
        apply_line_search(ws, x0);
    }
    ws->prepared = 0;
    ws->qp_iterations = qp_total;
    ws->cost = plan_cost(ws);
    ws->stats_valid = 1;
    return status;
}

int NMPC_FN(iterate)(NMPC *ws, const double *x0)
{
    const double t0 = mhe_vs_ekf_seconds();
    int status = feedback_check(ws, x0);
    if (status != MHE_VS_EKF_OK) return status;
    if (ws->iterations <= 1) return NMPC_FN(feedback)(ws, x0);
    save_plan(ws);
    status = iterate(ws, x0, ws->iterations, ws->kkt_tolerance);
    /* stopping at the iteration limit is what the iterated mode does each sample */
    ws->status = guard_plan(ws, status == MHE_VS_EKF_NOT_CONVERGED ? MHE_VS_EKF_OK : status);
    ws->feedback_time = mhe_vs_ekf_seconds() - t0;
    return ws->status;
}

int NMPC_FN(solve)(NMPC *ws, const double *x0, double t)
{
    if (!ws) return MHE_VS_EKF_NULL_ARGUMENT;
    return NMPC_FN(solve_to)(ws, x0, t, SOLVE_DEFAULT_STEPS, ws->kkt_tolerance);
}

int NMPC_FN(solve_to)(NMPC *ws, const double *x0, double t, int max_iter, double tol)
{
    const double t0 = mhe_vs_ekf_seconds();
    int status = usable(ws, 0);
    if (status == MHE_VS_EKF_OK && !x0) status = MHE_VS_EKF_NULL_ARGUMENT;
    if (status == MHE_VS_EKF_OK && (max_iter < 1 || max_iter > SOLVE_STEP_LIMIT ||
                             !mhe_vs_ekf_all_finite(1, &tol) || !(tol > 0.0)))
        status = MHE_VS_EKF_BAD_ARGUMENT;
    if (status == MHE_VS_EKF_OK) status = NMPC_FN(initialize)(ws, x0, t);   /* checks x0 and t */
    if (status != MHE_VS_EKF_OK) return status;
    save_plan(ws);   /* the initial plan: what a solve that blows up leaves */
    prepare(ws);
    ws->status = iterate(ws, x0, max_iter, tol);
    if (ws->status == MHE_VS_EKF_QP_INFEASIBLE && ws->gn_iterations == 1) {
        /* The reference speeds can make the first linearised collision rows unreachable
         * (robots on the boundary of a constraint): start again from standing still, which
         * keeps the robots' distances when the observer only moves. */
        int l;
        for (l = 0; l < N * MNU; ++l) ws->ubar[l] = clip(0.0, ws->u_lo[l % MNU], ws->u_hi[l % MNU]);
        simulate_plan(ws, x0, ws->ubar, ws->xbar);
        ws->nwork = 0;
        prepare(ws);
        ws->status = iterate(ws, x0, max_iter, tol);
    }
#if NCS > 0
    if (ws->status == MHE_VS_EKF_OK && qp_pair_active(ws)) {
        /* Gauss-Newton does not see the negative curvature of an active (concave) pair
         * constraint: from a symmetric start (robots meeting head-on at one height) it can
         * converge to the symmetric saddle. Restart from a perturbed plan, keep the better. */
        const double cost = ws->cost, kkt = ws->kkt;
        const int gn = ws->gn_iterations, qpi = ws->qp_iterations, nwork = ws->nwork;
        int l;
        memcpy(ws->usave, ws->ubar, sizeof(ws->usave));
        memcpy(ws->xsave, ws->xbar, sizeof(ws->xsave));
        memcpy(ws->ssave, ws->sbar, sizeof(ws->ssave));
        memcpy(ws->wsave, ws->work, sizeof(ws->wsave));
        for (l = 0; l < N * MNU; ++l) {
            const double kick = 0.02 * (double)((l * 37) % 11 - 5) / 5.0;
            ws->ubar[l] = clip(ws->ubar[l] + kick, ws->u_lo[l % MNU], ws->u_hi[l % MNU]);
        }
        simulate_plan(ws, x0, ws->ubar, ws->xbar);
        ws->nwork = 0;
        prepare(ws);
        ws->status = iterate(ws, x0, max_iter, tol);
        ws->gn_iterations += gn;
        ws->qp_iterations += qpi;
        if (ws->status != MHE_VS_EKF_OK || !(ws->cost < cost - 1e-9 * (1.0 + fabs(cost)))) {
            memcpy(ws->ubar, ws->usave, sizeof(ws->usave));
            memcpy(ws->xbar, ws->xsave, sizeof(ws->xsave));
            memcpy(ws->sbar, ws->ssave, sizeof(ws->ssave));
            memcpy(ws->work, ws->wsave, sizeof(ws->wsave));
            ws->nwork = nwork;
            ws->cost = cost;
            ws->kkt = kkt;
            ws->status = MHE_VS_EKF_OK;
        }
    }
#endif
    ws->status = guard_plan(ws, ws->status);
    ws->feedback_time = mhe_vs_ekf_seconds() - t0;
    return ws->status;
}

