/* The MHE of one robot, iterated to convergence: Gauss-Newton with backtracking on an l1 merit
 * function. Included after mixed_team_mhe.inc by the robot's generated source (same parameters). */

/* One measurement row's loss at z^2 = V r^2: quadratic, or Huber beyond HUBER sigmas. */
static double loss(double z2)
{
#if ROBUST
    if (z2 > HUBER * HUBER) return 2.0 * HUBER * sqrt(z2) - HUBER * HUBER;
#endif
    return z2;
}

/* The objective over the first n samples of the window; a gated measurement costs
 * GATE_THRESHOLD (so windows that gated different samples compare). */
static double objective(MHE const *e, int n)
{
    double L[NX * NX], v[NX], z[NX], h[NY], H[NY * NX];
    double cost;
    int k, i;
    memcpy(L, e->P0, sizeof(L));
    if (mixed_team_cholesky(NX, L) != MIXED_TEAM_OK) return HUGE_VAL;
    for (i = 0; i < NX; ++i) v[i] = e->x[0][i] - e->xbar[i];
    cost = mixed_team_mahalanobis2(NX, L, v, z);
    for (k = 0; k < n; ++k) {
        if (!e->yvalid[k]) {
            if (e->ygated[k]) cost += GATE_THRESHOLD;
            continue;
        }
        mhe_measure(e->x[k], h, H);
        for (i = 0; i < NY; ++i) {
            const double r = angle_row[i] ? mixed_team_wrap_angle(e->y[k][i] - h[i]) : e->y[k][i] - h[i];
            cost += loss(e->measurement_weight[i] * r * r);
        }
    }
    for (k = 0; k + 1 < n; ++k) {
        for (i = 0; i < NW; ++i) {
            const double r = e->w[k][i] - e->odo[k][i];
            cost += odo_weight(e, k, i) * r * r;
        }
    }
    return cost;
}

static double objective(MHE const *e, int n);
/* l1 merit of the iterated mode: objective + penalty * sum |f(x_k, w_k) - x_{k+1}|. */
static double merit(MHE *e, double penalty)
{
    double fx[NX], F[NX * NX], G[NX * NW], v = objective(e, e->n);
    int k, i;
    for (k = 0; k + 1 < e->n; ++k) {
        mhe_dynamics(e->x[k], e->w[k], fx, F, G);
        for (i = 0; i < NX; ++i) v += penalty * fabs(fx[i] - e->x[k + 1][i]);
    }
    return v;
}

/* Penalty above the dynamics' multipliers (those of the objective: twice the costates
 * lambda_{k+1} = Pp_{k+1}^-1 (dx_{k+1} - xp_{k+1}) of the smoother's half-objective). */
static double merit_penalty(MHE *e)
{
    double lam[NX], top = 0.0;
    int k, j;
    for (k = 0; k + 1 < e->n; ++k) {
        for (j = 0; j < NX; ++j) lam[j] = e->dx[k + 1][j] - e->xp[k + 1][j];
        mixed_team_cholesky_solve(NX, 1, e->Lp[k], lam);
        for (j = 0; j < NX; ++j) {
            if (fabs(lam[j]) > top) top = fabs(lam[j]);
        }
    }
    return 4.0 * top + 1.0;
}

/* A GN step with backtracking on the l1 merit (iterated mode): full steps where they decrease
 * it, halved up to LINE_SEARCH_STEPS times otherwise; a step below tol is taken as it is. */
