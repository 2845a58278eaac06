/* Unit test of c_runtime/mrs_nmpc.inc, mrs_condense.inc and mrs_nmpc_converged.inc (with
 * mrs_qp.c), instantiated for a toy team: M = 2 robots with linear dynamics (constant
 * Jacobians, different per robot, the observer's speed entering as xi), N = 4 stages and one
 * linear pair row per stage (h = GAP + p_a - p_b <= 0, GAP set by the test). A brute-force dense
 * condensing built in the test by forward simulation of unit perturbations gives Gamma, Phi,
 * H = Gamma' W Gamma + R, the gradient and its change with dx_0, and the collision rows; these
 * must equal the runtime's condensed QP, for a plan with multiple-shooting defects. Then:
 *   - with the row inactive, the feedback's plan (first control and all) equals the
 *     unconstrained optimum solved densely in the test, its states the simulation, its cost
 *     the test's cost; a second real-time iteration does not move it; solve() agrees;
 *   - with the row active, the feedback's step and multipliers satisfy the KKT conditions of
 *     the test's dense QP, and solve() reaches the same plan;
 *   - call-order and argument errors: every refused call leaves the workspace byte for byte
 *     as it was, and the next valid call succeeds;
 *   - a model that blows up in a preparation: the feedback returns MRS_DIVERGED with the plan it
 *     started from, and the loop goes on once the model is sane again.
 * Each robot has one speed; built with CONDENSE_OWN_SPEEDS (test_condense_own_speeds.c) robot 1
 * has a second one (NU = 2 the most, MNU = 3) and the robots' weights differ. With
 * CONDENSE_STRUCTURED (test_condense_structured.c) the QP is mrs_qps.inc's: its Hessian is
 * checked through 0.5 y'Hy and its rows through their normals, every row kept live (the toy's
 * linear row is no distance row the pruning could reason about). */
#include <math.h>
#include <string.h>

#include "check.h"
#include "mrs_linalg.h"
#include "mrs_qp.h"
#include "mrs_status.h"
#include "mrs_timer.h"
#include "refmath.h"

#ifndef CONDENSE_NAME
#define CONDENSE_NAME "test_condense"
#endif

#define M 2
#define NX 2
#define NXI 1
#define N 4
#define MNX (M * NX)
#ifdef CONDENSE_OWN_SPEEDS
#define NU 2
#define MNU 3
static const int nur_[M] = {1, 2}, uo_[M] = {0, 1};
#define NUR(i) nur_[i]
#define UO(i) uo_[i]
#else
#define NU 1
#define MNU (M * NU)
#define NUR(i) NU
#define UO(i) ((i) * NU)
#endif
#define NBLK (N * NU)
#define VO(i) (N * UO(i))
#define NBLKR(i) (N * NUR(i))
#define NV (N * MNU)
#define NCS 1
#define NC (N * NCS)
#define NS 0
#define NQ (NV + NS)
#define NB M
#define HEADING 1
#define DT 0.2
#define SOFT 0
#define SOFT_WEIGHT 0.0
#define SOFT_QUAD 0.0
#define DEFAULT_ITERATIONS 1
#define DEFAULT_KKT_TOLERANCE 1e-9
#define DEFAULT_QP_CAP 100
#define CONVERGED_QP_MAX_ITER 100
#define FORWARD_SPEED 0
#define TURN_SPEED(i) (NUR(i) - 1)   /* unused: no robot here has a turn's price */
#define OBSERVER_TURN 0
#define MIN_CATCH_UP 0.1
#define MAX_TIME 1e9
#define POSITION_BOX 50.0
#define HEADING_BOX 50.0   /* state 1 (a speed here) stands for the heading */
#define MAX_ROW_MARGIN 10.0
#define MAX_ITERATIONS 100
#define SOLVE_STEP_LIMIT 1000
#define MAX_QP_CAP 1000000

/* ---- the model (hand-written) */

static double GAP = -100.0;  /* the pair row: p_b - p_a >= GAP */
#ifdef CONDENSE_OWN_SPEEDS
#define BINDING_GAP 2.1   /* robot 1's second speed moves it apart cheaply: a wider gap binds */
#else
#define BINDING_GAP 1.85
#endif
static double BLOW = 1.0;    /* the model's next state scaled by it (a model that blows up) */

/* robot 0: damped speed, u accelerates it; robot 1: double integrator (B row-major NX x NUR(i);
 * its second speed, when it has one, moves the position directly) */
static const double Am[M][NX * NX] = {{1.0, DT, 0.0, 0.9}, {1.0, DT, 0.0, 1.0}};
#ifdef CONDENSE_OWN_SPEEDS
static const double Bm[M][NX * NU] = {{0.0, DT}, {0.5 * DT * DT, 0.7 * DT, DT, 0.0}};
#else
static const double Bm[M][NX * NU] = {{0.0, DT}, {0.5 * DT * DT, DT}};
#endif

static void dynamics(int i, const double *x, const double *u, const double *xi, double *xn,
                     double *A, double *B)
{
    const double *a = Am[i], *b = Bm[i];
    int c;
    xn[0] = a[0] * x[0] + a[1] * x[1] - DT * xi[0];
    xn[1] = a[2] * x[0] + a[3] * x[1];
    for (c = 0; c < NUR(i); ++c) {
        xn[0] += b[c] * u[c];
        xn[1] += b[NUR(i) + c] * u[c];
    }
    xn[0] *= BLOW;
    xn[1] *= BLOW;
    memcpy(A, a, sizeof(Am[i]));
    memcpy(B, b, sizeof(double) * NX * NUR(i));
}

