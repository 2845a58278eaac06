/* The team's centralised NMPC (paper eq. 7-12) in the real-time iteration: Gauss-Newton,
 * multiple shooting, condensing per robot (four_turning_condense.inc), a block-diagonal dual active-set QP
 * warm-started from the shifted previous solution. Instantiated by the generated source:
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
 *                   header documents them); MAX_ITERATIONS MAX_SOLVE_ITER MAX_QP_CAP   settings
 *   STRUCTURED      1: the structured QP (four_turning_qps.inc, its QS_* parameters defined), rows pruned
 *                   at preparation (NR NW PRUNE_ALLOWANCE NPOS position_state); 0: four_turning_qp
 *
 * Every entry point checks what it is given (NULL, call order, finite, box) before it changes
 * anything: a refused call leaves the workspace byte for byte as it was. A call that ends with
 * a plan outside twice the state box (or not finite) restores the plan it started from
 * (FOUR_TURNING_DIVERGED), so no call leaves a poisoned plan behind.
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
 * (iterate, solve) is in four_turning_nmpc_converged.inc, included after four_turning_condense.inc. */
#include <math.h>
#include <string.h>

#include "four_turning_linalg.h"
#include "four_turning_timer.h"

#define QP_INF FOUR_TURNING_QP_INF
#define SOLVE_MAX_ITER 200   /* Gauss-Newton steps of solve() */
#define REACH_SHARE 0.5      /* of what the controls can do, asked of a row they cannot meet */
#define PLAN_BOX_FACTOR 2.0  /* a plan may stray twice as far from its reference as a state given
                              * (the motion of a horizon from the box's edge stays inside) */
#define READY_MAGIC 0x4e4d5043   /* set by init: a zeroed or garbage workspace is refused */
#define TURN_ALIGNED 0.3     /* rad: the turn candidate drives on once its heading is this close */
#define TURN_RESTART (0.5 * FOUR_TURNING_PI)   /* rad: a plan starting or ending this far off its
                                       * reference heading is priced against a turn */

/* index helpers: robot i, stage k */
#define IA(i, k) ((size_t)((i) * N + (k)) * NX * NX)
#define IB(i, k) ((size_t)((i) * N + (k)) * NX * NU)
#define ID(i, k) ((size_t)((i) * N + (k)) * NX)
#define IG(i, k, j) ((size_t)((i) * N * (N + 1) / 2 + ((k) - 1) * (k) / 2 + (j)) * NX * NU)
/* the workspace's scratch (phases that never overlap): a trial plan, a feedback's Phi_k dx_0 */
#define TRIAL_X(ws) ((ws)->scratch.trial.x)
#define TRIAL_U(ws) ((ws)->scratch.trial.u)
#define PDX(ws) ((ws)->scratch.pdx)

#if STRUCTURED
#include "four_turning_qps.inc"
/* The structured QP's view of the linearised robots: A, B, state and speed weights. */
static qs_model qp_model(NMPC const *ws)
{
    qs_model md;
    md.A = ws->A;
    md.B = ws->B;
    md.W = ws->Wd;
    md.R = Rw;
    return md;
}
#define QP_X(ws) ((ws)->qs.x)
#define NLIVE(ws) ((ws)->qs.nrow)
#else
#define QP_X(ws) ((ws)->qp.x)
#define NLIVE(ws) NC
#endif

static int linearise_condense(NMPC *ws);

static double clip(double v, double lo, double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* The robot of QP variable v < NV: the last whose first variable is not beyond v. */
static int robot_of(int v)
{
    int i = M - 1;
    while (i > 0 && VO(i) > v) --i;
    return i;
}

#if !STRUCTURED
/* Offset of robot i's Hessian block in H (blocks packed, robot i's NBLKR(i) x NBLKR(i));
 * hess_offset(M): the slacks' diagonal. */
static size_t hess_offset(int i)
{
    size_t o = 0;
    int j;
    for (j = 0; j < i; ++j) o += (size_t)NBLKR(j) * NBLKR(j);
    return o;
}
#endif

/* Constraint s of a stage at the team state x: value h and gradients Ja, Jb (robots a, b).
 * The emitted functions use the spec's distances d0; a row kept at distance d instead is
 * 1 - |p|^2 / d^2 = 1 - (1 - h0) * scale with scale = d0^2 / d^2 (set_row_distances). */
static double constraint(int s, const double *scale, const double *x, double *Ja, double *Jb)
{
    double h = 0.0;
#if NCS > 0
    int l;
    if (row_kind[s] == 0) {
        pair_function(x + row_a[s] * NX, x + row_b[s] * NX, &h, Ja, Jb);
    } else {
        observer_function(x + row_a[s] * NX, &h, Ja);
        for (l = 0; l < NX; ++l) Jb[l] = 0.0;
    }
    for (l = 0; l < NX; ++l) {
        Ja[l] *= scale[s];
        Jb[l] *= scale[s];
    }
    h = 1.0 - (1.0 - h) * scale[s];
#else
    (void)s; (void)scale; (void)x; (void)Ja; (void)Jb;
#endif
    return h;
}

/* The reference headings of the horizon are continuous (xref: no jump of 2 pi between stages,
 * unwrap_reference); a plan's heading errors are measured on the branch of its stage-0 heading:
 * the whole turns between the plan's first heading phi0 of robot i and its reference there.
 * So a plan that turns the long way round is charged for it (a wrapped error would price it as
 * the short one, and the real-time iteration would switch between the two every sample). */
static double heading_branch(NMPC const *ws, int i, double phi0)
{
    const double d = phi0 - ws->xref[i * NX + HEADING];
    return d - four_turning_wrap_angle(d);
}

/* Robot i's state residual at stage k, x - xr, its heading on the branch of phi0. */
static void stage_error(NMPC const *ws, int i, int k, const double *x, double phi0, double *e)
{
    const double *xr = ws->xref + k * MNX + i * NX;
    int l;
    for (l = 0; l < NX; ++l) e[l] = x[l] - xr[l];
    e[HEADING] -= heading_branch(ws, i, phi0);
}

/* Stage k's reference headings moved by whole turns to within pi of stage k - 1's. */
static void unwrap_reference(NMPC *ws, int k)
{
    int i;
    for (i = 0; i < M; ++i) {
        double *h = ws->xref + k * MNX + i * NX + HEADING;
        const double before = h[-MNX];
        *h = before + four_turning_wrap_angle(*h - before);
    }
}

/* ---- the checks of what a call is given (shared by the calls that take the same thing) */

/* A team state x (MNX) against the team reference xr: FOUR_TURNING_NOT_FINITE, FOUR_TURNING_OUT_OF_RANGE (a
 * position further than factor * POSITION_BOX from its reference, a heading further than
 * factor * HEADING_BOX: the model's numbers mean nothing there) or FOUR_TURNING_OK. */
static int state_check(const double *x, const double *xr, double factor)
{
    int l;
    if (!four_turning_all_finite(MNX, x)) return FOUR_TURNING_NOT_FINITE;
    for (l = 0; l < MNX; ++l) {
        const double box = factor * (l % NX == HEADING ? HEADING_BOX : POSITION_BOX);
        if (!(fabs(x[l] - xr[l]) <= box)) return FOUR_TURNING_OUT_OF_RANGE;
    }
    return FOUR_TURNING_OK;
}

/* A time: finite and |t| <= MAX_TIME (beyond it t + k dt loses the sample time's digits). */
static int time_check(double t)
{
    if (!four_turning_all_finite(1, &t)) return FOUR_TURNING_NOT_FINITE;
    return fabs(t) <= MAX_TIME ? FOUR_TURNING_OK : FOUR_TURNING_OUT_OF_RANGE;
}

/* A team state x given for time t (initialize, solve_to, simulate): the time, then the state
 * against the team's reference at t. */
static int state_at_check(const double *x, double t)
{
    double xr[MNX], ur[NU];
    int i, status = time_check(t);
    if (status != FOUR_TURNING_OK) return status;
    for (i = 0; i < M; ++i) reference(i, t, xr + i * NX, ur);
    return state_check(x, xr, 1.0);
}

/* The workspace went through init (and, with `planned`, through initialize). */
static int usable(NMPC const *ws, int planned)
{
    if (!ws) return FOUR_TURNING_NULL_ARGUMENT;
    if (ws->ready != READY_MAGIC || (planned && ws->initialized != 1)) return FOUR_TURNING_NOT_INITIALIZED;
    return FOUR_TURNING_OK;
}

/* The turn's price c at the last stage (formulation "reach", else 0), from the reference's
 * forward speed v there: c = D v^2 / (U - v) + (A + B v) / pi^2, times the share of the
 * heading's weight the reference keeps there; the terminal cost gains c |e|^3 for a heading
 * error e (see problems/nmpc.py for the model). */
static double turn_price(NMPC const *ws, int i)
{
    const double *f = turn_factor[i];   /* A, B, D, U */
    const double v = ws->uref[(N - 1) * MNU + UO(i) + FORWARD_SPEED];
    const double catch_up = f[3] - v > MIN_CATCH_UP * f[3] ? f[3] - v : MIN_CATCH_UP * f[3];
    if (!(f[3] > 0.0)) return 0.0;
    return ws->hweight[N * M + i] * (f[2] * v * v / catch_up + (f[0] + f[1] * v) / (FOUR_TURNING_PI * FOUR_TURNING_PI));
}

/* Robot i's state weights at stage k: Q (P at N), the heading's share of it as its reference
 * keeps (heading_weight). */
static void stage_weights(NMPC const *ws, int i, int k, double *W)
{
    memcpy(W, (k == N ? Pw : Qw) + i * NX, sizeof(double) * NX);
    W[HEADING] *= ws->hweight[k * M + i];
}

/* Robot i's weights W and residual e at stage k as the Gauss-Newton model sees them: Q (P at N)
 * and x - xr (stage_error, on the plan's branch); at N the turn's price joins the heading's
 * term, its Gauss-Newton form: weight P + 2.25 c |e| and residual (P e + 1.5 c e |e|) / weight. */
static void stage_residual(NMPC const *ws, int i, int k, const double *x, double *W, double *e)
{
    stage_error(ws, i, k, x, ws->xbar[i * NX + HEADING], e);
    stage_weights(ws, i, k, W);
    if (k == N) {
        const double c = turn_price(ws, i), a = fabs(e[HEADING]);
        if (c > 0.0) {
            const double w = W[HEADING] + 2.25 * c * a;
            e[HEADING] = (W[HEADING] * e[HEADING] + 1.5 * c * e[HEADING] * a) / w;
            W[HEADING] = w;
        }
    }
}

/* Robot i's part of the nonlinear cost of a plan (x: (N+1) x MNX, u: N x MNU). */
static double robot_cost(NMPC const *ws, int i, const double *x, const double *u)
{
    double J = 0.0;
    int k, l;
    for (k = 0; k <= N; ++k) {
        if (k < N) {
            for (l = 0; l < NUR(i); ++l) {
                const int c = k * MNU + UO(i) + l;
                const double e = u[c] - ws->uref[c];
                J += Rw[UO(i) + l] * e * e;
            }
        }
        if (k > 0) {
            double e[NX], W[NX];
            stage_weights(ws, i, k, W);
            stage_error(ws, i, k, x + k * MNX + i * NX, x[i * NX + HEADING], e);
            for (l = 0; l < NX; ++l) J += W[l] * e[l] * e[l];
            if (k == N) J += turn_price(ws, i) * fabs(e[HEADING]) * e[HEADING] * e[HEADING];
        }
    }
    return J;
}

/* Nonlinear cost of a plan without its slacks. */
static double lsq_cost(NMPC const *ws, const double *x, const double *u)
{
    double J = 0.0;
    int i;
    for (i = 0; i < M; ++i) J += robot_cost(ws, i, x, u);
    return J;
}

/* References and observer speeds of the horizon at the plan's time. */
static void horizon_data(NMPC *ws)
{
    int i, k;
    for (k = 0; k <= N; ++k) {
        const double tk = ws->t + k * DT;
        double ur[NU];
        for (i = 0; i < M; ++i) {
            reference(i, tk, ws->xref + k * MNX + i * NX, ur);
            ws->hweight[k * M + i] = heading_weight(i, tk);
            if (k < N) memcpy(ws->uref + k * MNU + UO(i), ur, sizeof(double) * NUR(i));
        }
        if (k < N) observer_speeds(tk, ws->xi + k * NXI);
        if (k > 0) unwrap_reference(ws, k);
    }
}

/* Forward simulation of the controls u from x0 into x. */
static void simulate_plan(NMPC const *ws, const double *x0, const double *u, double *x)
{
    int i, k;
    double A[NX * NX], B[NX * NU];
    memcpy(x, x0, sizeof(double) * MNX);
    for (k = 0; k < N; ++k) {
        for (i = 0; i < M; ++i) {
            dynamics(i, x + k * MNX + i * NX, u + k * MNU + UO(i), ws->xi + k * NXI,
                     x + (k + 1) * MNX + i * NX, A, B);
        }
    }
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
    const double e = four_turning_wrap_angle(ws->xbar[i * NX + HEADING] - ws->xref[i * NX + HEADING]);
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
#if STRUCTURED
    qs_init(&ws->qs);
    for (i = 0; i < NCS * N; ++i) ws->row_live[i] = -1;
#else
    four_turning_qp_init(&ws->qp, NQ, NC, NB, ws->bsz, ws->qp_dwork, ws->qp_iwork);
#endif
    NMPC_FN(set_options)(ws, DEFAULT_ITERATIONS, DEFAULT_KKT_TOLERANCE, DEFAULT_QP_CAP);
#if SOFT && !STRUCTURED
    for (i = 0; i < NC; ++i) {
        ws->Acon[(size_t)i * NQ + NV + i] = -1.0;
        ws->H[hess_offset(M) + i] = SOFT_QUAD;
    }
#endif
    ws->kkt = QP_INF;
}

int NMPC_FN(set_options)(NMPC *ws, int iterations, double kkt_tolerance, int qp_cap)
{
    const int status = usable(ws, 0);
    if (status != FOUR_TURNING_OK) return status;
    if (iterations < 1 || iterations > MAX_ITERATIONS || !four_turning_all_finite(1, &kkt_tolerance) ||
        !(kkt_tolerance > 0.0) || qp_cap < 0 || qp_cap > MAX_QP_CAP)
        return FOUR_TURNING_BAD_ARGUMENT;
    ws->iterations = iterations;
    ws->kkt_tolerance = kkt_tolerance;
    if (qp_cap > 0) ws->qp_cap = qp_cap;
    return FOUR_TURNING_OK;
}

/* Each distance finite and within [spec's, spec's + MAX_ROW_MARGIN]: a row kept closer than the
 * spec's lets robots collide, one far beyond it makes every row unreachable. */
static int distances_check(const double *d)
{
    int s;
    if (!four_turning_all_finite(NCS, d)) return FOUR_TURNING_NOT_FINITE;
    for (s = 0; s < NCS; ++s) {
        if (!(d[s] >= row_distance[s] && d[s] <= row_distance[s] + MAX_ROW_MARGIN))
            return FOUR_TURNING_OUT_OF_RANGE;
    }
    return FOUR_TURNING_OK;
}

int NMPC_FN(set_row_distances)(NMPC *ws, const double *d)
{
    int s, status = usable(ws, 0);
    if (status == FOUR_TURNING_OK && !d && NCS > 0) status = FOUR_TURNING_NULL_ARGUMENT;
    if (status == FOUR_TURNING_OK && NCS > 0) status = distances_check(d);
    if (status != FOUR_TURNING_OK) return status;
    for (s = 0; s < NCS; ++s) ws->row_scale[s] = row_distance[s] * row_distance[s] / (d[s] * d[s]);
    ws->prepared = 0;
    return FOUR_TURNING_OK;
}

int NMPC_FN(set_still)(NMPC *ws, int robot, int still)
{
    int l, status = usable(ws, 0);
    if (status != FOUR_TURNING_OK) return status;
    if (robot < 0 || robot >= M) return FOUR_TURNING_BAD_ARGUMENT;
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
    return FOUR_TURNING_OK;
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
    if (status == FOUR_TURNING_OK) status = time_check(t);
    if (status != FOUR_TURNING_OK) return status;
    ws->t = t;
    horizon_data(ws);
    ws->prepared = 0;
    return FOUR_TURNING_OK;
}

int NMPC_FN(initialize)(NMPC *ws, const double *x0, double t)
{
    int i, status = usable(ws, 0);
    if (status == FOUR_TURNING_OK && !x0) status = FOUR_TURNING_NULL_ARGUMENT;
    if (status == FOUR_TURNING_OK) status = state_at_check(x0, t);
    if (status != FOUR_TURNING_OK) return status;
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
    return FOUR_TURNING_OK;
}

#if STRUCTURED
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
        const qs_model md = qp_model(ws);
        return qs_warm(&ws->qs, &md, n, ws->wlive);
    }
}

