/* The team's centralised NMPC (paper eq. 7-12) in the real-time iteration: Gauss-Newton,
 * multiple shooting, condensing per robot (twenty_crossing_condense.inc), a block-diagonal dual active-set QP
 * warm-started from the shifted previous solution. Instantiated by the generated source, which
 * includes <math.h>, <string.h>, twenty_crossing_linalg.h and twenty_crossing_timer.h before it defines the parameters
 * below, then, in this order: twenty_crossing_nmpc_problem.inc (the problem: rows, residuals, costs), the
 * QP back-end the spec chose (twenty_crossing_qp_dense.inc or twenty_crossing_qp_structured.inc: the qp_* functions
 * this file calls), twenty_crossing_condense.inc, this file, twenty_crossing_nmpc_converged.inc. Nothing is declared
 * ahead: each file calls only what the files before it define. The parameters:
 *
 *   NMPC            the workspace type;  NMPC_FN(name)  the public name of a call
 *   M NX NU NXI N   robots, states per robot, most speeds of a robot, observer speeds, stages
 *   NUR(i) UO(i)    robot i's own speeds and their offset in a team control vector
 *   VO(i) NBLKR(i)  robot i's first condensed variable (N UO(i)) and their count (N NUR(i))
 *   MNX MNU NBLK NV team state, team controls (sum of NUR(i)), most condensed variables of a
 *                   robot (N NU: local arrays only), condensed variables of all (N MNU)
 *   NCS NC NS NQ NB collision rows per stage and in all, slacks, QP variables, Hessian blocks
 *   HEADING DT      heading index, sample time;  SOFT SOFT_WEIGHT SOFT_QUAD  soft-row settings
 *   FORWARD_SPEED MIN_CATCH_UP turn_factor[M][4]   the turn's price (formulation "reach")
 *   TURN_SPEED(i) OBSERVER_TURN   the turn rate wz among robot i's speeds and the observer's
 *   DEFAULT_ITERATIONS DEFAULT_KKT_TOLERANCE DEFAULT_QP_CAP   the spec's solver settings (the
 *                   cap: active-set changes of one feedback); CONVERGED_QP_MAX_ITER  of solve()
 *   dynamics(i, x, u, xi, xn, A, B), reference(i, t, xr, ur), observer_speeds(t, xi)
 *   pair_function(xa, xb, h, Ja, Jb), observer_function(xa, h, Ja)   (collision rows, spec
 *   distances), mul_A_X, mul_At_X, mul_Bt_X, row_gamma   (kernels on the Jacobians' nonzeros
 *                   of robot i, their first argument; dense QP only)
 *   Qw Pw[M NX]     state and terminal weights, robot i's at i NX;  Rw u_min u_max[MNU]  speed
 *                   weights and limits, robot i's at UO(i)
 *   block_size row_distance row_kind row_a row_b   the spec's numbers
 *   MAX_TIME POSITION_BOX HEADING_BOX MAX_ROW_MARGIN   the boxes of what a call is given (the
 *                   header documents them); MAX_ITERATIONS SOLVE_STEP_LIMIT MAX_QP_CAP   the
 *                   settings' ranges (SOLVE_STEP_LIMIT: the most Gauss-Newton steps solve_to
 *                   takes);  the back-end's own (twenty_crossing_qp_structured.inc: QS QS_FN NR NW
 *                   PRUNE_ALLOWANCE NPOS position_state)
 *
 * Every entry point checks what it is given (NULL, call order, finite, box) before it changes
 * anything: a refused call leaves the workspace byte for byte as it was. A call that ends with
 * a plan outside twice the state box (or not finite) restores the plan it started from
 * (TWENTY_CROSSING_DIVERGED), so no call leaves a poisoned plan behind.
 *
 * Team control vectors (N x MNU): robot i's speed c of stage k at k MNU + UO(i) + c. The
 * linearisation's slots have the most speeds' size (B of robot i, stage k at IB(i, k), row-major
 * NX x NUR(i) from the slot's start; Gam alike), so no slot needs a table.
 * QP variables: du of robot i, stage j, speed c at VO(i) + j*NUR(i) + c (one Hessian block per
 * robot, packed: robot i's NBLKR(i)^2 at hess_offset(i)), then (soft mode) one slack per
 * collision row (absolute value, >= 0). Collision row (k - 1)*NCS + s is constraint s of stage
 * k = 1..N.
 *
 * This file is the real-time path: initialize, preparation, feedback, shift. The converged mode
 * (iterate, solve) is in twenty_crossing_nmpc_converged.inc.
 *
 * One sample's feedback (NMPC_FN(feedback)), as named steps:
 *   feedback_check   refuse what is not a prepared workspace and a state in its box
 *   save_plan        keep the plan it starts from
 *   rti_step         qp_step: qp_data (g, b for the state), keep_reachable, qp_solve (and
 *                    keep_no_worse, one QP more), the cap's iterate_is_safe, qp_keep_working_set;
 *                    then apply_linear (the plan moved along the QP's step) or fallback
 *   guard_plan       a plan that blew up: the saved one back (TWENTY_CROSSING_DIVERGED) */