static void reference(int i, double t, double *xr, double *ur)
{
    int c;
    xr[0] = 0.5 * t + 1.5 * i + 0.1 * sin(t);
    xr[1] = 0.5 + 0.1 * cos(t);
    ur[0] = 0.05 * (1 + i);
    for (c = 1; c < NUR(i); ++c) ur[c] = -0.02 * c;
}

/* The heading's weight is the model's own everywhere (no reference stalls). */
static double heading_weight(int i, double t)
{
    (void)i;
    (void)t;
    return 1.0;
}

static void observer_speeds(double t, double *xi)
{
    xi[0] = 0.2 + 0.1 * sin(2.0 * t);
}

static void pair_function(const double *xa, const double *xb, double *h, double *Ja, double *Jb)
{
    *h = GAP + xa[0] - xb[0];
    Ja[0] = 1.0;  Ja[1] = 0.0;
    Jb[0] = -1.0; Jb[1] = 0.0;
}

static void observer_function(const double *xa, double *h, double *Ja)
{
    *h = xa[0] - 100.0;  /* no row of this kind here */
    Ja[0] = 1.0;
    Ja[1] = 0.0;
}

#ifndef CONDENSE_STRUCTURED   /* the dense QP's condensing only */
/* The kernels on robot i's Jacobians: X and C NX x NUR(i) (B'X: NUR(i) x NUR(i)). */
static void mul_A_X(int i, const double *A, const double *X, double *C)
{
    (void)i;   /* unused when every robot has the same speeds */
    ref_mul(NX, NX, NUR(i), A, X, C);
}

static void mul_At_X(int i, const double *A, const double *X, double *C)
{
    double At[NX * NX];
    (void)i;
    ref_transpose(NX, NX, A, At);
    ref_mul(NX, NX, NUR(i), At, X, C);
}

static void mul_Bt_X(int i, const double *B, const double *X, double *C)
{
    double Bt[NU * NX];
    (void)i;
    ref_transpose(NX, NUR(i), B, Bt);
    ref_mul(NUR(i), NX, NUR(i), Bt, X, C);
}

static double row_gamma(int i, const double *J, const double *G, int a)
{
    int q;
    double s = 0.0;
    (void)i;
    for (q = 0; q < NX; ++q) s += J[q] * G[q * NUR(i) + a];
    return s;
}
#endif

#ifdef CONDENSE_OWN_SPEEDS
static const double Qw[M * NX] = {10.0, 1.0, 7.0, 2.0};
static const double Pw[M * NX] = {50.0, 5.0, 35.0, 8.0};
static const double Rw[MNU] = {2.0, 3.0, 1.5};
static const double u_min[MNU] = {-100.0, -100.0, -100.0};
static const double u_max[MNU] = {100.0, 100.0, 100.0};
static const int block_size[NB] = {N * 1, N * 2};
#else
static const double Qw[M * NX] = {10.0, 1.0, 10.0, 1.0};
static const double Pw[M * NX] = {50.0, 5.0, 50.0, 5.0};
static const double Rw[MNU] = {2.0, 2.0};
static const double u_min[MNU] = {-100.0, -100.0};
static const double u_max[MNU] = {100.0, 100.0};
static const int block_size[NB] = {NBLK, NBLK};
#endif
static const double turn_factor[M][4] = {{0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}};  /* paper */
#ifdef CONDENSE_STRUCTURED
#define STRUCTURED 1
#define NR NC
#define NW (NV + NC)
#define PRUNE_ALLOWANCE 1e3   /* every row in reach: live */
#define NPOS 1
static const int position_state[NPOS] = {0};
#else
#define STRUCTURED 0
#endif
static const int row_kind[NCS] = {0};
static const int row_a[NCS] = {0};
static const int row_b[NCS] = {1};
static const double row_distance[NCS] = {1.0};

/* ---- the instantiation (what the generated NMPC header and source do) */

typedef struct test_nmpc test_nmpc;
#define MRS_WS_TYPE test_nmpc
#define MRS_WS_M M
#define MRS_WS_NX NX
#define MRS_WS_NU NU
#define MRS_WS_MNU MNU
#define MRS_WS_NXI NXI
#define MRS_WS_N N
#define MRS_WS_NCS NCS
#define MRS_WS_NS NS
#define MRS_WS_NB NB
#if STRUCTURED
typedef struct test_qs test_qs;
#define MRS_WS_QS_TYPE test_qs
#define MRS_WS_NV NV
#define MRS_WS_NR NR
#define MRS_WS_NW NW
#include "mrs_qps_workspace.inc"
#define MRS_WS_STRUCTURED 1
#define MRS_WS_QS struct test_qs
#define QS test_qs
#define QS_FN(name) qs_##name
#else
#define MRS_WS_STRUCTURED 0
#endif
#include "mrs_nmpc_workspace.inc"

