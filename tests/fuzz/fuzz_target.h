/* What every fuzz target shares: the names of one generated solver, the checks that abort, and
 * an optional trace of the calls (a finding's reproducer).
 *
 * A target is built against one solver of one generated package:
 *     cc -DSOLVER=paper_sim_R1_mhe -DSOLVER_UP=PAPER_SIM_R1_MHE -DRT_UP=PAPER_SIM \
 *        -include paper_sim_R1_mhe.h -I<package> -I tests/fuzz tests/fuzz/fuzz_mhe.c <package sources>
 * SOLVER is the solver's prefix (also its workspace type), SOLVER_UP its macros' prefix, RT_UP
 * the package's (statuses, modes). Then
 *     FN(init)        paper_sim_R1_mhe_init
 *     DIM(NX)         PAPER_SIM_R1_MHE_NX
 *     STATUS(OK)      PAPER_SIM_OK          (RT(ESTIMATE_MHE): any other package-wide name)
 *     FUZZ_FUNCTIONS  "paper_sim_R1_mhe_functions.h" (the spec's boxes and limits, as data)
 *
 * check(ok, what) aborts with what (libFuzzer and the gcc driver report an abort). With
 * FUZZ_TRACE=1 in the environment, TRACE(...) prints every call and its arguments to stderr:
 * run the target on one crash input to read the call sequence that failed. */
#ifndef FUZZ_TARGET_H
#define FUZZ_TARGET_H

#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "fuzz_input.h"

#if !defined(SOLVER) || !defined(SOLVER_UP) || !defined(RT_UP)
#error "build with -DSOLVER=<prefix> -DSOLVER_UP=<PREFIX> -DRT_UP=<PACKAGE> -include <prefix>.h"
#endif

#define FUZZ_CAT_(a, b) a##b
#define FUZZ_CAT(a, b) FUZZ_CAT_(a, b)
#define FUZZ_STR_(x) #x
#define FUZZ_STR(x) FUZZ_STR_(x)

#define FN(name) FUZZ_CAT(SOLVER, FUZZ_CAT(_, name))
#define DIM(name) FUZZ_CAT(SOLVER_UP, FUZZ_CAT(_, name))
#define STATUS(name) FUZZ_CAT(RT_UP, FUZZ_CAT(_, name))
#define RT(name) FUZZ_CAT(RT_UP, FUZZ_CAT(_, name))
#define SUCCEEDED(status) STATUS(SUCCEEDED)(status)
#define WORKSPACE SOLVER
#define FUZZ_NAME FUZZ_STR(SOLVER)
#define FUZZ_FUNCTIONS FUZZ_STR(FUZZ_CAT(SOLVER, _functions.h))

static int fuzz_tracing = -1;

static int fuzz_trace_on(void)
{
    if (fuzz_tracing < 0) {
        const char *v = getenv("FUZZ_TRACE");
        fuzz_tracing = v && *v && *v != '0';
    }
    return fuzz_tracing;
}

static void fuzz_trace(const char *format, ...)
{
    va_list args;
    if (!fuzz_trace_on()) return;
    va_start(args, format);
    vfprintf(stderr, format, args);
    va_end(args);
}

/* "name=[v0, v1, ...]" (NULL: "name=NULL"), %.17g: the values reproduce exactly. */
static void fuzz_trace_vec(const char *name, const double *v, int n)
{
    int i;
    if (!fuzz_trace_on()) return;
    if (!v) {
        fprintf(stderr, " %s=NULL", name);
        return;
    }
    fprintf(stderr, " %s=[", name);
    for (i = 0; i < n; ++i) fprintf(stderr, i ? ", %.17g" : "%.17g", v[i]);
    fprintf(stderr, "]");
}

#define TRACE fuzz_trace
#define TRACE_VEC fuzz_trace_vec

static void check(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "fuzz %s: %s\n", FUZZ_NAME, what);
        abort();
    }
}

/* check() with the offending status in the message. */
static void check_status(int ok, const char *what, int status)
{
    if (!ok) {
        fprintf(stderr, "fuzz %s: %s (status %d)\n", FUZZ_NAME, what, status);
        abort();
    }
}

/* An int argument: mostly in [lo, hi], else a hostile one (around `limit`, the documented
 * maximum, zero, negative, INT_MIN, INT_MAX). */
static int fuzz_int(fuzz_input *in, int lo, int hi, int limit)
{
    const uint8_t b = fuzz_byte(in);
    if (b < 48) {
        const int hostile[] = {INT_MIN, -1, 0, 1, 2, limit - 1, limit, limit + 1, INT_MAX,
                               INT_MAX - 1, -limit, 2 * limit, 1000000, 1000001, INT_MIN + 1, 3};
        return hostile[b % (sizeof(hostile) / sizeof(hostile[0]))];
    }
    return lo + (int)((unsigned)b % (unsigned)(hi - lo + 1));
}

/* A vector near `plausible`, or NULL (about one time in 16). */
static const double *fuzz_vector_or_null(fuzz_input *in, double *v, const double *plausible, int n)
{
    if (fuzz_byte(in) % 16 == 0) return NULL;
    fuzz_doubles(in, v, plausible, n);
    return v;
}

/* A covariance (n x n, row-major): a plausible diagonal (sigma^2) scaled, one hostile entry,
 * a non-symmetric one or an indefinite one, as the input says. */
static void fuzz_covariance(fuzz_input *in, double *P, const double *sigma, int n)
{
    const uint8_t kind = fuzz_byte(in) % 8;
    int i, j;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) P[i * n + j] = i == j ? sigma[i] * sigma[i] : 0.0;
    }
    switch (kind) {
    case 0:   /* every diagonal entry hostile */
        for (i = 0; i < n; ++i) P[i * n + i] = fuzz_double(in, P[i * n + i]);
        break;
    case 1: { /* one symmetric off-diagonal pair */
        const int a = fuzz_byte(in) % n, b = fuzz_byte(in) % n;
        const double v = fuzz_double(in, 0.5 * sigma[a] * sigma[b]);
        P[a * n + b] = v;
        P[b * n + a] = v;
        break;
    }
    case 2: { /* one entry, not mirrored */
        const int a = fuzz_byte(in) % n, b = fuzz_byte(in) % n;
        P[a * n + b] = fuzz_double(in, P[a * n + b] + 1e-3);
        break;
    }
    case 3: { /* all scaled by one factor (huge, tiny, denormal, negative) */
        const double s = fuzz_double(in, 1.0);
        for (i = 0; i < n * n; ++i) P[i] *= s;
        break;
    }
    case 4:   /* raw entries, kept symmetric */
        for (i = 0; i < n; ++i) {
            for (j = 0; j <= i; ++j) {
                const double v = fuzz_double(in, P[i * n + j]);
                P[i * n + j] = v;
                P[j * n + i] = v;
            }
        }
        break;
    default:  /* the plausible one */
        break;
    }
}

/* 1 when x (n) is finite with |x[i]| <= box[i]. */
static int fuzz_in_box(const double *x, const double *box, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(x[i]) || !(fabs(x[i]) <= box[i])) return 0;
    }
    return 1;
}

/* 1 when P (n x n) is finite with a non-negative diagonal. */
static int fuzz_covariance_sane(const double *P, int n)
{
    int i;
    if (!fuzz_all_finite(P, n * n)) return 0;
    for (i = 0; i < n; ++i) {
        if (!(P[i * n + i] >= 0.0)) return 0;
    }
    return 1;
}

#endif