static int prepare(NMPC *ws)
{
    const qs_model md = qp_model(ws);
    int status = linearise_condense(ws);
    if (status == FOUR_TURNING_OK) status = qs_factor(&ws->qs, &md);
    if (status == FOUR_TURNING_OK) status = warm_structured(ws);
    ws->prepared = status + 1;
    return status;
}
#else
static int prepare(NMPC *ws)
{
    int status = linearise_condense(ws);
    if (status == FOUR_TURNING_OK) status = four_turning_qp_factor(&ws->qp, ws->H);
    /* the warm working set (also when empty: the QP then scans the rows here, not in the
     * feedback) */
    if (status == FOUR_TURNING_OK) {
        status = four_turning_qp_warm(&ws->qp, ws->Acon, ws->nwork, ws->work);
        if (status != FOUR_TURNING_OK) {
            ws->nwork = 0;
            status = four_turning_qp_factor(&ws->qp, ws->H);
            if (status == FOUR_TURNING_OK) status = four_turning_qp_warm(&ws->qp, ws->Acon, 0, ws->work);
        }
    }
    ws->prepared = status + 1;
    return status;
}
#endif

int NMPC_FN(preparation)(NMPC *ws)
{
    const double t0 = four_turning_seconds();
    int status = usable(ws, 1);
    if (status != FOUR_TURNING_OK) return status;
    status = prepare(ws);
    ws->preparation_time = four_turning_seconds() - t0;
    return status;
}