size_t test_nmpc_sizeof(void);
void test_nmpc_init(test_nmpc *ws);
int test_nmpc_set_options(test_nmpc *ws, int iterations, double kkt_tolerance, int qp_max_iter);
int test_nmpc_initialize(test_nmpc *ws, const double *x0, double t);
int test_nmpc_preparation(test_nmpc *ws);
int test_nmpc_feedback(test_nmpc *ws, const double *x0);
int test_nmpc_iterate(test_nmpc *ws, const double *x0);
int test_nmpc_solve(test_nmpc *ws, const double *x0, double t);
int test_nmpc_solve_to(test_nmpc *ws, const double *x0, double t, int max_iter, double tol);
int test_nmpc_set_time(test_nmpc *ws, double t);
int test_nmpc_set_row_distances(test_nmpc *ws, const double *d);
int test_nmpc_relaxations(test_nmpc const *ws);
int test_nmpc_shift(test_nmpc *ws);
void test_nmpc_get(test_nmpc const *ws, double *u, double *x, double *u0);
int test_nmpc_plan_state(test_nmpc const *ws, int k, double *x);
void test_nmpc_get_reference(test_nmpc const *ws, double *xr, double *ur);
void test_nmpc_reference_at(test_nmpc const *ws, double t, double *xr, double *ur);
int test_nmpc_simulate(test_nmpc const *ws, const double *x, const double *u, double t, double *xn);
double test_nmpc_time(test_nmpc const *ws);
double test_nmpc_cost(test_nmpc *ws);
double test_nmpc_kkt(test_nmpc *ws);
int test_nmpc_status(test_nmpc const *ws);
int test_nmpc_qp_iterations(test_nmpc const *ws);
int test_nmpc_gn_iterations(test_nmpc const *ws);
int test_nmpc_active_set(test_nmpc const *ws, int *codes);
double test_nmpc_preparation_time(test_nmpc const *ws);
double test_nmpc_feedback_time(test_nmpc const *ws);

#define NMPC test_nmpc
#define NMPC_FN(name) test_nmpc_##name
#include "mrs_nmpc_problem.inc"
#if STRUCTURED
#include "mrs_qp_structured.inc"
#else
#include "mrs_qp_dense.inc"
#endif
#include "mrs_condense.inc"
#include "mrs_nmpc.inc"
#include "mrs_nmpc_converged.inc"

/* ---- brute-force dense condensing */

/* Robot i's states X (N+1 x NX) from x0 under its controls U (N x NUR(i)), plan time t. */
static void simulate_robot(int i, double t, const double *x0, const double *U, double *X)
{
    double A[NX * NX], B[NX * NU], xi[NXI];
    int k;
    memcpy(X, x0, sizeof(double) * NX);
    for (k = 0; k < N; ++k) {
        observer_speeds(t + k * DT, xi);
        dynamics(i, X + k * NX, U + k * NUR(i), xi, X + (k + 1) * NX, A, B);
    }
}

typedef struct {                     /* robot i's, its nb = NBLKR(i) controls */
    int nb;
    double X[(N + 1) * NX];          /* states of the plan */
    double Gam[(N + 1) * NX * NBLK]; /* dX_k / dU: stage k, state l, control j (row stride nb) */
    double Phi[(N + 1) * NX * NX];   /* dX_k / dx0 */
    double H[NBLK * NBLK];           /* Gam' W Gam + R (nb x nb) */
    double g[NBLK];                  /* gradient of the half cost at (x0, U) */
    double Gx[NBLK * NX];            /* its change per x0 */
} dense;

static void condense_robot(int i, double t, const double *x0, const double *U, dense *d)
{
    const int nb = NBLKR(i), nu = NUR(i);
    double Up[NBLK], xp[NX], Xp[(N + 1) * NX], xr[NX], ur[NU];
    int j, k, l, a, b;
    d->nb = nb;
    simulate_robot(i, t, x0, U, d->X);
    for (j = 0; j < nb; ++j) {
        memcpy(Up, U, sizeof(double) * nb);
        Up[j] += 1.0;
        simulate_robot(i, t, x0, Up, Xp);
        for (k = 0; k <= N; ++k) {
            for (l = 0; l < NX; ++l) d->Gam[(k * NX + l) * nb + j] = Xp[k * NX + l] - d->X[k * NX + l];
        }
    }
    for (j = 0; j < NX; ++j) {
        memcpy(xp, x0, sizeof(xp));
        xp[j] += 1.0;
        simulate_robot(i, t, xp, U, Xp);
        for (k = 0; k <= N; ++k) {
            for (l = 0; l < NX; ++l) d->Phi[(k * NX + l) * NX + j] = Xp[k * NX + l] - d->X[k * NX + l];
        }
    }
    memset(d->H, 0, sizeof(d->H));
    memset(d->g, 0, sizeof(d->g));
    memset(d->Gx, 0, sizeof(d->Gx));
    for (k = 0; k < N; ++k) {
        reference(i, t + k * DT, xr, ur);
        for (a = 0; a < nu; ++a) {
            d->H[(k * nu + a) * nb + k * nu + a] += Rw[UO(i) + a];
            d->g[k * nu + a] += Rw[UO(i) + a] * (U[k * nu + a] - ur[a]);
        }
    }
    for (k = 1; k <= N; ++k) {
        const double *W = (k == N ? Pw : Qw) + i * NX;
        reference(i, t + k * DT, xr, ur);
        for (l = 0; l < NX; ++l) {
            const double e = d->X[k * NX + l] - xr[l];
            for (a = 0; a < nb; ++a) {
                const double ga = d->Gam[(k * NX + l) * nb + a];
                d->g[a] += ga * W[l] * e;
                for (b = 0; b < nb; ++b) d->H[a * nb + b] += ga * W[l] * d->Gam[(k * NX + l) * nb + b];
                for (b = 0; b < NX; ++b) d->Gx[a * NX + b] += ga * W[l] * d->Phi[(k * NX + l) * NX + b];
            }
        }
    }
}