#define SOLVE_DEFAULT_STEPS 200   /* Gauss-Newton steps solve() allows solve_to (at most
                                   * SOLVE_STEP_LIMIT, the most a caller may ask) */
#define REACH_SHARE 0.5      /* of what the controls can do, asked of a row they cannot meet */
#define PLAN_BOX_FACTOR 2.0  /* a plan may stray twice as far from its reference as a state given
                              * (the motion of a horizon from the box's edge stays inside) */
#define READY_MAGIC 0x4e4d5043   /* set by init: a zeroed or garbage workspace is refused */
#define TURN_ALIGNED 0.3     /* rad: the turn candidate drives on once its heading is this close */
#define TURN_RESTART (0.5 * TWENTY_CROSSING_PI)   /* rad: a plan starting or ending this far off its
                                       * reference heading is priced against a turn */

/* ---- the checks of what a call is given (shared by the calls that take the same thing) */

/* A team state x (MNX) against the team reference xr: TWENTY_CROSSING_NOT_FINITE, TWENTY_CROSSING_OUT_OF_RANGE (a
 * position further than factor * POSITION_BOX from its reference, a heading further than
 * factor * HEADING_BOX: the model's numbers mean nothing there) or TWENTY_CROSSING_OK. */
static int state_check(const double *x, const double *xr, double factor)
{
    int l;
    if (!twenty_crossing_all_finite(MNX, x)) return TWENTY_CROSSING_NOT_FINITE;
    for (l = 0; l < MNX; ++l) {
        const double box = factor * (l % NX == HEADING ? HEADING_BOX : POSITION_BOX);
        if (!(fabs(x[l] - xr[l]) <= box)) return TWENTY_CROSSING_OUT_OF_RANGE;
    }
    return TWENTY_CROSSING_OK;
}

/* A time: finite and |t| <= MAX_TIME (beyond it t + k dt loses the sample time's digits). */
static int time_check(double t)
{
    if (!twenty_crossing_all_finite(1, &t)) return TWENTY_CROSSING_NOT_FINITE;
    return fabs(t) <= MAX_TIME ? TWENTY_CROSSING_OK : TWENTY_CROSSING_OUT_OF_RANGE;
}

/* A team state x given for time t (initialize, solve_to, simulate): the time, then the state
 * against the team's reference at t. */
static int state_at_check(const double *x, double t)
{
    double xr[MNX], ur[NU];
    int i, status = time_check(t);
    if (status != TWENTY_CROSSING_OK) return status;
    for (i = 0; i < M; ++i) reference(i, t, xr + i * NX, ur);
    return state_check(x, xr, 1.0);
}

/* The workspace went through init (and, with `planned`, through initialize). */
static int usable(NMPC const *ws, int planned)
{
    if (!ws) return TWENTY_CROSSING_NULL_ARGUMENT;
    if (ws->ready != READY_MAGIC || (planned && ws->initialized != 1)) return TWENTY_CROSSING_NOT_INITIALIZED;
    return TWENTY_CROSSING_OK;
}

/* ---- start-up candidates: a plan for a robot that faces away from its path
 *
 * The real-time iteration improves the plan it is given: a robot whose plan drives backwards
 * along its path stays in that basin (with an estimator in the loop the first plan is made on
 * a heading that is still wrong). A plan is therefore made from candidates priced on the
 * problem's own cost (robot_cost): the reference speeds, and for a robot whose turn has a
 * price (nonholonomic, formulation "reach") a turn in place towards its reference heading
 * first. initialize takes each robot's cheaper one; restart_turns prices the turn against a
 * plan that ends facing away. */

/* 1 when robot i's turn has a price: the turn candidate is for it. */
static int has_turn_price(int i)
{
    return turn_factor[i][3] > 0.0;
}

/* Robot i's plan by candidate c from its state at stage 0 of x (its slots of u and x written):
 * 0: the reference speeds within the limits; 1: a turn in place (no forward speed, the turn rate
 * that brings the heading to the next stage's reference, within the limit) while the heading is
 * more than TURN_ALIGNED from it, then the reference speeds. */
static void candidate_plan(NMPC const *ws, int i, int c, double *u, double *x)
{
    double A[NX * NX], B[NX * NU];
    int k, l;
    for (k = 0; k < N; ++k) {
        const double *xk = x + k * MNX + i * NX;
        double *uk = u + k * MNU + UO(i);
        memcpy(uk, ws->uref + k * MNU + UO(i), sizeof(double) * NUR(i));
        if (c == 1) {
            const double e = xk[HEADING] - ws->xref[(k + 1) * MNX + i * NX + HEADING]
                             - heading_branch(ws, i, x[i * NX + HEADING]);
            if (fabs(e) > TURN_ALIGNED) {
                uk[FORWARD_SPEED] = 0.0;
                uk[TURN_SPEED(i)] = ws->xi[k * NXI + OBSERVER_TURN] - e / DT;
            }
        }
        for (l = 0; l < NUR(i); ++l) uk[l] = clip(uk[l], ws->u_lo[UO(i) + l], ws->u_hi[UO(i) + l]);
        dynamics(i, xk, uk, ws->xi + k * NXI, x + (k + 1) * MNX + i * NX, A, B);
    }
}

/* 1 when robot i's controls are the same in the plans u and v (a restart would change
 * nothing). */
static int same_robot_controls(int i, const double *u, const double *v)
{
    int k, l;
    for (k = 0; k < N; ++k) {
        for (l = 0; l < NUR(i); ++l)
            if (u[k * MNU + UO(i) + l] != v[k * MNU + UO(i) + l]) return 0;
    }
    return 1;
}

/* Robot i's slots of a plan copied from (u, x) into (ud, xd). */
static void copy_robot_plan(int i, const double *u, const double *x, double *ud, double *xd)
{
    int k;
    for (k = 0; k <= N; ++k) {
        memcpy(xd + k * MNX + i * NX, x + k * MNX + i * NX, sizeof(double) * NX);
        if (k < N) memcpy(ud + k * MNU + UO(i), u + k * MNU + UO(i), sizeof(double) * NUR(i));
    }
}

/* How far robot i's states in x violate its collision rows at stages 1..N (the sum of their
 * positive values), the other robots at their plan's states: the price ignores the rows, so a
 * candidate may not violate them more than the plan it replaces. */
static double row_violation(NMPC const *ws, int i, const double *x)
{
    double v = 0.0;
#if NCS > 0
    double team[MNX], Ja[NX], Jb[NX];
    int k, r;
    for (k = 1; k <= N; ++k) {
        memcpy(team, ws->xbar + k * MNX, sizeof(team));
        memcpy(team + i * NX, x + k * MNX + i * NX, sizeof(double) * NX);
        for (r = 0; r < NCS; ++r) {
            if (row_a[r] == i || row_b[r] == i) {
                const double h = constraint(r, ws->row_scale, team, Ja, Jb);
                if (h > 0.0) v += h;
            }
        }
    }
#else
    (void)ws; (void)i; (void)x;
#endif
    return v;
}

/* Robot i's turn candidate from its plan's first state (in the trial plan: TRIAL_X, TRIAL_U)
 * and its cost; HUGE_VAL for a robot without one, whose heading is already aligned, or whose
 * turn violates its collision rows more than its plan. */
static double turn_candidate(NMPC *ws, int i)
{
    const double e = twenty_crossing_wrap_angle(ws->xbar[i * NX + HEADING] - ws->xref[i * NX + HEADING]);
    if (!has_turn_price(i) || fabs(e) <= TURN_ALIGNED) return HUGE_VAL;
    memcpy(TRIAL_X(ws) + i * NX, ws->xbar + i * NX, sizeof(double) * NX);
    candidate_plan(ws, i, 1, TRIAL_U(ws), TRIAL_X(ws));
    if (row_violation(ws, i, TRIAL_X(ws)) > row_violation(ws, i, ws->xbar) * (1.0 + 1e-12) + 1e-12)
        return HUGE_VAL;
    return robot_cost(ws, i, TRIAL_X(ws), TRIAL_U(ws));
}

size_t NMPC_FN(sizeof)(void)
{
    return sizeof(NMPC);
}

void NMPC_FN(init)(NMPC *ws)
{
    int i;
    if (!ws) return;
    memset(ws, 0, sizeof(*ws));
    ws->ready = READY_MAGIC;
    for (i = 0; i < NB; ++i) ws->bsz[i] = block_size[i];
    for (i = 0; i < NCS; ++i) ws->row_scale[i] = 1.0;
    memcpy(ws->u_lo, u_min, sizeof(ws->u_lo));
    memcpy(ws->u_hi, u_max, sizeof(ws->u_hi));
    qp_init(ws);
    NMPC_FN(set_options)(ws, DEFAULT_ITERATIONS, DEFAULT_KKT_TOLERANCE, DEFAULT_QP_CAP);
    ws->kkt = QP_INF;
}

int NMPC_FN(set_options)(NMPC *ws, int iterations, double kkt_tolerance, int qp_cap)
{
    const int status = usable(ws, 0);
    if (status != TWENTY_CROSSING_OK) return status;
    if (iterations < 1 || iterations > MAX_ITERATIONS || !twenty_crossing_all_finite(1, &kkt_tolerance) ||
        !(kkt_tolerance > 0.0) || qp_cap < 0 || qp_cap > MAX_QP_CAP)
        return TWENTY_CROSSING_BAD_ARGUMENT;
    ws->iterations = iterations;
    ws->kkt_tolerance = kkt_tolerance;
    if (qp_cap > 0) ws->qp_cap = qp_cap;
    return TWENTY_CROSSING_OK;
}

/* Each distance finite and within [spec's, spec's + MAX_ROW_MARGIN]: a row kept closer than the
 * spec's lets robots collide, one far beyond it makes every row unreachable. */
static int distances_check(const double *d)
{
    int s;
    if (!twenty_crossing_all_finite(NCS, d)) return TWENTY_CROSSING_NOT_FINITE;
    for (s = 0; s < NCS; ++s) {
        if (!(d[s] >= row_distance[s] && d[s] <= row_distance[s] + MAX_ROW_MARGIN))
            return TWENTY_CROSSING_OUT_OF_RANGE;
    }
    return TWENTY_CROSSING_OK;
}

int NMPC_FN(set_row_distances)(NMPC *ws, const double *d)
{
    int s, status = usable(ws, 0);
    if (status == TWENTY_CROSSING_OK && !d && NCS > 0) status = TWENTY_CROSSING_NULL_ARGUMENT;
    if (status == TWENTY_CROSSING_OK && NCS > 0) status = distances_check(d);
    if (status != TWENTY_CROSSING_OK) return status;
    for (s = 0; s < NCS; ++s) ws->row_scale[s] = row_distance[s] * row_distance[s] / (d[s] * d[s]);
    ws->prepared = 0;
    return TWENTY_CROSSING_OK;
}

int NMPC_FN(set_still)(NMPC *ws, int robot, int still)
{
    int l, status = usable(ws, 0);
    if (status != TWENTY_CROSSING_OK) return status;
    if (robot < 0 || robot >= M) return TWENTY_CROSSING_BAD_ARGUMENT;
    for (l = 0; l < NUR(robot); ++l) {
        const int c = UO(robot) + l;
        ws->u_lo[c] = still ? 0.0 : u_min[c];
        ws->u_hi[c] = still ? 0.0 : u_max[c];
    }
    if (still && ws->initialized) {   /* the plan holds it still from now: the rows see it so */
        candidate_plan(ws, robot, 0, ws->ubar, ws->xbar);
        ws->nwork = 0;
        ws->stats_valid = 0;
    }
    ws->prepared = 0;
    return TWENTY_CROSSING_OK;
}

int NMPC_FN(still)(NMPC const *ws, int robot)
{
    int l;
    if (!ws || robot < 0 || robot >= M) return 0;
    for (l = 0; l < NUR(robot); ++l)
        if (ws->u_lo[UO(robot) + l] != 0.0 || ws->u_hi[UO(robot) + l] != 0.0) return 0;
    return 1;
}

int NMPC_FN(relaxations)(NMPC const *ws)
{
    return ws ? ws->relaxations : 0;
}

int NMPC_FN(capped)(NMPC const *ws)
{
    return ws ? ws->capped : 0;
}

int NMPC_FN(set_time)(NMPC *ws, double t)
{
    int status = usable(ws, 1);
    if (status == TWENTY_CROSSING_OK) status = time_check(t);
    if (status != TWENTY_CROSSING_OK) return status;
    ws->t = t;
    horizon_data(ws);
    ws->prepared = 0;
    return TWENTY_CROSSING_OK;
}

int NMPC_FN(initialize)(NMPC *ws, const double *x0, double t)
{
    int i, status = usable(ws, 0);
    if (status == TWENTY_CROSSING_OK && !x0) status = TWENTY_CROSSING_NULL_ARGUMENT;
    if (status == TWENTY_CROSSING_OK) status = state_at_check(x0, t);
    if (status != TWENTY_CROSSING_OK) return status;
    ws->initialized = 1;
    ws->t = t;
    horizon_data(ws);
    memcpy(ws->xbar, x0, sizeof(double) * MNX);
    for (i = 0; i < M; ++i) candidate_plan(ws, i, 0, ws->ubar, ws->xbar);
    for (i = 0; i < M; ++i) {   /* each robot the cheaper of its candidates */
        if (turn_candidate(ws, i) < robot_cost(ws, i, ws->xbar, ws->ubar))
            copy_robot_plan(i, TRIAL_U(ws), TRIAL_X(ws), ws->ubar, ws->xbar);
    }
    memset(ws->sbar, 0, sizeof(ws->sbar));
    ws->nwork = 0;
    ws->prepared = 0;
    ws->status = 0;
    ws->kkt = QP_INF;
    ws->cost = QP_INF;     /* no solution yet */
    ws->stats_valid = 1;
    return TWENTY_CROSSING_OK;
}

/* Linearise and condense at the plan, factor the QP, its warm working set: what a feedback
 * finds (prepared_status). */
static int prepare(NMPC *ws)
{
    int status = linearise_condense(ws);
    if (status == TWENTY_CROSSING_OK) status = qp_factor_warm(ws);
    ws->prepared = 1;
    ws->preparation_status = status;
    return status;
}

/* What a feedback finds prepared: TWENTY_CROSSING_OK (a QP for this plan), the failed preparation's status
 * (until the next one), or TWENTY_CROSSING_NOT_PREPARED (none since the plan or its data last changed). */
static int prepared_status(NMPC const *ws)
{
    return ws->prepared ? ws->preparation_status : TWENTY_CROSSING_NOT_PREPARED;
}

int NMPC_FN(preparation)(NMPC *ws)
{
    const double t0 = twenty_crossing_seconds();
    int status = usable(ws, 1);
    if (status != TWENTY_CROSSING_OK) return status;
    status = prepare(ws);
    ws->preparation_time = twenty_crossing_seconds() - t0;
    return status;
}

/* g and b of the QP for the state x0. A heading is an angle: the model and the costs take it
 * through cos, sin and wrapped errors, so x0's heading is read as the turn nearest the plan's
 * (an estimate whose heading drifted by whole turns is the same state, not one the plan must
 * unwind). */
static void qp_data(NMPC *ws, const double *x0)
{
    int i, l;
    for (l = 0; l < MNX; ++l) {
        const double d = x0[l] - ws->xbar[l];
        ws->dx0[l] = l % NX == HEADING ? twenty_crossing_wrap_angle(d) : d;
    }
    for (i = 0; i < M; ++i) {
        const double *dx = ws->dx0 + i * NX;
        for (l = 0; l < NBLKR(i); ++l) {
            const int v = VO(i) + l;
            const double *G = ws->Gx + (size_t)v * NX;
            double w = ws->g0[v];
            int q;
            for (q = 0; q < NX; ++q) w += G[q] * dx[q];
            ws->g[v] = w;
        }
    }
    for (l = NV; l < NQ; ++l) ws->g[l] = ws->g0[l];
    qp_rows_for_state(ws);
}

static double plan_cost(NMPC const *ws)
{
    double J = lsq_cost(ws, ws->xbar, ws->ubar);
    int l;
    for (l = 0; l < NS; ++l) J += SOFT_WEIGHT * ws->sbar[l] + SOFT_QUAD * ws->sbar[l] * ws->sbar[l];
    return J;
}

/* Cost of the plan and KKT residual of the last QP at its linearisation point, for the
 * y = (0, slacks) the QP started from (kept out of the feedback's latency). */
static void solution_stats(NMPC *ws)
{
    ws->kkt = qp_kkt_residual(ws);
    ws->cost = plan_cost(ws);
    ws->stats_valid = 1;
}

/* The plan after a failed QP: shifted previous controls, states simulated from x0. */
static void fallback(NMPC *ws, const double *x0)
{
    /* a state that is not finite leaves the (shifted) plan as it is */
    if (twenty_crossing_all_finite(MNX, x0)) simulate_plan(ws, x0, ws->ubar, ws->xbar);
    if (!ws->use_plan) ws->nwork = 0;  /* a capped QP's working set goes on next sample */
    ws->cost = plan_cost(ws);
    ws->kkt = QP_INF;
    ws->stats_valid = 1;
}

/* Rows that no control within its bounds can meet (the state jumped: robots closer than two
 * steps can separate) ask for REACH_SHARE of the most the controls can do instead: b no lower
 * than that share of the row's minimum over the bound box (from preparation). Less than all of
 * it, so that rows sharing a robot can still be met together; the later stages' rows, reachable,
 * stay as they are. 1 when a row was moved. */
static int keep_reachable(NMPC *ws)
{
    int r, moved = 0;
    for (r = 0; r < qp_live_rows(ws); ++r) {
        /* the floor is at most 1e-9 (the box holds 0: reach <= 0), rows above are left alone
         * (the structured QP's reach is computed for the others only) */
        const double reach = ws->b[r] < 1e-9 ? qp_row_reach(ws, r) : 0.0;
        const double floor = reach < 0.0 ? REACH_SHARE * reach : reach + 1e-9 * (1.0 + reach);
        if (ws->b[r] < floor) {
            ws->b[r] = floor;
            moved = 1;
        }
    }
    return moved;
}

/* Rows that cannot be met together are kept no worse than the plan (QP point 0): b >= 0. With
 * the plan inside its bounds, 0 is then feasible. 1 when a row was moved. */
static int keep_no_worse(NMPC *ws)
{
    int r, moved = 0;
    for (r = 0; r < qp_live_rows(ws); ++r) {
        if (ws->b[r] < 0.0) {
            ws->b[r] = 0.0;
            moved = 1;
        }
    }
    return moved;
}

/* At the cap: the QP's iterate, within the bounds (the plan's controls are clipped to them
 * anyway), if it is no worse than the shifted plan (QP point 0) in collision violation and in
 * cost; else the shifted plan. 1 for the iterate. */
static int iterate_is_safe(NMPC *ws)
{
    double cost, violation, cost0, violation0, *x = qp_solution(ws);
    int v;
    for (v = 0; v < NQ; ++v) x[v] = clip(x[v], ws->lb[v], ws->ub[v]);
    qp_model_at(ws, x, &cost, &violation);
    qp_model_at(ws, ws->y, &cost0, &violation0);
    return violation <= violation0 * (1.0 + 1e-12) + 1e-12 && cost <= cost0;
}

/* The QP at the prepared linearisation for the state x0 with at most `cap` active-set changes
 * over its solves (solution: qp_solution). TWENTY_CROSSING_CAPPED: the cap ended it, ws->use_plan tells
 * whether the safe answer is the iterate (0) or the shifted plan (1). */
static int qp_step(NMPC *ws, const double *x0, int cap)
{
    int status, relaxed;
    ws->use_plan = 0;
    status = prepared_status(ws);
    ws->prepared = 0;
    if (status != TWENTY_CROSSING_OK) {
        ws->qp_iterations = 0;
        return status;
    }
    if (!twenty_crossing_all_finite(MNX, x0)) {
        ws->qp_iterations = 0;
        return TWENTY_CROSSING_NOT_FINITE;
    }
    qp_data(ws, x0);
    relaxed = keep_reachable(ws);
    status = qp_solve(ws, cap);
    ws->qp_iterations = qp_iter(ws);
    if (status == TWENTY_CROSSING_QP_INFEASIBLE && NCS > 0 && !SOFT) {   /* one QP more, bounded alike */
        relaxed |= keep_no_worse(ws);
        status = cap > ws->qp_iterations ? qp_solve(ws, cap - ws->qp_iterations) : TWENTY_CROSSING_QP_MAX_ITER;
        ws->qp_iterations += cap > ws->qp_iterations ? qp_iter(ws) : 0;
    }
    ws->relaxations += relaxed;
    if (status == TWENTY_CROSSING_QP_MAX_ITER) {
        status = TWENTY_CROSSING_CAPPED;
        ws->use_plan = !iterate_is_safe(ws);
        ++ws->capped;
    }
    if (status == TWENTY_CROSSING_OK && !twenty_crossing_all_finite(NQ, qp_solution(ws))) status = TWENTY_CROSSING_NOT_FINITE;
    if (!TWENTY_CROSSING_SUCCEEDED(status)) return status;
    /* the working set reached is the next sample's warm start (a capped solve goes on there) */
    qp_keep_working_set(ws);
    return status;
}

/* RTI update: u += du, x += dx with dx from the linearised dynamics (x_0 = x0). */
static void apply_linear(NMPC *ws, const double *x0)
{
    int i, k, l;
    for (i = 0; i < M; ++i) {
        const int nu = NUR(i);
        double dx[NX], dn[NX];
        memcpy(dx, ws->dx0 + i * NX, sizeof(dx));
        for (l = 0; l < NX; ++l) {  /* x0, its heading the turn nearest the plan's (qp_data) */
            double *x = ws->xbar + i * NX + l;
            *x = dx[l] == x0[i * NX + l] - *x ? x0[i * NX + l] : *x + dx[l];
        }
        for (k = 0; k < N; ++k) {
            const double *A = ws->A + IA(i, k), *B = ws->B + IB(i, k), *du = qp_solution(ws) + VO(i) + k * nu;
            double *u = ws->ubar + k * MNU + UO(i);
            for (l = 0; l < NX; ++l) {
                int q;
                double w = ws->d[ID(i, k) + l];
                for (q = 0; q < NX; ++q) w += A[l * NX + q] * dx[q];
                for (q = 0; q < nu; ++q) w += B[l * nu + q] * du[q];
                dn[l] = w;
            }
            for (l = 0; l < nu; ++l) u[l] = clip(u[l] + du[l], ws->u_lo[UO(i) + l], ws->u_hi[UO(i) + l]);
            memcpy(dx, dn, sizeof(dx));
            for (l = 0; l < NX; ++l) ws->xbar[(k + 1) * MNX + i * NX + l] += dx[l];
        }
    }
    for (l = 0; l < NS; ++l) ws->sbar[l] = qp_solution(ws)[NV + l];
}

/* The RTI feedback: one bounded QP for the new state x0, the plan moved along its solution or
 * its safe capped iterate; the shifted plan simulated from x0 when the iterate is not safe, and
 * on a failure (with the status). */
static int rti_step(NMPC *ws, const double *x0)
{
    const int status = qp_step(ws, x0, ws->qp_cap);
    if (!TWENTY_CROSSING_SUCCEEDED(status) || ws->use_plan) {
        fallback(ws, x0);
        return status;
    }
    apply_linear(ws, x0);
    ws->stats_valid = 0;   /* cost and KKT residual are computed when asked (or at shift) */
    return status;
}

/* What feedback and iterate are given: an initialised, prepared workspace (a failed
 * preparation's status is returned until the next one) and a state within the box of the
 * plan's reference at stage 0. */
static int feedback_check(NMPC const *ws, const double *x0)
{
    int status = usable(ws, 1);
    if (status != TWENTY_CROSSING_OK) return status;
    if (!x0) return TWENTY_CROSSING_NULL_ARGUMENT;
    status = prepared_status(ws);
    if (status != TWENTY_CROSSING_OK) return status;
    return state_check(x0, ws->xref, 1.0);
}

/* The plan a call starts from, kept to restore it if the call's plan blows up. */
static void save_plan(NMPC *ws)
{
    memcpy(ws->ugood, ws->ubar, sizeof(ws->ugood));
    memcpy(ws->xgood, ws->xbar, sizeof(ws->xgood));
    memcpy(ws->sgood, ws->sbar, sizeof(ws->sgood));
}

/* 1 when the plan is finite, its states within PLAN_BOX_FACTOR times the state box of their
 * references and, when it is known, its cost finite. */
static int plan_sane(NMPC const *ws)
{
    int k;
    if (!twenty_crossing_all_finite(N * MNU, ws->ubar) || !twenty_crossing_all_finite(NS + 1, ws->sbar)) return 0;
    if (ws->stats_valid && !twenty_crossing_all_finite(1, &ws->cost)) return 0;
    for (k = 0; k <= N; ++k) {
        if (state_check(ws->xbar + k * MNX, ws->xref + k * MNX, PLAN_BOX_FACTOR) != TWENTY_CROSSING_OK) return 0;
    }
    return 1;
}

/* The status of a call that planned: TWENTY_CROSSING_DIVERGED with the plan it started from restored
 * (its controls within the limits, its working set dropped) when its own plan is not sane. */
static int guard_plan(NMPC *ws, int status)
{
    if (plan_sane(ws)) return status;
    memcpy(ws->ubar, ws->ugood, sizeof(ws->ugood));
    memcpy(ws->xbar, ws->xgood, sizeof(ws->xgood));
    memcpy(ws->sbar, ws->sgood, sizeof(ws->sgood));
    ws->nwork = 0;
    ws->prepared = 0;
    ws->cost = plan_cost(ws);
    ws->kkt = QP_INF;
    ws->stats_valid = 1;
    return TWENTY_CROSSING_DIVERGED;
}

int NMPC_FN(feedback)(NMPC *ws, const double *x0)
{
    const double t0 = twenty_crossing_seconds();
    const int status = feedback_check(ws, x0);
    if (status != TWENTY_CROSSING_OK) return status;
    save_plan(ws);
    ws->status = guard_plan(ws, rti_step(ws, x0));
    ws->gn_iterations = 1;
    ws->feedback_time = twenty_crossing_seconds() - t0;
    return ws->status;
}

/* A working-set code moved one stage earlier, or -1 when it leaves the horizon (a bound of
 * robot i's stage 0: the first NUR(i) of its variables). */
static int shifted_code(int code)
{
    if (code < 2 * NQ) {
        const int v = code % NQ, base = code - v;
        if (v < NV) {
            const int i = robot_of(v);
            return v - VO(i) < NUR(i) ? -1 : base + v - NUR(i);
        }
        return (v - NV) < NCS ? -1 : base + v - NCS;
    }
    return (code - 2 * NQ) < NCS ? -1 : code - NCS;
}

int NMPC_FN(shift)(NMPC *ws)
{
    int k, l, n = 0;
    double A[NX * NX], B[NX * NU], ur[NU], xr[NX], xi[NXI];
    int i;
    const int status = usable(ws, 1);
    if (status != TWENTY_CROSSING_OK) return status;
    if (!ws->stats_valid) solution_stats(ws);
    memmove(ws->xbar, ws->xbar + MNX, sizeof(double) * N * MNX);
    memmove(ws->ubar, ws->ubar + MNU, sizeof(double) * (N - 1) * MNU);
    memmove(ws->xref, ws->xref + MNX, sizeof(double) * N * MNX);
    memmove(ws->hweight, ws->hweight + M, sizeof(double) * N * M);
    memmove(ws->uref, ws->uref + MNU, sizeof(double) * (N - 1) * MNU);
    memmove(ws->xi, ws->xi + NXI, sizeof(double) * (N - 1) * NXI);
    ws->t += DT;
    observer_speeds(ws->t + (N - 1) * DT, xi);
    memcpy(ws->xi + (N - 1) * NXI, xi, sizeof(xi));
    for (i = 0; i < M; ++i) {
        double *u = ws->ubar + (N - 1) * MNU + UO(i);
        reference(i, ws->t + (N - 1) * DT, xr, ur);
        memcpy(ws->uref + (N - 1) * MNU + UO(i), ur, sizeof(double) * NUR(i));
        for (l = 0; l < NUR(i); ++l) u[l] = clip(ur[l], ws->u_lo[UO(i) + l], ws->u_hi[UO(i) + l]);
        dynamics(i, ws->xbar + (N - 1) * MNX + i * NX, u, xi, ws->xbar + N * MNX + i * NX, A, B);
        reference(i, ws->t + N * DT, ws->xref + N * MNX + i * NX, ur);
        ws->hweight[N * M + i] = heading_weight(i, ws->t + N * DT);
    }
    unwrap_reference(ws, N);
#if SOFT
    memmove(ws->sbar, ws->sbar + NCS, sizeof(double) * (size_t)(NS - NCS));
    for (l = NS - NCS; l < NS; ++l) ws->sbar[l] = 0.0;
#endif
    for (k = 0; k < ws->nwork; ++k) {
        const int c = shifted_code(ws->work[k]);
        if (c >= 0) ws->work[n++] = c;
    }
    ws->nwork = n;
    ws->prepared = 0;
    return TWENTY_CROSSING_OK;
}

int NMPC_FN(restart_turns)(NMPC *ws, int *restarted)
{
    int i, n = 0;
    const int status = usable(ws, 1);
    if (status != TWENTY_CROSSING_OK) return status;
    if (!restarted) return TWENTY_CROSSING_NULL_ARGUMENT;
    for (i = 0; i < M; ++i) {   /* facing away now or at the horizon's end */
        const int h = i * NX + HEADING;
        const double e0 = fabs(twenty_crossing_wrap_angle(ws->xbar[h] - ws->xref[h]));
        const double eN = fabs(ws->xbar[N * MNX + h] - ws->xref[N * MNX + h]
                               - heading_branch(ws, i, ws->xbar[h]));
        double cost;
        if (!has_turn_price(i) || (e0 <= TURN_RESTART && eN <= TURN_RESTART)) continue;
        /* a plan that starts facing away and defers its turn to the horizon's tail defers it
         * again next sample: it is charged the turn at its present heading error */
        cost = robot_cost(ws, i, ws->xbar, ws->ubar);
        if (e0 > TURN_RESTART && e0 > eN) cost += turn_price(ws, i) * (e0 * e0 * e0 - eN * eN * eN);
        if (turn_candidate(ws, i) < cost && !same_robot_controls(i, TRIAL_U(ws), ws->ubar)) {
            copy_robot_plan(i, TRIAL_U(ws), TRIAL_X(ws), ws->ubar, ws->xbar);
            ++n;
        }
    }
    if (n > 0) {   /* the working set belonged to the plans replaced */
        ws->nwork = 0;
        ws->prepared = 0;
        ws->stats_valid = 0;
    }
    *restarted = n;
    return TWENTY_CROSSING_OK;
}

void NMPC_FN(get)(NMPC const *ws, double *u, double *x, double *u0)
{
    if (!ws) return;
    if (u) memcpy(u, ws->ubar, sizeof(double) * N * MNU);
    if (x) memcpy(x, ws->xbar, sizeof(ws->xbar));
    if (u0) memcpy(u0, ws->ubar, sizeof(double) * MNU);
}

int NMPC_FN(plan_state)(NMPC const *ws, int k, double *x)
{
    if (!ws || !x) return TWENTY_CROSSING_NULL_ARGUMENT;
    if (k < 0 || k > N) return TWENTY_CROSSING_BAD_ARGUMENT;
    memcpy(x, ws->xbar + k * MNX, sizeof(double) * MNX);
    return TWENTY_CROSSING_OK;
}

void NMPC_FN(get_reference)(NMPC const *ws, double *xr, double *ur)
{
    int i, k;
    if (!ws) return;
    for (k = 0; k <= N; ++k) {
        for (i = 0; i < M; ++i) {
            double x[NX], u[NU];
            reference(i, ws->t + k * DT, x, u);
            if (xr) memcpy(xr + k * MNX + i * NX, x, sizeof(x));
            if (ur && k < N) memcpy(ur + k * MNU + UO(i), u, sizeof(double) * NUR(i));
        }
    }
}

void NMPC_FN(reference_at)(NMPC const *ws, double t, double *xr, double *ur)
{
    int i;
    (void)ws;
    for (i = 0; i < M; ++i) {
        double x[NX], u[NU];
        reference(i, t, x, u);
        if (xr) memcpy(xr + i * NX, x, sizeof(x));
        if (ur) memcpy(ur + UO(i), u, sizeof(double) * NUR(i));
    }
}

void NMPC_FN(observer_speeds_at)(NMPC const *ws, double t, double *xi)
{
    (void)ws;   /* the spec's expressions need no workspace */
    if (xi) observer_speeds(t, xi);
}

int NMPC_FN(simulate)(NMPC const *ws, const double *x, const double *u, double t, double *xn)
{
    double A[NX * NX], B[NX * NU], xi[NXI], next[MNX];
    int i, status;
    (void)ws;   /* the model needs no workspace */
    if (!x || !u || !xn) return TWENTY_CROSSING_NULL_ARGUMENT;
    status = state_at_check(x, t);
    if (status == TWENTY_CROSSING_OK && !twenty_crossing_all_finite(MNU, u)) status = TWENTY_CROSSING_NOT_FINITE;
    if (status != TWENTY_CROSSING_OK) return status;
    observer_speeds(t, xi);
    for (i = 0; i < M; ++i) dynamics(i, x + i * NX, u + UO(i), xi, next + i * NX, A, B);
    if (!twenty_crossing_all_finite(MNX, next)) return TWENTY_CROSSING_NOT_FINITE;   /* xn untouched */
    memcpy(xn, next, sizeof(next));
    return TWENTY_CROSSING_OK;
}

/* Getters: a NULL workspace gives NaN (times, cost), 0 (counts) or TWENTY_CROSSING_NULL_ARGUMENT (status). */
double NMPC_FN(time)(NMPC const *ws) { return ws ? ws->t : NAN; }
double NMPC_FN(cost)(NMPC *ws)
{
    if (!ws) return NAN;
    if (!ws->stats_valid) solution_stats(ws);
    return ws->cost;
}

double NMPC_FN(kkt)(NMPC *ws)
{
    if (!ws) return NAN;
    if (!ws->stats_valid) solution_stats(ws);
    return ws->kkt;
}
int NMPC_FN(status)(NMPC const *ws) { return ws ? ws->status : TWENTY_CROSSING_NULL_ARGUMENT; }
int NMPC_FN(qp_iterations)(NMPC const *ws) { return ws ? ws->qp_iterations : 0; }
int NMPC_FN(gn_iterations)(NMPC const *ws) { return ws ? ws->gn_iterations : 0; }
int NMPC_FN(live_rows)(NMPC const *ws)
{
    return ws ? qp_live_rows(ws) : 0;
}
double NMPC_FN(preparation_time)(NMPC const *ws) { return ws ? ws->preparation_time : NAN; }
double NMPC_FN(feedback_time)(NMPC const *ws) { return ws ? ws->feedback_time : NAN; }

int NMPC_FN(active_set)(NMPC const *ws, int *codes)
{
    if (!ws) return 0;
    if (codes) memcpy(codes, ws->work, sizeof(int) * (size_t)ws->nwork);
    return ws->nwork;
}