#if STRUCTURED
static void late_rows(NMPC *ws);

/* The live rows' b for dx0 (set in ws->dx0): Phi_k dx0 per robot and stage, how far it moves
 * each robot's positions (rows pruned for a smaller move are looked at again), then
 * b = b0 - ja' Phi_a,k dx0_a - jb' Phi_b,k dx0_b. */
static void shifted_rows(NMPC *ws)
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
#endif

/* g and b of the QP for the state x0. A heading is an angle: the model and the costs take it
 * through cos, sin and wrapped errors, so x0's heading is read as the turn nearest the plan's
 * (an estimate whose heading drifted by whole turns is the same state, not one the plan must
 * unwind). */
static void qp_data(NMPC *ws, const double *x0)
{
    int i, l, r;
    for (l = 0; l < MNX; ++l) {
        const double d = x0[l] - ws->xbar[l];
        ws->dx0[l] = l % NX == HEADING ? four_turning_wrap_angle(d) : d;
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
#if STRUCTURED
    shifted_rows(ws);
    (void)r;
#elif NCS > 0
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
    (void)r;
#endif
}

/* KKT residual of the current linearisation at the QP point y with the stored multipliers:
 * stationarity, primal infeasibility (rows, bounds, defects) and complementarity (inf-norms). */
#if STRUCTURED
/* The multipliers are the last QP's working set's (lcode, lmul: codes as work's); the hard
 * rows' QP point is y = 0, where a row's value is 0. */
static double kkt_residual(NMPC const *ws)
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
            const qs_model md = qp_model(ws);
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
#else
static double kkt_residual(NMPC const *ws)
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
#endif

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
    ws->kkt = kkt_residual(ws);
    ws->cost = plan_cost(ws);
    ws->stats_valid = 1;
}