/* The team's plan controls of robot i (N x NUR(i)) from a stage-major team vector. */
static void robot_controls(const double *u, int i, double *U)
{
    int k, a;
    for (k = 0; k < N; ++k) {
        for (a = 0; a < NUR(i); ++a) U[k * NUR(i) + a] = u[k * MNU + UO(i) + a];
    }
}

/* The inverse: robot i's controls U (N x NUR(i)) into the team vector u. */
static void set_robot_controls(double *u, int i, const double *U)
{
    int k, a;
    for (k = 0; k < N; ++k) {
        for (a = 0; a < NUR(i); ++a) u[k * MNU + UO(i) + a] = U[k * NUR(i) + a];
    }
}

/* The dense QP of the team at (x0, u): H, g of both robots and the pair rows A du <= b. */
typedef struct {
    dense r[M];
    double A[NC * NQ], b[NC];
} team_qp;

static void condense_team(double t, const double *x0, const double *u, team_qp *qp)
{
    double U[NBLK];
    int i, k, j;
    for (i = 0; i < M; ++i) {
        robot_controls(u, i, U);
        condense_robot(i, t, x0 + i * NX, U, &qp->r[i]);
    }
    memset(qp->A, 0, sizeof(qp->A));
    for (k = 1; k <= N; ++k) {
        const int r = k - 1;
        const dense *a = &qp->r[row_a[0]], *b = &qp->r[row_b[0]];
        qp->b[r] = -(GAP + a->X[k * NX] - b->X[k * NX]);
        for (j = 0; j < a->nb; ++j) qp->A[r * NQ + VO(row_a[0]) + j] += a->Gam[(k * NX + 0) * a->nb + j];
        for (j = 0; j < b->nb; ++j) qp->A[r * NQ + VO(row_b[0]) + j] -= b->Gam[(k * NX + 0) * b->nb + j];
    }
}

/* The unconstrained minimiser du = -H^-1 g of robot i's block. */
static void unconstrained_step(const dense *d, double *du)
{
    double H[NBLK * NBLK];
    int j;
    memcpy(H, d->H, sizeof(double) * d->nb * d->nb);
    for (j = 0; j < d->nb; ++j) du[j] = -d->g[j];
    CHECK(ref_solve(d->nb, 1, H, du));
}

/* The test's cost of a team plan (the runtime's lsq cost: weights times squared errors). */
static double plan_cost_of(double t, const double *x, const double *u)
{
    double J = 0.0, xr[NX], ur[NU];
    int i, k, l;
    for (k = 0; k <= N; ++k) {
        for (i = 0; i < M; ++i) {
            reference(i, t + k * DT, xr, ur);
            for (l = 0; k < N && l < NUR(i); ++l) {
                const double e = u[k * MNU + UO(i) + l] - ur[l];
                J += Rw[UO(i) + l] * e * e;
            }
            if (k > 0) {
                for (l = 0; l < NX; ++l) {
                    const double e = x[k * MNX + i * NX + l] - xr[l];
                    J += (k == N ? Pw : Qw)[i * NX + l] * e * e;
                }
            }
        }
    }
    return J;
}

/* ---- the tests */

static void check_condensed(test_nmpc *ws, double t)
{
    team_qp bf;
    int i, r, l;
    /* the plan's stage 0 and controls: the linearisation point, dx0 = 0 */
    condense_team(t, ws->xbar, ws->ubar, &bf);
    for (i = 0; i < M; ++i) {
        const dense *d = &bf.r[i];
        char what[64];
#if !STRUCTURED
        snprintf(what, sizeof(what), "H block of robot %d", i);
        CHECK_ARRAY_NEAR(d->nb * d->nb, ws->H + hess_offset(i), d->H, 1e-10, what);
#endif
        snprintf(what, sizeof(what), "g0 of robot %d", i);
        CHECK_ARRAY_NEAR(d->nb, ws->g0 + VO(i), d->g, 1e-10, what);
        snprintf(what, sizeof(what), "Gx of robot %d", i);
        CHECK_ARRAY_NEAR(d->nb * NX, ws->Gx + VO(i) * NX, d->Gx, 1e-10, what);
        snprintf(what, sizeof(what), "Phi of robot %d", i);
        CHECK_ARRAY_NEAR(N * NX * NX, ws->Phi + ID(i, 0) * NX, d->Phi + NX * NX, 1e-12, what);
        for (l = 0; l < d->nb; ++l) {   /* stage l / NUR(i), speed l % NUR(i) */
            const int c = UO(i) + l % NUR(i), s = (l / NUR(i)) * MNU + c;
            CHECK_NEAR(ws->lb[VO(i) + l], u_min[c] - ws->ubar[s], 1e-15);
            CHECK_NEAR(ws->ub[VO(i) + l], u_max[c] - ws->ubar[s], 1e-15);
        }
    }
#if STRUCTURED
    {
        const qs_model md = structured_model(ws);
        double y[NV], hy = 0.0, cp[2 * NBLK], row[NQ];
        int v, w;
        /* the Hessian by 0.5 y'Hy (the Riccati factors are the QP's view of it) */
        for (v = 0; v < NV; ++v) y[v] = ref_rand();
        for (i = 0; i < M; ++i) {
            const dense *d = &bf.r[i];
            for (v = 0; v < d->nb; ++v)
                for (w = 0; w < d->nb; ++w) hy += y[VO(i) + v] * d->H[v * d->nb + w] * y[VO(i) + w];
        }
        CHECK_NEAR(qs_half_quad(&ws->qs, &md, y), 0.5 * hy, 1e-10 * (1.0 + hy));
        /* every row live, its normal on its robots and its b0 the brute force's */
        CHECK_INT(ws->qs.nrow, NC);
        for (r = 0; r < ws->qs.nrow; ++r) {
            const int g = ws->row_id[r], a = ws->qs.ra[r], b = ws->qs.rb[r];
            qs_normal(&ws->qs, &md, 2 * NV + r, cp);
            memset(row, 0, sizeof(row));
            for (v = 0; v < NBLKR(a); ++v) row[VO(a) + v] += cp[v];
            for (v = 0; b >= 0 && v < NBLKR(b); ++v) row[VO(b) + v] += cp[NBLK + v];
            CHECK_ARRAY_NEAR(NQ, row, bf.A + g * NQ, 1e-12, "collision row's normal");
            CHECK_NEAR(ws->b0[r], bf.b[g], 1e-10);
        }
    }
#else
    CHECK_ARRAY_NEAR(NC * NQ, ws->Acon, bf.A, 1e-12, "collision rows");
    CHECK_ARRAY_NEAR(NC, ws->b0, bf.b, 1e-10, "collision right-hand sides");
    for (r = 0; r < NC; ++r) {
        const int k = r + 1;
        double bxa[NX], bxb[NX];
        for (l = 0; l < NX; ++l) {
            bxa[l] = bf.r[0].Phi[(k * NX + 0) * NX + l];
            bxb[l] = -bf.r[1].Phi[(k * NX + 0) * NX + l];
        }
        CHECK_ARRAY_NEAR(NX, ws->bxa + r * NX, bxa, 1e-12, "row change per dx0 of robot a");
        CHECK_ARRAY_NEAR(NX, ws->bxb + r * NX, bxb, 1e-12, "row change per dx0 of robot b");
    }
#endif
}

