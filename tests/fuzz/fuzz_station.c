/* Fuzz target: a team station fed a hostile call sequence, then valid data.
 *
 * Built against one generated package (fuzz_target.h): -DSOLVER=paper_sim_station
 * -DSOLVER_UP=PAPER_SIM_STATION -DRT_UP=PAPER_SIM -include paper_sim_station.h. Asserts (abort,
 * which libFuzzer and the driver report): a step that returns OK or CAPPED never gives a
 * non-finite or absurd command or estimate, and after any sequence the station recovers on
 * valid data (every robot steadily measured, its odometry zero) without re-initialisation. */
#include "fuzz_target.h"

enum { M = DIM(M), NX = DIM(NX), NU = DIM(NU), NY = DIM(NY), NXI = DIM(NXI), NCS = DIM(NCS) };

/* commands and estimates within these are sane: the limits and the sensor's range are far
 * inside, and a heading cannot turn 1e3 rad in the at most 64 + 40 samples of an input (the
 * odometry's wz box times dt is a few rad a sample at most) */
#define MAX_COMMAND 1e3
#define MAX_STATE 1e3

static void check_outputs(WORKSPACE *st, const double *u)
{
    double x[M * NX], P[M * NX * NX];
    int i;
    FN(get_estimate)(st, x, P);
    TRACE("    outputs");
    TRACE_VEC("u", u, M * NU);
    TRACE_VEC("x", x, M * NX);
    TRACE("\n");
    for (i = 0; i < M * NU; ++i) check(isfinite(u[i]) && fabs(u[i]) <= MAX_COMMAND, "command");
    for (i = 0; i < M * NX; ++i) check(isfinite(x[i]) && fabs(x[i]) <= MAX_STATE, "estimate");
}

/* A plausible measurement: every robot at 2 m, bearing and elevation small. */
static void plausible(double *y)
{
    int i, j;
    for (i = 0; i < M; ++i) {
        for (j = 0; j < NY; ++j) y[i * NY + j] = j == 0 ? 2.0 + 0.5 * i : 0.2 + 0.1 * i;
    }
}

static double t_now;   /* the last step's time the station took */

/* Whether a step at t that returned status took its time: the header refuses (nothing changed)
 * a t not finite, beyond the NMPC's time box or not after the last step's, NULL pointers and
 * the wrong mode; any other status is a step taken. */
static int took_time(double t, int status)
{
    return isfinite(t) && fabs(t) <= RT(NMPC_MAX_TIME) && t > t_now && status != STATUS(NULL_ARGUMENT) &&
           status != STATUS(BAD_ARGUMENT);
}

/* The next sample's time: 0.1 s on, or the next double when 0.1 is lost in t's digits (a
 * station's time only goes forward). */
static double later(double t)
{
    return t + 0.1 > t ? t + 0.1 : nextafter(t, INFINITY);
}

static int hostile_step(WORKSPACE *st, fuzz_input *in)
{
    double y[M * NY], y0[M * NY], uo[M * NU], xi[M * NXI], u[M * NU], zero[M * NU + M * NXI];
    int valid[M], odometry[M], i, status;
    const double t = fuzz_double(in, t_now + 0.1);
    const uint8_t nulls = fuzz_byte(in);
    memset(zero, 0, sizeof(zero));
    plausible(y0);
    fuzz_doubles(in, y, y0, M * NY);
    fuzz_doubles(in, uo, zero, M * NU);
    fuzz_doubles(in, xi, zero, M * NXI);
    for (i = 0; i < M; ++i) {
        valid[i] = fuzz_byte(in) % 4 != 0;
        odometry[i] = fuzz_byte(in) % 4 != 0;
    }
    /* nulls: bit 0 y, 1 y_valid, 2 u_odometry, 3 xi_odometry, 4 odometry_valid, 5 u (refused) */
    TRACE("%s(t=%.17g", nulls >= 224 ? "estimate" : "step", t);
    TRACE_VEC("y", nulls & 1 ? NULL : y, M * NY);
    TRACE_VEC("u_odometry", nulls & 4 ? NULL : uo, M * NU);
    TRACE_VEC("xi_odometry", nulls & 8 ? NULL : xi, M * NXI);
    TRACE(" y_valid/odometry_valid=%s%s", nulls & 2 ? "NULL" : "", nulls & 16 ? "NULL " : "");
    for (i = 0; i < M; ++i) TRACE("%d%d ", valid[i], odometry[i]);
    if (nulls >= 224) {
        status = FN(estimate)(st, nulls & 1 ? NULL : y, nulls & 2 ? NULL : valid, nulls & 4 ? NULL : uo,
                              nulls & 8 ? NULL : xi, nulls & 16 ? NULL : odometry);
        TRACE(") -> %d\n", status);
        return status;
    }
    status = FN(step)(st, t, nulls & 1 ? NULL : y, nulls & 2 ? NULL : valid, nulls & 4 ? NULL : uo,
                      nulls & 8 ? NULL : xi, nulls & 16 ? NULL : odometry,
                      (nulls & 63) == 32 ? NULL : u);
    TRACE("%s) -> %d\n", (nulls & 63) == 32 ? " u=NULL" : "", status);
    if ((nulls & 63) == 32) {
        check_status(status == STATUS(NULL_ARGUMENT), "step with u NULL", status);
        return status;
    }
    if (took_time(t, status)) t_now = t;
    if (SUCCEEDED(status)) check_outputs(st, u);
    return status;
}