/* The plan after a failed QP: shifted previous controls, states simulated from x0. */
static void fallback(NMPC *ws, const double *x0)
{
    /* a state that is not finite leaves the (shifted) plan as it is */
    if (four_turning_all_finite(MNX, x0)) simulate_plan(ws, x0, ws->ubar, ws->xbar);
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
#if STRUCTURED
static double row_box_min(NMPC *ws, int r);
#define ROW_REACH(ws, r) row_box_min(ws, r)
#else
#define ROW_REACH(ws, r) ((ws)->reach[r])
#endif
static int keep_reachable(NMPC *ws)
{
    int r, moved = 0;
    for (r = 0; r < NLIVE(ws); ++r) {
        /* the floor is at most 1e-9 (the box holds 0: reach <= 0), rows above are left alone
         * (the structured QP's reach is computed for the others only) */
        const double reach = ws->b[r] < 1e-9 ? ROW_REACH(ws, r) : 0.0;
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
    for (r = 0; r < NLIVE(ws); ++r) {
        if (ws->b[r] < 0.0) {
            ws->b[r] = 0.0;
            moved = 1;
        }
    }
    return moved;
}

#if STRUCTURED
/* The QP model's cost and summed collision-row violation at the point y (NV), from the states
 * y drives (the QP's row values are reused). */
static void model_at(NMPC *ws, const double *y, double *cost, double *violation)
{
    const qs_model md = qp_model(ws);
    double q = qs_half_quad(&ws->qs, &md, y), v = 0.0;
    int a, r;
    for (a = 0; a < NV; ++a) q += ws->g[a] * y[a];
    qs_rows_times(&ws->qs, &md, y, NULL, 0.0);
    for (r = 0; r < ws->qs.nrow; ++r)
        if (ws->qs.ax[r] > ws->b[r]) v += ws->qs.ax[r] - ws->b[r];
    *cost = q;
    *violation = v;
}
#else
/* The QP model's cost and summed collision-row violation at the point y (NQ). */
static void model_at(NMPC const *ws, const double *y, double *cost, double *violation)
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
#endif

/* At the cap: the QP's iterate, within the bounds (the plan's controls are clipped to them
 * anyway), if it is no worse than the shifted plan (QP point 0) in collision violation and in
 * cost; else the shifted plan. 1 for the iterate. */
static int iterate_is_safe(NMPC *ws)
{
    double cost, violation, cost0, violation0;
    int v;
    for (v = 0; v < NQ; ++v) QP_X(ws)[v] = clip(QP_X(ws)[v], ws->lb[v], ws->ub[v]);
    model_at(ws, QP_X(ws), &cost, &violation);
    model_at(ws, ws->y, &cost0, &violation0);
    return violation <= violation0 * (1.0 + 1e-12) + 1e-12 && cost <= cost0;
}

#if STRUCTURED
/* One QP with at most `cap` active-set changes. */
static int qp_solve(NMPC *ws, int cap)
{
    const qs_model md = qp_model(ws);
    ws->qs.max_iter = cap;
    return qs_solve(&ws->qs, &md, ws->g, ws->b, ws->lb, ws->ub);
}

static int qp_iter(NMPC const *ws)
{
    return ws->qs.iter;
}

/* Multipliers and working set in the rows' numbering (2 NQ + (k - 1)*NCS + s). */
static void keep_working_set(NMPC *ws)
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
#else
static int qp_solve(NMPC *ws, int cap)
{
    ws->qp.max_iter = cap;
    return four_turning_qp_solve(&ws->qp, ws->g, ws->Acon, ws->b, ws->lb, ws->ub);
}

static int qp_iter(NMPC const *ws)
{
    return ws->qp.iter;
}

static void keep_working_set(NMPC *ws)
{
    memcpy(ws->lam, ws->qp.lam, sizeof(double) * (2 * NQ + NC));
    ws->nwork = ws->qp.nact;
    memcpy(ws->work, ws->qp.active, sizeof(int) * (size_t)ws->qp.nact);
}
#endif

/* The QP at the prepared linearisation for the state x0 with at most `cap` active-set changes
 * over its solves (solution in QP_X(ws)). FOUR_TURNING_CAPPED: the cap ended it, ws->use_plan tells
 * whether the safe answer is the iterate (0) or the shifted plan (1). */
static int qp_step(NMPC *ws, const double *x0, int cap)
{
    int status, relaxed;
    ws->use_plan = 0;
    if (ws->prepared != 1) {
        status = ws->prepared > 1 ? ws->prepared - 1 : FOUR_TURNING_NOT_PREPARED;
        ws->prepared = 0;
        ws->qp_iterations = 0;
        return status;
    }
    ws->prepared = 0;
    if (!four_turning_all_finite(MNX, x0)) {
        ws->qp_iterations = 0;
        return FOUR_TURNING_NOT_FINITE;
    }
    qp_data(ws, x0);
    relaxed = keep_reachable(ws);
    status = qp_solve(ws, cap);
    ws->qp_iterations = qp_iter(ws);
    if (status == FOUR_TURNING_QP_INFEASIBLE && NCS > 0 && !SOFT) {   /* one QP more, bounded alike */
        relaxed |= keep_no_worse(ws);
        status = cap > ws->qp_iterations ? qp_solve(ws, cap - ws->qp_iterations) : FOUR_TURNING_QP_MAX_ITER;
        ws->qp_iterations += cap > ws->qp_iterations ? qp_iter(ws) : 0;
    }
    ws->relaxations += relaxed;
    if (status == FOUR_TURNING_QP_MAX_ITER) {
        status = FOUR_TURNING_CAPPED;
        ws->use_plan = !iterate_is_safe(ws);
        ++ws->capped;
    }
    if (status == FOUR_TURNING_OK && !four_turning_all_finite(NQ, QP_X(ws))) status = FOUR_TURNING_NOT_FINITE;
    if (status != FOUR_TURNING_OK && status != FOUR_TURNING_CAPPED) return status;
    /* the working set reached is the next sample's warm start (a capped solve goes on there) */
    keep_working_set(ws);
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
            const double *A = ws->A + IA(i, k), *B = ws->B + IB(i, k), *du = QP_X(ws) + VO(i) + k * nu;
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
    for (l = 0; l < NS; ++l) ws->sbar[l] = QP_X(ws)[NV + l];
}

/* The RTI feedback: one bounded QP for the new state x0, the plan moved along its solution or
 * its safe capped iterate; the shifted plan simulated from x0 when the iterate is not safe, and
 * on a failure (with the status). */
static int feedback(NMPC *ws, const double *x0)
{
    const int status = qp_step(ws, x0, ws->qp_cap);
    if ((status != FOUR_TURNING_OK && status != FOUR_TURNING_CAPPED) || ws->use_plan) {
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
    const int status = usable(ws, 1);
    if (status != FOUR_TURNING_OK) return status;
    if (!x0) return FOUR_TURNING_NULL_ARGUMENT;
    if (ws->prepared != 1) return ws->prepared > 1 ? ws->prepared - 1 : FOUR_TURNING_NOT_PREPARED;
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
    if (!four_turning_all_finite(N * MNU, ws->ubar) || !four_turning_all_finite(NS + 1, ws->sbar)) return 0;
    if (ws->stats_valid && !four_turning_all_finite(1, &ws->cost)) return 0;
    for (k = 0; k <= N; ++k) {
        if (state_check(ws->xbar + k * MNX, ws->xref + k * MNX, PLAN_BOX_FACTOR) != FOUR_TURNING_OK) return 0;
    }
    return 1;
}

/* The status of a call that planned: FOUR_TURNING_DIVERGED with the plan it started from restored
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
    return FOUR_TURNING_DIVERGED;
}

int NMPC_FN(feedback)(NMPC *ws, const double *x0)
{
    const double t0 = four_turning_seconds();
    const int status = feedback_check(ws, x0);
    if (status != FOUR_TURNING_OK) return status;
    save_plan(ws);
    ws->status = guard_plan(ws, feedback(ws, x0));
    ws->gn_iterations = 1;
    ws->feedback_time = four_turning_seconds() - t0;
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
    if (status != FOUR_TURNING_OK) return status;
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
    return FOUR_TURNING_OK;
}

int NMPC_FN(restart_turns)(NMPC *ws, int *restarted)
{
    int i, n = 0;
    const int status = usable(ws, 1);
    if (status != FOUR_TURNING_OK) return status;
    if (!restarted) return FOUR_TURNING_NULL_ARGUMENT;
    for (i = 0; i < M; ++i) {   /* facing away now or at the horizon's end */
        const int h = i * NX + HEADING;
        const double e0 = fabs(four_turning_wrap_angle(ws->xbar[h] - ws->xref[h]));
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
    return FOUR_TURNING_OK;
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
    if (!ws || !x) return FOUR_TURNING_NULL_ARGUMENT;
    if (k < 0 || k > N) return FOUR_TURNING_BAD_ARGUMENT;
    memcpy(x, ws->xbar + k * MNX, sizeof(double) * MNX);
    return FOUR_TURNING_OK;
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
    if (!x || !u || !xn) return FOUR_TURNING_NULL_ARGUMENT;
    status = state_at_check(x, t);
    if (status == FOUR_TURNING_OK && !four_turning_all_finite(MNU, u)) status = FOUR_TURNING_NOT_FINITE;
    if (status != FOUR_TURNING_OK) return status;
    observer_speeds(t, xi);
    for (i = 0; i < M; ++i) dynamics(i, x + i * NX, u + UO(i), xi, next + i * NX, A, B);
    if (!four_turning_all_finite(MNX, next)) return FOUR_TURNING_NOT_FINITE;   /* xn untouched */
    memcpy(xn, next, sizeof(next));
    return FOUR_TURNING_OK;
}

/* Getters: a NULL workspace gives NaN (times, cost), 0 (counts) or FOUR_TURNING_NULL_ARGUMENT (status). */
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
int NMPC_FN(status)(NMPC const *ws) { return ws ? ws->status : FOUR_TURNING_NULL_ARGUMENT; }
int NMPC_FN(qp_iterations)(NMPC const *ws) { return ws ? ws->qp_iterations : 0; }
int NMPC_FN(gn_iterations)(NMPC const *ws) { return ws ? ws->gn_iterations : 0; }
int NMPC_FN(live_rows)(NMPC const *ws)
{
#if STRUCTURED
    return ws ? ws->qs.nrow : 0;
#else
    return ws ? NC : 0;
#endif
}
double NMPC_FN(preparation_time)(NMPC const *ws) { return ws ? ws->preparation_time : NAN; }
double NMPC_FN(feedback_time)(NMPC const *ws) { return ws ? ws->feedback_time : NAN; }

int NMPC_FN(active_set)(NMPC const *ws, int *codes)
{
    if (!ws) return 0;
    if (codes) memcpy(codes, ws->work, sizeof(int) * (size_t)ws->nwork);
    return ws->nwork;
}