/* A plan away from the simulated one: controls changed, states with defects. */
static void perturb_plan(test_nmpc *ws)
{
    int l;
    for (l = 0; l < N * MNU; ++l) ws->ubar[l] += 0.3 * ref_rand();
    for (l = MNX; l < (N + 1) * MNX; ++l) ws->xbar[l] += 0.05 * ref_rand();
}

static void test_unconstrained(void)
{
    static test_nmpc ws, ws2;
    const double t = 0.3;
    double x0[MNX] = {0.1, 0.4, 1.7, 0.6}, xmeas[MNX];
    double u[N * MNU], x[(N + 1) * MNX], u0[MNU], ubefore[N * MNU], u2[N * MNU];
    double want_u[N * MNU], want_x[(N + 1) * MNX];
    team_qp bf;
    int i, k, l;
    GAP = -100.0;
    test_nmpc_init(&ws);
    CHECK_INT(test_nmpc_sizeof(), sizeof(test_nmpc));
    CHECK_INT(test_nmpc_initialize(&ws, x0, t), MRS_OK);
    CHECK_NEAR(test_nmpc_time(&ws), t, 0.0);
    /* initialize: reference controls, states simulated */
    for (k = 0; k < N; ++k) {
        for (i = 0; i < M; ++i) {
            double xr[NX], ur[NU];
            reference(i, t + k * DT, xr, ur);
            CHECK_ARRAY_NEAR(NUR(i), ws.ubar + k * MNU + UO(i), ur, 0.0, "initial controls");
        }
    }
    for (i = 0; i < M; ++i) {
        double U[NBLK], X[(N + 1) * NX];
        robot_controls(ws.ubar, i, U);
        simulate_robot(i, t, x0 + i * NX, U, X);
        for (k = 0; k <= N; ++k) {
            CHECK_ARRAY_NEAR(NX, ws.xbar + k * MNX + i * NX, X + k * NX, 1e-14, "initial plan");
        }
    }
    /* condensing of a plan with defects */
    perturb_plan(&ws);
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    check_condensed(&ws, t);
    /* feedback from a state off the plan: the unconstrained optimum of the dense QP */
    for (l = 0; l < MNX; ++l) xmeas[l] = ws.xbar[l] + 0.1 * ref_rand();
    memcpy(ubefore, ws.ubar, sizeof(ubefore));
    condense_team(t, xmeas, ubefore, &bf);
    for (i = 0; i < M; ++i) {
        double du[NBLK], U[NBLK], X[(N + 1) * NX];
        unconstrained_step(&bf.r[i], du);
        robot_controls(ubefore, i, U);
        for (l = 0; l < NBLKR(i); ++l) U[l] += du[l];
        set_robot_controls(want_u, i, U);
        simulate_robot(i, t, xmeas + i * NX, U, X);
        for (k = 0; k <= N; ++k) memcpy(want_x + k * MNX + i * NX, X + k * NX, sizeof(double) * NX);
    }
    CHECK_INT(test_nmpc_feedback(&ws, xmeas), MRS_OK);
    CHECK_INT(test_nmpc_status(&ws), MRS_OK);
    test_nmpc_get(&ws, u, x, u0);
    CHECK_ARRAY_NEAR(MNU, u0, want_u, 1e-10, "first control = unconstrained optimum");
    CHECK_ARRAY_NEAR(N * MNU, u, want_u, 1e-10, "controls = unconstrained optimum");
    CHECK_ARRAY_NEAR((N + 1) * MNX, x, want_x, 1e-10, "states = simulation of the optimum");
    CHECK_NEAR(test_nmpc_cost(&ws), plan_cost_of(t, want_x, want_u), 1e-10);
    CHECK_INT(test_nmpc_active_set(&ws, NULL), 0);
    /* a second real-time iteration at the optimum does not move it */
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    CHECK_INT(test_nmpc_feedback(&ws, xmeas), MRS_OK);
    test_nmpc_get(&ws, u2, NULL, NULL);
    CHECK_ARRAY_NEAR(N * MNU, u2, want_u, 1e-10, "controls after a second iteration");
    CHECK(test_nmpc_kkt(&ws) < 1e-8);
    /* the converged mode from scratch reaches the same optimum */
    test_nmpc_init(&ws2);
    CHECK_INT(test_nmpc_solve(&ws2, xmeas, t), MRS_OK);
    test_nmpc_get(&ws2, u2, x, NULL);
    CHECK_ARRAY_NEAR(N * MNU, u2, want_u, 1e-9, "controls of solve()");
    CHECK_ARRAY_NEAR((N + 1) * MNX, x, want_x, 1e-9, "states of solve()");
    CHECK(test_nmpc_kkt(&ws2) < DEFAULT_KKT_TOLERANCE);
    CHECK(test_nmpc_gn_iterations(&ws2) >= 1);
    /* shift: one stage on, time advanced, the new last control the reference's */
    test_nmpc_get(&ws, ubefore, NULL, NULL);
    test_nmpc_shift(&ws);
    CHECK_NEAR(test_nmpc_time(&ws), t + DT, 1e-15);
    {
        double xs[MNX], xr[NX], ur[NU];
        CHECK_INT(test_nmpc_plan_state(&ws, 0, xs), MRS_OK);
        CHECK_ARRAY_NEAR(MNX, xs, want_x + MNX, 1e-10, "plan state 0 after the shift");
        test_nmpc_get(&ws, u, NULL, NULL);
        CHECK_ARRAY_NEAR((N - 1) * MNU, u, ubefore + MNU, 0.0, "controls after the shift");
        for (i = 0; i < M; ++i) {
            reference(i, t + DT + (N - 1) * DT, xr, ur);
            CHECK_ARRAY_NEAR(NUR(i), u + (N - 1) * MNU + UO(i), ur, 0.0, "new last control");
        }
        CHECK_INT(test_nmpc_plan_state(&ws, -1, xs), MRS_BAD_ARGUMENT);
        CHECK_INT(test_nmpc_plan_state(&ws, N + 1, xs), MRS_BAD_ARGUMENT);
    }
    /* the shifted plan condenses as the brute force says */
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    check_condensed(&ws, t + DT);
}

