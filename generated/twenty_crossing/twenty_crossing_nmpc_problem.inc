/* The team NMPC's problem (paper eq. 7-12), what every part of the solver reads: the
 * collision rows, the references and their headings, the stage weights and residuals of the
 * Gauss-Newton model, the nonlinear cost of a plan and its forward simulation. Included first by
 * the NMPC's generated source (the parameters are twenty_crossing_nmpc.inc's), then the QP back-end,
 * twenty_crossing_condense.inc, twenty_crossing_nmpc.inc and twenty_crossing_nmpc_converged.inc. */
#define QP_INF TWENTY_CROSSING_QP_INF

/* index helpers: robot i, stage k */
#define IA(i, k) ((size_t)((i) * N + (k)) * NX * NX)
#define IB(i, k) ((size_t)((i) * N + (k)) * NX * NU)
#define ID(i, k) ((size_t)((i) * N + (k)) * NX)
#define IG(i, k, j) ((size_t)((i) * N * (N + 1) / 2 + ((k) - 1) * (k) / 2 + (j)) * NX * NU)
/* the workspace's scratch (phases that never overlap): a trial plan, a feedback's Phi_k dx_0 */
#define TRIAL_X(ws) ((ws)->scratch.trial.x)
#define TRIAL_U(ws) ((ws)->scratch.trial.u)
#define PDX(ws) ((ws)->scratch.pdx)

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
    return d - twenty_crossing_wrap_angle(d);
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
        *h = before + twenty_crossing_wrap_angle(*h - before);
    }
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
    return ws->hweight[N * M + i] * (f[2] * v * v / catch_up + (f[0] + f[1] * v) / (TWENTY_CROSSING_PI * TWENTY_CROSSING_PI));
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