static int step_with_line_search(MHE *e, double tol)
{
    double alpha = 1.0, m0, penalty, norm = 0.0;
    int status = direction(e), t, k, i;
    if (status != MIXED_TEAM_OK) return status;
    for (k = 0; k < e->n; ++k) {
        for (i = 0; i < NX; ++i) norm = fabs(e->dx[k][i]) > norm ? fabs(e->dx[k][i]) : norm;
    }
    for (k = 0; k + 1 < e->n; ++k) {
        for (i = 0; i < NW; ++i) norm = fabs(e->dw[k][i]) > norm ? fabs(e->dw[k][i]) : norm;
    }
    if (norm < tol) {
        apply(e, 1.0, 1);
        e->merit_here = HUGE_VAL;
        return MIXED_TEAM_OK;
    }
    penalty = merit_penalty(e);
    if (penalty > e->penalty) {
        e->penalty = penalty;
        e->merit_here = HUGE_VAL;
    }
    m0 = e->merit_here < HUGE_VAL ? e->merit_here : merit(e, e->penalty); /* the last trial's */
    memcpy(e->x_save, e->x, sizeof(e->x));
    memcpy(e->w_save, e->w, sizeof(e->w));
    for (t = 0; t < LINE_SEARCH_STEPS; ++t) {
        double trial;
        apply(e, alpha, alpha == 1.0);
        trial = merit(e, e->penalty);
        if (trial <= m0 + 1e-12 * (1.0 + fabs(m0))) { /* (rounding) */
            e->merit_here = trial;
            return MIXED_TEAM_OK;
        }
        memcpy(e->x, e->x_save, sizeof(e->x));
        memcpy(e->w, e->w_save, sizeof(e->w));
        alpha *= 0.5;
    }
    e->merit_here = m0;
    e->step_norm = 0.0; /* no decrease along the step: the iterate stays */
    memcpy(e->xq, e->x[e->n - 1], sizeof(e->xq));
    return MIXED_TEAM_NOT_CONVERGED;
}

/* Further GN iterations on a window with all its data; counts them in last_iterations. */
static int iterations(MHE *e, int max_iter, double tol)
{
    int it, status = MIXED_TEAM_OK;
    e->penalty = 0.0;
    e->merit_here = HUGE_VAL;
    for (it = 0; it < max_iter; ++it) {
        robust_weights(e, e->n);
        status = relinearise(e, 1);
        if (status == MIXED_TEAM_OK) status = step_with_line_search(e, tol);
        if (status == MIXED_TEAM_OK || status == MIXED_TEAM_NOT_CONVERGED) {
            if (!sane(e)) return MIXED_TEAM_DIVERGED;
        }
        if (status != MIXED_TEAM_OK) return status;
        ++e->last_iterations;
        if (e->step_norm < tol) return MIXED_TEAM_OK;
    }
    return MIXED_TEAM_NOT_CONVERGED;
}

/* GN iterations from the current window; a failure or divergence restores the iterate and the
 * estimate it started from. */
static int iterate(MHE *e, int max_iter, double tol)
{
    int status;
    save_good(e, e->xq, e->Pq);
    status = iterations(e, max_iter, tol);
    if (status != MIXED_TEAM_OK && status != MIXED_TEAM_NOT_CONVERGED) restore_good(e);
    return status;
}

int MHE_FN(iterate)(MHE *e, int max_iter, double tol)
{
    double t0;
    int status;
    if (!e) return MIXED_TEAM_NULL_ARGUMENT;
    if (e->ready != READY_MAGIC) return MIXED_TEAM_NOT_INITIALIZED;
    if (!e->started) return MIXED_TEAM_NOT_STARTED;
    if (e->prepared) return MIXED_TEAM_NOT_PREPARED; /* the newest sample has no data yet */
    if (max_iter < 1 || max_iter > MAX_ITERATIONS || !(tol > 0.0 && tol - tol == 0.0))
        return MIXED_TEAM_BAD_ARGUMENT;
    t0 = mixed_team_seconds();
    e->last_iterations = 0;
    status = iterate(e, max_iter, tol);
    e->feedback_time = mixed_team_seconds() - t0;
    return status;
}

double MHE_FN(cost)(MHE const *e)
{
    if (!e || !e->started) return 0.0;
    return objective(e, e->prepared ? e->n - 1 : e->n); /* the newest sample may lack data */
}