/* The last QP's multiplier of a constraint code (2 NQ + row for a collision row): by code
 * with the dense QP, from the working set's multipliers with the structured one. */
static double multiplier(const test_nmpc *ws, int code)
{
#ifdef CONDENSE_STRUCTURED
    int k;
    for (k = 0; k < ws->nlam; ++k)
        if (ws->lcode[k] == code) return ws->lmul[k];
    return 0.0;
#else
    return ws->lam[code];
#endif
}

static void test_constrained(void)
{
    static test_nmpc ws, ws2;
    const double t = 1.1;
    const double x0[MNX] = {0.0, 0.6, 2.0, 0.3};
    double ubefore[N * MNU], u[N * MNU], du[NQ], st[NQ], ax[NC], u2[N * MNU];
    team_qp bf;
    int i, r, v, active = 0;
    GAP = BINDING_GAP;  /* the references keep 1.5 apart: the row binds */
    test_nmpc_init(&ws);
    CHECK_INT(test_nmpc_initialize(&ws, x0, t), MRS_OK);
    perturb_plan(&ws);
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    check_condensed(&ws, t);
    memcpy(ubefore, ws.ubar, sizeof(ubefore));
    CHECK_INT(test_nmpc_feedback(&ws, x0), MRS_OK);
    test_nmpc_get(&ws, u, NULL, NULL);
    for (i = 0; i < M; ++i) {
        double U[NBLK], U0[NBLK];
        robot_controls(u, i, U);
        robot_controls(ubefore, i, U0);
        for (v = 0; v < NBLKR(i); ++v) du[VO(i) + v] = U[v] - U0[v];
    }
    /* KKT of the dense QP at x0: H du + g + A' lam = 0, A du <= b, lam >= 0, lam (A du - b) = 0 */
    condense_team(t, x0, ubefore, &bf);
    for (i = 0; i < M; ++i) {
        const int nb = bf.r[i].nb;
        for (v = 0; v < nb; ++v) {
            double s = bf.r[i].g[v];
            int w;
            for (w = 0; w < nb; ++w) s += bf.r[i].H[v * nb + w] * du[VO(i) + w];
            st[VO(i) + v] = s;
        }
    }
    for (r = 0; r < NC; ++r) {
        const double lam = multiplier(&ws, 2 * NQ + r);
        ax[r] = 0.0;
        for (v = 0; v < NQ; ++v) {
            ax[r] += bf.A[r * NQ + v] * du[v];
            st[v] += bf.A[r * NQ + v] * lam;
        }
        CHECK(lam >= 0.0);
        CHECK(ax[r] - bf.b[r] <= 1e-9);
        CHECK(fabs(lam * (ax[r] - bf.b[r])) <= 1e-9);
        active += lam > 1e-6;
    }
    for (v = 0; v < 2 * NQ; ++v) CHECK_NEAR(multiplier(&ws, v), 0.0, 0.0);  /* bounds far away */
    for (v = 0; v < NQ; ++v) CHECK_NEAR(st[v], 0.0, 1e-9);
    CHECK(active >= 1);
    CHECK_INT(test_nmpc_active_set(&ws, NULL), active);
    /* the unconstrained optimum would violate the row */
    {
        double dfree[NBLK], viol = -HUGE_VAL;
        double dall[NQ];
        for (i = 0; i < M; ++i) {
            unconstrained_step(&bf.r[i], dfree);
            memcpy(dall + VO(i), dfree, sizeof(double) * bf.r[i].nb);
        }
        for (r = 0; r < NC; ++r) {
            double s = -bf.b[r];
            for (v = 0; v < NQ; ++v) s += bf.A[r * NQ + v] * dall[v];
            if (s > viol) viol = s;
        }
        CHECK(viol > 1e-3);
    }
    /* the converged mode from scratch reaches the same plan (a strictly convex QP) */
    test_nmpc_init(&ws2);
    CHECK_INT(test_nmpc_solve(&ws2, x0, t), MRS_OK);
    test_nmpc_get(&ws2, u2, NULL, NULL);
    CHECK_ARRAY_NEAR(N * MNU, u2, u, 1e-8, "constrained plan of solve() = feedback's");
}