/* External states (refused in the other modes). */
static int hostile_step_with_states(WORKSPACE *st, fuzz_input *in)
{
    double x[M * NX], x0[M * NX], P[M * NX * NX], sigma[NX], u[M * NU];
    const double t = fuzz_double(in, t_now + 0.1);
    int i, status;
    const double *Pp = fuzz_byte(in) % 4 == 0 ? NULL : P;
    for (i = 0; i < M * NX; ++i) x0[i] = (i % NX) == 0 ? 2.0 + 0.5 * (i / NX) : 0.1;
    for (i = 0; i < NX; ++i) sigma[i] = 0.1;
    fuzz_doubles(in, x, x0, M * NX);
    for (i = 0; i < M; ++i) fuzz_covariance(in, P + i * NX * NX, sigma, NX);
    TRACE("step_with_states(t=%.17g", t);
    TRACE_VEC("x", x, M * NX);
    TRACE_VEC("P", Pp, M * NX * NX);
    status = FN(step_with_states)(st, t, x, Pp, u);
    TRACE(") -> %d\n", status);
    if (took_time(t, status)) t_now = t;
    if (SUCCEEDED(status)) {
        for (i = 0; i < M * NU; ++i) check(isfinite(u[i]) && fabs(u[i]) <= MAX_COMMAND, "command (external)");
    }
    return status;
}

static void recovery(WORKSPACE *st)
{
    double y[M * NY], zero[M * NU + M * NXI], u[M * NU];
    int k, status = -1, prepared = -1;
    memset(zero, 0, sizeof(zero));
    plausible(y);
    for (k = 0; k < 40; ++k) {
        t_now = later(t_now);
        status = FN(step)(st, t_now, y, NULL, zero, zero, NULL, u);
        prepared = FN(prepare)(st);
    }
    TRACE("recovery: last step(t=%.17g) -> %d, prepare -> %d\n", t_now, status, prepared);
    check_status(SUCCEEDED(status), "no recovery on valid data", status);
    check_outputs(st, u);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static WORKSPACE st;
    fuzz_input in = {data, size, 0};
    int calls = 0, status;
    FN(init)(&st);
    t_now = 0.0;
    TRACE("--- %s: init\n", FUZZ_NAME);
    while (fuzz_more(&in) && calls++ < 64) {
        switch (fuzz_byte(&in) % 6) {
        case 0:
        case 1: hostile_step(&st, &in); break;
        case 2:
            status = FN(prepare)(&st);
            TRACE("prepare -> %d\n", status);
            break;
        case 3: {
            double odo[NU + NXI], meas[NY], one[NU + NXI + NY];
            const double *o, *m;
            int i, robot;
            for (i = 0; i < NU + NXI + NY; ++i) one[i] = 0.05;
            o = fuzz_vector_or_null(&in, odo, one, NU + NXI);
            m = fuzz_vector_or_null(&in, meas, one, NY);
            robot = (int)(fuzz_byte(&in) % (M + 2)) - 1;
            status = FN(set_noise)(&st, robot, o, m);
            TRACE("set_noise(robot=%d", robot);
            TRACE_VEC("odometry_sigma", o, NU + NXI);
            TRACE_VEC("measurement_sigma", m, NY);
            TRACE(") -> %d\n", status);
            break;
        }
        case 4: hostile_step_with_states(&st, &in); break;
        default: {   /* modes, some of them not modes at all */
            const int estimate = (int)(fuzz_byte(&in) % 5) - 1, control = (int)(fuzz_byte(&in) % 3) - 1;
            status = FN(set_modes)(&st, estimate, control);
            TRACE("set_modes(%d, %d) -> %d\n", estimate, control, status);
            break;
        }
        }
    }
    status = FN(set_modes)(&st, RT(ESTIMATE_MHE), RT(CONTROL_NMPC));
    TRACE("set_modes(MHE, NMPC) -> %d\n", status);
    check_status(status == STATUS(OK), "set_modes(MHE, NMPC)", status);
    recovery(&st);
    return 0;
}