/* A refused call: the status, and the workspace byte for byte as before. */
static test_nmpc before_;
#define REFUSED(ws, call, want) do { \
        memcpy(&before_, (ws), sizeof(before_)); \
        CHECK_INT(call, want); \
        CHECK(memcmp(&before_, (ws), sizeof(before_)) == 0); \
    } while (0)

static void test_errors(void)
{
    static test_nmpc ws, zero;
    const double x0[MNX] = {0.1, 0.4, 1.7, 0.6};
    double bad[MNX] = {0.1, 0.4, 1.7, 0.6}, far[MNX] = {0.1, 0.4, 1.7, 0.6}, d = 0.0;
    double u[N * MNU] = {0.0}, x[(N + 1) * MNX] = {0.0}, xn[MNX] = {0.0};
    GAP = -100.0;
    /* a workspace init never saw, and one init saw but initialize did not */
    REFUSED(&zero, test_nmpc_initialize(&zero, x0, 0.0), MRS_NOT_INITIALIZED);
    REFUSED(&zero, test_nmpc_set_options(&zero, 1, 1e-6, 0), MRS_NOT_INITIALIZED);
    test_nmpc_init(NULL);
    test_nmpc_init(&ws);
    REFUSED(&ws, test_nmpc_preparation(&ws), MRS_NOT_INITIALIZED);
    REFUSED(&ws, test_nmpc_feedback(&ws, x0), MRS_NOT_INITIALIZED);
    REFUSED(&ws, test_nmpc_iterate(&ws, x0), MRS_NOT_INITIALIZED);
    REFUSED(&ws, test_nmpc_shift(&ws), MRS_NOT_INITIALIZED);
    REFUSED(&ws, test_nmpc_set_time(&ws, 1.0), MRS_NOT_INITIALIZED);
    /* NULL */
    CHECK_INT(test_nmpc_initialize(NULL, x0, 0.0), MRS_NULL_ARGUMENT);
    REFUSED(&ws, test_nmpc_initialize(&ws, NULL, 0.0), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_preparation(NULL), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_feedback(NULL, x0), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_solve(NULL, x0, 0.0), MRS_NULL_ARGUMENT);
    REFUSED(&ws, test_nmpc_solve_to(&ws, NULL, 0.0, 10, 1e-6), MRS_NULL_ARGUMENT);
    REFUSED(&ws, test_nmpc_set_row_distances(&ws, NULL), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_shift(NULL), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_set_time(NULL, 0.0), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_set_options(NULL, 1, 1e-6, 0), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_plan_state(&ws, 0, NULL), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_simulate(&ws, x0, NULL, 0.0, xn), MRS_NULL_ARGUMENT);
    CHECK_INT(test_nmpc_status(NULL), MRS_NULL_ARGUMENT);
    CHECK(isnan(test_nmpc_time(NULL)) && isnan(test_nmpc_cost(NULL)));
    CHECK_INT(test_nmpc_active_set(NULL, NULL), 0);
    test_nmpc_get(NULL, u, x, NULL);
    test_nmpc_get_reference(NULL, x, u);
    /* the states' box and the times */
    bad[2] = NAN;
    far[2] = 1e300;
    REFUSED(&ws, test_nmpc_initialize(&ws, bad, 0.0), MRS_NOT_FINITE);
    REFUSED(&ws, test_nmpc_initialize(&ws, far, 0.0), MRS_OUT_OF_RANGE);
    far[2] = 1.5 + POSITION_BOX * 1.001;   /* robot 1's reference is at 1.5 + 0.1 sin(0) */
    REFUSED(&ws, test_nmpc_initialize(&ws, far, 0.0), MRS_OUT_OF_RANGE);
    REFUSED(&ws, test_nmpc_initialize(&ws, x0, NAN), MRS_NOT_FINITE);
    REFUSED(&ws, test_nmpc_initialize(&ws, x0, 2.0 * MAX_TIME), MRS_OUT_OF_RANGE);
    /* the settings */
    REFUSED(&ws, test_nmpc_set_options(&ws, 0, 1e-6, 0), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_set_options(&ws, MAX_ITERATIONS + 1, 1e-6, 0), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_set_options(&ws, 1, NAN, 0), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_set_options(&ws, 1, 0.0, 0), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_set_options(&ws, 1, 1e-6, -1), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_solve_to(&ws, x0, 0.0, 0, 1e-6), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_solve_to(&ws, x0, 0.0, 2147483647, 1e-6), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_solve_to(&ws, x0, 0.0, 10, NAN), MRS_BAD_ARGUMENT);
    REFUSED(&ws, test_nmpc_solve_to(&ws, far, 0.0, 10, 1e-6), MRS_OUT_OF_RANGE);
    REFUSED(&ws, test_nmpc_set_row_distances(&ws, &d), MRS_OUT_OF_RANGE);
    d = 1e-310;
    REFUSED(&ws, test_nmpc_set_row_distances(&ws, &d), MRS_OUT_OF_RANGE);
    d = 1e150;
    REFUSED(&ws, test_nmpc_set_row_distances(&ws, &d), MRS_OUT_OF_RANGE);
    d = INFINITY;
    REFUSED(&ws, test_nmpc_set_row_distances(&ws, &d), MRS_NOT_FINITE);
    /* the call order of a sample */
    CHECK_INT(test_nmpc_initialize(&ws, x0, 0.0), MRS_OK);
    REFUSED(&ws, test_nmpc_feedback(&ws, x0), MRS_NOT_PREPARED);
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    REFUSED(&ws, test_nmpc_feedback(&ws, bad), MRS_NOT_FINITE);
    REFUSED(&ws, test_nmpc_feedback(&ws, far), MRS_OUT_OF_RANGE);
    REFUSED(&ws, test_nmpc_iterate(&ws, far), MRS_OUT_OF_RANGE);
    REFUSED(&ws, test_nmpc_set_time(&ws, NAN), MRS_NOT_FINITE);
    REFUSED(&ws, test_nmpc_set_time(&ws, -2.0 * MAX_TIME), MRS_OUT_OF_RANGE);
    REFUSED(&ws, test_nmpc_simulate(&ws, far, u, 0.0, xn), MRS_OUT_OF_RANGE);
    CHECK_INT(test_nmpc_feedback(&ws, x0), MRS_OK);   /* the preparation was kept */
    test_nmpc_get(&ws, u, x, NULL);
    CHECK(mrs_all_finite(N * MNU, u) && mrs_all_finite((N + 1) * MNX, x));
    CHECK_INT(test_nmpc_simulate(NULL, x0, u, 0.0, xn), MRS_OK);
    CHECK_INT(test_nmpc_shift(&ws), MRS_OK);
    CHECK_INT(test_nmpc_set_time(&ws, DT + 0.01), MRS_OK);
    d = 2.0;
    CHECK_INT(test_nmpc_set_row_distances(&ws, &d), MRS_OK);
    CHECK_NEAR(ws.row_scale[0], 0.25, 1e-15);
    CHECK_INT(test_nmpc_set_options(&ws, 3, 1e-6, 0), MRS_OK);
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    CHECK_INT(test_nmpc_iterate(&ws, x0), MRS_OK);
    CHECK_INT(test_nmpc_solve_to(&ws, x0, 0.0, 50, 1e-6), MRS_OK);
}

/* A model that blows up in the preparation: MRS_DIVERGED, the plan the feedback started from
 * (byte for byte), and the loop goes on with the sane model. */
static void test_diverged(void)
{
    static test_nmpc ws;
    const double x0[MNX] = {0.1, 0.4, 1.7, 0.6};
    double u0[N * MNU], x0plan[(N + 1) * MNX], u[N * MNU], x[(N + 1) * MNX];
    int l;
    GAP = -100.0;
    test_nmpc_init(&ws);
    CHECK_INT(test_nmpc_initialize(&ws, x0, 0.0), MRS_OK);
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    CHECK_INT(test_nmpc_feedback(&ws, x0), MRS_OK);
    CHECK_INT(test_nmpc_shift(&ws), MRS_OK);
    test_nmpc_get(&ws, u0, x0plan, NULL);
    BLOW = 1e3;
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    CHECK_INT(test_nmpc_feedback(&ws, x0plan), MRS_DIVERGED);
    test_nmpc_get(&ws, u, x, NULL);
    CHECK(memcmp(u, u0, sizeof(u)) == 0 && memcmp(x, x0plan, sizeof(x)) == 0);
    CHECK(mrs_all_finite(1, &ws.cost));
    for (l = 0; l < N * MNU; ++l) CHECK(u[l] >= u_min[l % MNU] && u[l] <= u_max[l % MNU]);
    CHECK_INT(test_nmpc_feedback(&ws, x0plan), MRS_NOT_PREPARED);
    BLOW = 1.0;
    CHECK_INT(test_nmpc_preparation(&ws), MRS_OK);
    CHECK_INT(test_nmpc_feedback(&ws, x0plan), MRS_OK);
    test_nmpc_get(&ws, u, x, NULL);
    CHECK(mrs_all_finite(N * MNU, u) && mrs_all_finite((N + 1) * MNX, x));
    /* the iterated mode from a blown-up model: the initial plan is what remains */
    BLOW = 1e3;
    CHECK_INT(test_nmpc_solve_to(&ws, x0, 0.0, 20, 1e-9), MRS_DIVERGED);
    test_nmpc_get(&ws, u, x, NULL);
    CHECK(mrs_all_finite(N * MNU, u) && mrs_all_finite((N + 1) * MNX, x));
    BLOW = 1.0;
    CHECK_INT(test_nmpc_solve_to(&ws, x0, 0.0, 50, 1e-9), MRS_OK);
}

int main(void)
{
    test_unconstrained();
    test_constrained();
    test_errors();
    test_diverged();
    return check_report(CONDENSE_NAME);
}
