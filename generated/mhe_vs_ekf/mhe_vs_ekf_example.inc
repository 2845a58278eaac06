/* The example program: a team on its own, the spec's whole closed loop (Algorithm 1) in C, with
 * the plant and the sensors simulated here and the package's station doing everything a robot
 * would. The package's main.c defines the spec's numbers and includes this file (below: what it
 * must define); the program is the same for every spec.
 *
 * Usage:
 *   ./mhe_vs_ekf_example [--mhe | --ekf | --truth] [--seed N] [--steps N] [--noise FILE] [--log FILE]
 *       --mhe, --ekf   each robot's estimator (default: the spec's, EXAMPLE_ESTIMATE)
 *       --truth        the true states fed back to the NMPC (no sensors, no estimators)
 *       --seed N       the sensors' noise from this program's generator, seeded with N (default 0)
 *       --steps N      samples 0..N only (1 <= N <= STEPS; default STEPS, the spec's duration)
 *       --noise FILE   the sensors' noise read from FILE instead (format below): with the noise
 *                      `mrsgen simulate` drew (mrsgen.loop.noise writes it), the run is Python's
 *       --log FILE     one line per sample: "k t x_true[M*NX] x_est[M*NX] u[M*NU]" (%.17g)
 *       --silent ROBOT@T   (repeatable) from T s on the robot answers nothing: no measurement, no
 *                      odometry, and it stands still (its link is gone); the station's lost-robot
 *                      policy reports it lost (mhe_vs_ekf_station_lost) and keeps clear of it
 *     It prints the timing table (median, p99 and max in ms over the samples, of each robot's
 *     estimator, the NMPC's feedback and preparation and the whole sample, measured inside C with
 *     mhe_vs_ekf_seconds) and the figures `mrsgen simulate` reports (tracking, estimation, closest
 *     distances). Exit status 0; 1 when a solver failed (an NMPC feedback, an estimator call, a
 *     preparation or the plant); 2 on a bad command line or input file (below).
 *   ./mhe_vs_ekf_example --replay FILE
 *     The station on recorded inputs: each line of FILE "t y[M*NY] y_valid[M] u_odometry[M*NU]
 *     xi_odometry[M*NXI]" after a first line "estimate mhe|ekf"; prints per sample the statuses
 *     (M estimators, control), the commands, the estimates and their covariances, as %.17g
 *     (exact round trip). A sample the station refuses (its step changes nothing: t not finite,
 *     too large or not after the last step's) prints nothing (a line on stderr says so) and its
 *     prepare is not called; the exit status is then 1, as for a failed step.
 *
 * Input files are read strictly, a line at a time: every line holds exactly its values,
 * separated by spaces or tabs; a value is a whole token strtod reads (a --noise value finite, a
 * y_valid 0 or 1; a --replay value may be nan or inf, what a recorder writes, but not out of a
 * double's range, like 1e999). Anything else stops the program before the line is used, with
 * one line "FILE:LINE:COLUMN: expected ..., found ..." and exit status 2. Option values are
 * checked too (--seed a whole number in [0, 2^64 - 1], --steps in [1, STEPS]): exit status 2.
 *
 * The loop, as `mrsgen simulate` runs it (plant "model"): samples k = 0..STEPS at t = k DT. The
 * sensors measure the true team: robot i's h(x_i) (its EKF's _measure: measure[i]) plus noise,
 * angles brought into (-pi, pi] by whole turns (mhe_vs_ekf_wrap_turns; loop/sensors.py does the same
 * arithmetic); from k = 1 on they report the odometry of the last
 * sample: the speeds applied plus noise, and the observer's speeds (mhe_vs_ekf_nmpc_observer_speeds_at)
 * plus a noise draw of each robot's own (row i of xi_odometry). The station's step gives the
 * commands, its prepare readies the next sample, the plant (the spec's discrete model,
 * mhe_vs_ekf_nmpc_simulate) moves the team; the last sample is only estimated.
 *
 * Noise: per sample and robot, in this order, NY measurement draws, then (k >= 1) NU speed and
 * NXI observer-speed draws, each sigma * z with z standard normal and the sigmas of the spec.
 * The generator: xoshiro256** (Blackman and Vigna, 2018) seeded by four outputs of splitmix64
 * from N; uniforms u = ((x >> 11) + 1) 2^-53 in (0, 1]; normals by Box-Muller in pairs
 * (sqrt(-2 ln u1) cos(2 pi u2), then the same with sin). It is not numpy's: a seed here and the
 * same seed in Python are different runs of the same statistics.
 * Noise file: a first line "EXAMPLE_NOISE_MAGIC EXAMPLE_NAME M NY NU NXI SAMPLES", then SAMPLES (at least
 * STEPS + 1) lines "k n_y[M*NY] n_u[M*NU] n_xi[M*NXI]" (robot-major; at k = 0 the odometry noise
 * is not used).
 *
 * On a bare-metal board (built with MHE_VS_EKF_EXAMPLE_BARE_METAL: `make TARGET=cortex-m7`) the
 * same program runs without a hosted C library: its output goes to board/'s console (semihosting),
 * formatted with board/board_format.c (the digits of glibc's printf), its command line is the
 * debugger's (QEMU: -append "--steps 100 --ekf"), its status the debugger's exit status; there are
 * no files, so no --noise, --log or --replay; and it prints the RAM it used. Its clock is the
 * board's (mhe_vs_ekf_timer.h: SysTick by default); under QEMU with -icount shift=0 the board's time
 * counts instructions, one a nanosecond: the table's milliseconds are millions of instructions.
 *
 * Plain C99: no heap, no VLAs, no globals but const tables; all the memory in one static struct.
 *
 * What main.c defines before it includes this file (problems/example.py gives the numbers):
 *   EXAMPLE_NAME, EXAMPLE_NOISE_MAGIC   the spec's name, a noise file's first word (strings)
 *   EXAMPLE_STEPS, EXAMPLE_DT            samples 0..STEPS of DT s (the spec's duration)
 *   EXAMPLE_ESTIMATE                     the spec's estimator (MHE_VS_EKF_ESTIMATE_MHE or _EKF)
 *   EXAMPLE_HEADING, EXAMPLE_NPOS        the state index of the heading, the positions' count
 *   initial[MNX]                         the team's initial states, robot-major
 *   measurement_sigma[M * NY], speed_sigma[MNU], observer_sigma[M * NXI], angle_row[M * NY]
 *                                        each robot's row: its own first, zeros after
 *   position[NPOS], robot_name[M]        the position's state indices, the robots' names
 *   measure[M]                           robot i's h(x_i) (its EKF's _measure)
 *   skip_limit_s, pair_distance, observer_distance   the figures' window and distances */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mhe_vs_ekf_linalg.h"   /* the angle wraps and MHE_VS_EKF_PI: the solvers' */
#include "mhe_vs_ekf_station.h"
#if !defined(EXAMPLE_NAME) || !defined(EXAMPLE_NOISE_MAGIC) || !defined(EXAMPLE_STEPS) \
    || !defined(EXAMPLE_DT) || !defined(EXAMPLE_ESTIMATE) || !defined(EXAMPLE_HEADING) \
    || !defined(EXAMPLE_NPOS)
#error "include mhe_vs_ekf_example.inc from the package's main.c, after the spec's numbers"
#endif
#if defined(MHE_VS_EKF_EXAMPLE_BARE_METAL)
#include "board/board.h"
#define HOSTED 0   /* no files: the noise from the generator, no log, no replay */
#else
#define HOSTED 1
#endif

#define M MHE_VS_EKF_STATION_M
#define NX MHE_VS_EKF_STATION_NX
#define NU MHE_VS_EKF_STATION_NU
#define NY MHE_VS_EKF_STATION_NY
#define NXI MHE_VS_EKF_STATION_NXI
#define MNX (M * NX)
#define MNU (M * NU)
#define NMPC_MNU MHE_VS_EKF_NMPC_MNU   /* the NMPC's team controls: each robot's own speeds */
#define NXR(i) MHE_VS_EKF_STATION_NXR(i)   /* robot i's own sizes (station.h) */
#define STATE_SLOT(i, l) MHE_VS_EKF_STATION_STATE_SLOT(i, l)
#define NUR(i) MHE_VS_EKF_STATION_NUR(i)
#define UO(i) MHE_VS_EKF_STATION_UO(i)
#define NYR(i) MHE_VS_EKF_STATION_NYR(i)
#define STEPS EXAMPLE_STEPS
#define DT EXAMPLE_DT
#define NPOS EXAMPLE_NPOS
#define HEADING EXAMPLE_HEADING
#define PI MHE_VS_EKF_PI
#define NT (M + 3)         /* timed parts: each robot's estimator, NMPC feedback, NMPC preparation, sample */

/* main.c's tables have the station's sizes (a negative array size stops the compiler). */
typedef char example_tables_fit[(sizeof(initial) == sizeof(double) * MNX
                                 && sizeof(measurement_sigma) == sizeof(double) * M * NY
                                 && sizeof(speed_sigma) == sizeof(double) * MNU
                                 && sizeof(observer_sigma) == sizeof(double) * M * NXI
                                 && sizeof(angle_row) == sizeof(int) * M * NY
                                 && sizeof(position) == sizeof(int) * NPOS
                                 && sizeof(robot_name) == sizeof(char *) * M
                                 && sizeof(measure) == sizeof(measure[0]) * M) ? 1 : -1];

/* ---- output: the C library's, or the board's console */

static void emit(int error, const char *format, va_list ap)
{
#if HOSTED
    vfprintf(error ? stderr : stdout, format, ap);
#else
    char line[512];
    (void)error;
    board_vformat(line, sizeof(line), format, ap);
    board_write(line);
#endif
}

static void say(const char *format, ...)
{
    va_list ap;
    va_start(ap, format);
    emit(0, format, ap);
    va_end(ap);
}

static void complain(const char *format, ...)
{
    va_list ap;
    va_start(ap, format);
    emit(1, format, ap);
    va_end(ap);
}

static void text(char *buffer, size_t size, const char *format, ...)
{
    va_list ap;
    va_start(ap, format);
#if HOSTED
    vsnprintf(buffer, size, format, ap);
#else
    board_vformat(buffer, size, format, ap);
#endif
    va_end(ap);
}

#if HOSTED
/* ---- input files, read strictly: a line at a time, each value where the format puts it */

#define REPLAY_VALUES (1 + M * NY + M + MNU + M * NXI)   /* a --replay line's values */
#define NOISE_VALUES (1 + M * NY + MNU + M * NXI)        /* a --noise line's values */
#define LINE_CHARS (64 * REPLAY_VALUES + 64)            /* the longest line read */

typedef struct {
    const char *path;
    int number;                 /* the line's number in its file, from 1 */
    int at, column;             /* the next character to read; the last word's column, from 1 */
    char text[LINE_CHARS + 1];
} text_line;

enum value_kind { ANY_NUMBER, FINITE_NUMBER, FLAG };

static int blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* One line of f into l, without its end: 1; 0 at the end of the file (l empty); -1 (said why)
 * for a line too long or holding a NUL character. */
static int read_line(FILE *f, text_line *l)
{
    int c, n = 0;
    ++l->number;
    l->at = 0;
    while ((c = getc(f)) != EOF && c != '\n') {
        if (c == '\0' || n == LINE_CHARS) {
            complain("%s:%d:%d: expected %s, found %s\n", l->path, l->number, n + 1,
                     c == '\0' ? "text" : "a shorter line", c == '\0' ? "a NUL character" : "more characters");
            return -1;
        }
        l->text[n++] = (char)c;
    }
    l->text[n] = '\0';
    return c != EOF || n > 0;
}

/* The line's next word (NUL-terminated in place), its column in l->column; NULL at the end of
 * the line (l->column then just past its last character). */
static char *next_word(text_line *l)
{
    char *w;
    while (blank(l->text[l->at])) ++l->at;
    l->column = l->at + 1;
    if (l->text[l->at] == '\0') return NULL;
    w = l->text + l->at;
    while (l->text[l->at] != '\0' && !blank(l->text[l->at])) ++l->at;
    if (l->text[l->at] != '\0') l->text[l->at++] = '\0';
    return w;
}

/* The one line of a refusal: where, what was expected, the word found (NULL: the line's end). */
static void refuse(const text_line *l, const char *expected, const char *word)
{
    if (word) complain("%s:%d:%d: expected %s, found '%.40s'\n", l->path, l->number, l->column, expected, word);
    else complain("%s:%d:%d: expected %s, found the end of the line\n", l->path, l->number, l->column, expected);
}

/* The line's next n values into v, the line's values *index + 1.. of count: a whole word strtod
 * reads, within a double's range (1e999 is not); FINITE_NUMBER: no NaN or infinity; FLAG: 0 or
 * 1. 0 when one is refused (said why). */
static int read_values(text_line *l, const char *field, double *v, int n, int *index, int count,
                       enum value_kind kind)
{
    int i;
    for (i = 0; i < n; ++i) {
        char expected[96], *end = NULL, *w = next_word(l);
        int ok = w != NULL, overflow = 0;
        ++*index;
        if (ok) {
            errno = 0;
            v[i] = strtod(w, &end);
            overflow = errno == ERANGE && isinf(v[i]);
            ok = end != w && *end == '\0' && !overflow && (kind == ANY_NUMBER || isfinite(v[i]))
                 && (kind != FLAG || v[i] == 0.0 || v[i] == 1.0);
        }
        if (!ok) {
            text(expected, sizeof(expected), "%s (%s, value %d of %d)",
                 kind == FLAG ? "0 or 1" : kind == FINITE_NUMBER ? "a finite number"
                 : overflow ? "a number within a double's range" : "a number", field, *index, count);
            refuse(l, expected, w);
            return 0;
        }
    }
    return 1;
}

/* Nothing left on the line after its count values; 0 (said why) otherwise. */
static int line_end(text_line *l, int count)
{
    char expected[64], *w = next_word(l);
    if (!w) return 1;
    text(expected, sizeof(expected), "the end of the line after its %d values", count);
    refuse(l, expected, w);
    return 0;
}

/* The next word of a first line: want itself, or (want NULL) a whole number in [lo, hi]. */
static int header_word(text_line *l, const char *want, long lo, long hi, const char *expected)
{
    char *end = NULL, *w = next_word(l);
    long v = 0;
    int ok = w != NULL;
    if (ok && want) ok = strcmp(w, want) == 0;
    else if (ok) {
        errno = 0;
        v = strtol(w, &end, 10);
        ok = w[0] >= '0' && w[0] <= '9' && *end == '\0' && errno == 0 && v >= lo && v <= hi;
    }
    if (!ok) refuse(l, expected, w);
    return ok;
}
#endif

/* ---- the noise: xoshiro256** seeded by splitmix64, normals by Box-Muller, or a file */

typedef struct {
    uint64_t s[4];
    int has_spare;
    double spare;
#if HOSTED
    FILE *file;            /* not NULL: the noise is read from it */
    const char *path;
    text_line line;
#endif
} noise_source;

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

static uint64_t xoshiro256ss(noise_source *g)
{
    const uint64_t result = rotl(g->s[1] * 5, 7) * 9, t = g->s[1] << 17;
    g->s[2] ^= g->s[0];
    g->s[3] ^= g->s[1];
    g->s[1] ^= g->s[2];
    g->s[0] ^= g->s[3];
    g->s[2] ^= t;
    g->s[3] = rotl(g->s[3], 45);
    return result;
}

static void seed_noise(noise_source *g, uint64_t seed)
{
    int i;
    for (i = 0; i < 4; ++i) g->s[i] = splitmix64(&seed);
    g->has_spare = 0;
}

static double uniform(noise_source *g)
{
    return (double)((xoshiro256ss(g) >> 11) + 1) * (1.0 / 9007199254740992.0);   /* (0, 1] */
}

static double normal(noise_source *g)
{
    double r, a;
    if (g->has_spare) {
        g->has_spare = 0;
        return g->spare;
    }
    r = sqrt(-2.0 * log(uniform(g)));
    a = 2.0 * PI * uniform(g);
    g->spare = r * sin(a);
    g->has_spare = 1;
    return r * cos(a);
}

#if HOSTED
/* The noise file's first line; 0 (said why) when it does not fit this package. */
static int open_noise(noise_source *g, const char *path)
{
    const long dims[4] = { M, NY, NU, NXI };
    char expected[160];
    int ok, d;
    g->path = g->line.path = path;
    g->line.number = 0;
    g->file = fopen(path, "r");
    if (!g->file) {
        complain("%s: cannot open\n", path);
        return 0;
    }
    text(expected, sizeof(expected), "a first line '" EXAMPLE_NOISE_MAGIC " " EXAMPLE_NAME " %d %d %d %d SAMPLES' with SAMPLES >= %d",
         M, NY, NU, NXI, STEPS + 1);
    ok = read_line(g->file, &g->line) >= 0 && header_word(&g->line, EXAMPLE_NOISE_MAGIC, 0, 0, expected)
         && header_word(&g->line, EXAMPLE_NAME, 0, 0, expected);
    for (d = 0; d < 4 && ok; ++d) ok = header_word(&g->line, NULL, dims[d], dims[d], expected);
    ok = ok && header_word(&g->line, NULL, STEPS + 1, 2147483647L, expected);
    if (ok && next_word(&g->line)) {
        refuse(&g->line, expected, g->line.text + g->line.column - 1);
        ok = 0;
    }
    if (!ok) {
        fclose(g->file);
        g->file = NULL;
    }
    return ok;
}
#endif

/* Sample k's noise: measurements (M x NY), speeds (M x NU), observer speeds (M x NXI). */
static int draw_noise(noise_source *g, int k, double *ny, double *nu, double *nxi)
{
    int i, j;
#if HOSTED
    if (g->file) {   /* the line "k n_y n_u n_xi" */
        double index;
        int got = read_line(g->file, &g->line), at = 0;
        if (got == 0) complain("%s:%d: expected sample %d's line, found the end of the file\n", g->path, g->line.number, k);
        if (got <= 0 || !read_values(&g->line, "k", &index, 1, &at, NOISE_VALUES, FINITE_NUMBER)) return 0;
        if (index != k) {
            char expected[48];
            text(expected, sizeof(expected), "the sample's number %d (k)", k);
            refuse(&g->line, expected, g->line.text + g->line.column - 1);
            return 0;
        }
        return read_values(&g->line, "n_y", ny, M * NY, &at, NOISE_VALUES, FINITE_NUMBER)
               && read_values(&g->line, "n_u", nu, MNU, &at, NOISE_VALUES, FINITE_NUMBER)
               && read_values(&g->line, "n_xi", nxi, M * NXI, &at, NOISE_VALUES, FINITE_NUMBER)
               && line_end(&g->line, NOISE_VALUES);
    }
#endif
    memset(ny, 0, sizeof(double) * M * NY);   /* a robot's row past its own sizes: nothing */
    memset(nu, 0, sizeof(double) * MNU);
    for (i = 0; i < M; ++i) {
        for (j = 0; j < NYR(i); ++j) ny[i * NY + j] = measurement_sigma[i * NY + j] * normal(g);
        for (j = 0; j < NUR(i); ++j) nu[i * NU + j] = k > 0 ? speed_sigma[i * NU + j] * normal(g) : 0.0;
        for (j = 0; j < NXI; ++j) nxi[i * NXI + j] = k > 0 ? observer_sigma[i * NXI + j] * normal(g) : 0.0;
    }
    return 1;
}

/* ---- the sensors and the figures */

/* What the observing robot measures of the true team x, with the noise n (robot i's own
 * measurements first in its row, zeros after). */
static void sense(const double *x, const double *n, double *y)
{
    int i, j;
    memset(y, 0, sizeof(double) * M * NY);
    for (i = 0; i < M; ++i) {
        double own[NX];
        for (j = 0; j < NXR(i); ++j) own[j] = x[i * NX + STATE_SLOT(i, j)];
        measure[i](own, y + i * NY);
        for (j = 0; j < NYR(i); ++j) {
            y[i * NY + j] += n[i * NY + j];
            if (angle_row[i * NY + j]) y[i * NY + j] = mhe_vs_ekf_wrap_turns(y[i * NY + j]);
        }
    }
}

static double wrapped_error(double a, double b)
{
    return fabs(mhe_vs_ekf_wrap_angle(a - b));
}

static double position_distance(const double *a, const double *b)
{
    double s = 0.0;
    int j;
    for (j = 0; j < NPOS; ++j) s += (a[position[j]] - b[position[j]]) * (a[position[j]] - b[position[j]]);
    return sqrt(s);
}

typedef struct {
    double skip_s, steady_s;                   /* estimation figures from skip_s, tracking from steady_s */
    double tracking[M], heading[M];            /* sums over the steady samples */
    double estimation[M], estimation_heading[M];   /* sums of squares after skip_s */
    int steady, late;
    double min_pair, min_observer;
} figures;

static void add_figures(figures *f, double t, const double *x, const double *xe, const double *xr)
{
    static const double origin[NX] = { 0.0 };
    int i, j;
    for (i = 0; i < M; ++i) {
        const double *xi = x + i * NX, *ei = xe + i * NX, *ri = xr + i * NX;
        double d;
        if (t >= f->steady_s) {
            f->tracking[i] += position_distance(xi, ri);
            f->heading[i] += wrapped_error(xi[HEADING], ri[HEADING]);
        }
        if (t >= f->skip_s) {
            d = position_distance(ei, xi);
            f->estimation[i] += d * d;
            d = wrapped_error(ei[HEADING], xi[HEADING]);
            f->estimation_heading[i] += d * d;
        }
        d = position_distance(xi, origin);
        if (d < f->min_observer) f->min_observer = d;
        for (j = i + 1; j < M; ++j) {
            d = position_distance(xi, x + j * NX);
            if (d < f->min_pair) f->min_pair = d;
        }
    }
    f->steady += t >= f->steady_s;
    f->late += t >= f->skip_s;
}

/* ---- the timing table */

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The p-th percentile of n sorted values, interpolated linearly (numpy's default). */
static double percentile(const double *v, int n, double p)
{
    const double at = p / 100.0 * (n - 1);
    const int lo = (int)at;
    return lo + 1 < n ? v[lo] + (v[lo + 1] - v[lo]) * (at - lo) : v[n - 1];
}

/* ---- the loop */

typedef struct {
    mhe_vs_ekf_station station;         /* every estimator and the NMPC */
    double times[NT][STEPS];           /* seconds per timed part and sample */
    double sorted[STEPS];
    double final_x[MNX];               /* the true team after the last sample */
    figures fig;
    int steps;                         /* samples 0..steps are run */
    double silent_from[M];             /* --silent: robot i answers nothing from this time on */
    int prepare_failures, plant_failed, samples;
} loop_memory;

#if HOSTED
static void write_log(FILE *log, int k, const double *x, const double *xe, const double *u)
{
    int i;
    if (!log) return;
    fprintf(log, "%d %.17g", k, k * DT);
    for (i = 0; i < MNX; ++i) fprintf(log, " %.17g", x[i]);
    for (i = 0; i < MNX; ++i) fprintf(log, " %.17g", xe[i]);
    for (i = 0; i < MNU; ++i) fprintf(log, " %.17g", u[i]);
    fprintf(log, "\n");
}
#else
#define write_log(log, k, x, xe, u) ((void)(log))   /* no files on a board */
#endif

/* Algorithm 1 for steps + 1 samples; returns 0, or 2 when the noise ran out. */
static int closed_loop(loop_memory *mem, int estimate, noise_source *noise, FILE *log)
{
    mhe_vs_ekf_station *st = &mem->station;
    mhe_vs_ekf_nmpc *nmpc = mhe_vs_ekf_station_nmpc(st);
    const int truth = estimate == MHE_VS_EKF_ESTIMATE_EXTERNAL;
    double x[MNX], xn[MNX], xe[MNX], xr[MNX], u[MNU], xi[NXI], xi_last[NXI];
    double y[M * NY], uo[MNU], xo[M * NXI], ny[M * NY], nu[MNU], nxi[M * NXI], un[NMPC_MNU];
    int i, j, k;
    memcpy(x, initial, sizeof(x));
    memset(u, 0, sizeof(u));
    memset(uo, 0, sizeof(uo));   /* no odometry at the first sample: the estimators start */
    memset(xo, 0, sizeof(xo));
    memset(xi_last, 0, sizeof(xi_last));
    mhe_vs_ekf_station_init(st);
    mhe_vs_ekf_station_set_modes(st, estimate, MHE_VS_EKF_CONTROL_NMPC);
    for (k = 0; k <= mem->steps; ++k) {
        const double t = k * DT;
        int heard[M];                  /* --silent: 0 from the robot's time on */
        for (i = 0; i < M; ++i) heard[i] = t < mem->silent_from[i];
        mhe_vs_ekf_nmpc_observer_speeds_at(nmpc, t, xi);
        if (!truth) {
            if (!draw_noise(noise, k, ny, nu, nxi)) return 2;
            sense(x, ny, y);
            for (i = 0; i < M && k > 0; ++i) {
                for (j = 0; j < NUR(i); ++j) uo[i * NU + j] = u[i * NU + j] + nu[i * NU + j];
                for (j = 0; j < NXI; ++j) xo[i * NXI + j] = xi_last[j] + nxi[i * NXI + j];
            }
        }
        if (k < mem->steps) {
            if (truth) mhe_vs_ekf_station_step_with_states(st, t, x, NULL, u);
            else mhe_vs_ekf_station_step(st, t, y, heard, uo, xo, heard, u);
        } else if (!truth) {
            mhe_vs_ekf_station_estimate(st, y, heard, uo, xo, heard);   /* the last sample: estimated only */
        }
        for (i = 0; i < M; ++i)   /* a silent robot stands still */
            if (!heard[i]) memset(u + i * NU, 0, sizeof(double) * NU);
        if (truth) memcpy(xe, x, sizeof(xe));
        else mhe_vs_ekf_station_get_estimate(st, xe, NULL);
        mhe_vs_ekf_nmpc_reference_at(nmpc, t, xr, NULL);
        add_figures(&mem->fig, t, x, xe, xr);
        if (k == mem->steps) memset(u, 0, sizeof(u));
        write_log(log, k, x, xe, u);
        if (k == mem->steps) break;
        mem->prepare_failures += mhe_vs_ekf_station_prepare(st) != MHE_VS_EKF_OK;
        for (i = 0; i < M; ++i) mem->times[i][k] = truth ? 0.0 : mhe_vs_ekf_station_estimator_time(st, i);
        mem->times[M][k] = mhe_vs_ekf_station_control_time(st);
        mem->times[M + 1][k] = mhe_vs_ekf_station_nmpc_preparation_time(st);
        mem->times[M + 2][k] = mhe_vs_ekf_station_step_time(st) + mhe_vs_ekf_station_prepare_time(st);
        mem->samples = k + 1;
        for (i = 0; i < M; ++i)   /* the commands as the NMPC's model takes them */
            for (j = 0; j < NUR(i); ++j) un[UO(i) + j] = u[i * NU + j];
        if (mhe_vs_ekf_nmpc_simulate(nmpc, x, un, t, xn) != MHE_VS_EKF_OK) {   /* the plant */
            mem->plant_failed = 1;
            break;
        }
        memcpy(x, xn, sizeof(x));
        memcpy(xi_last, xi, sizeof(xi));
    }
    memcpy(mem->final_x, x, sizeof(x));
    return 0;
}

static void print_timing(loop_memory *mem, int truth)
{
    int part, n = mem->samples;
    say("times per sample, measured inside C (mhe_vs_ekf_seconds), ms:\n");
    say("%-20s%10s%10s%10s\n", "part", "median", "p99", "max");
    for (part = truth ? M : 0; part < NT && n > 0; ++part) {
        char label[64];
        if (part < M) text(label, sizeof(label), "estimator %.40s", robot_name[part]);
        else strcpy(label, part == M ? "NMPC feedback" : part == M + 1 ? "NMPC preparation" : "total sample");
        memcpy(mem->sorted, mem->times[part], sizeof(double) * (size_t)n);
        qsort(mem->sorted, (size_t)n, sizeof(double), by_value);
        say("%-20s%10.4f%10.4f%10.4f\n", label, 1e3 * percentile(mem->sorted, n, 50.0),
            1e3 * percentile(mem->sorted, n, 99.0), 1e3 * mem->sorted[n - 1]);
    }
}

static void print_values(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) say(" %.17g", v[i]);
}

static void print_figures(const loop_memory *mem, int truth)
{
    const figures *f = &mem->fig;
    int i;
    say("figures (as mrsgen simulate): tracking over t >= %.6g s, estimation over t >= %.6g s\n",
        f->steady_s, f->skip_s);
    say("%-12s%14s%14s%14s%14s\n", "robot", "tracking_m", "heading_rad", "est_rmse_m", "est_rmse_rad");
    for (i = 0; i < M; ++i) {
        say("%-12.12s%14.6f%14.6f", robot_name[i], f->tracking[i] / f->steady, f->heading[i] / f->steady);
        if (truth) say("%14s%14s\n", "-", "-");
        else say("%14.6f%14.6f\n", sqrt(f->estimation[i] / f->late), sqrt(f->estimation_heading[i] / f->late));
    }
    if (M > 1) say("min pair distance %.6f m (2 rc = %.6g m)\n", f->min_pair, pair_distance);
    say("min observer distance %.6f m (rc + rp = %.6g m)\n", f->min_observer, observer_distance);
    say("final true states:");
    print_values(mem->final_x, MNX);
    say("\n");
}

static int run(loop_memory *m, int estimate, noise_source *noise, FILE *log, const char *noise_name)
{
    int failures, status, i;
    const int truth = estimate == MHE_VS_EKF_ESTIMATE_EXTERNAL;
    const double end = m->steps * DT;
    memset(&m->fig, 0, sizeof(m->fig));
    m->fig.skip_s = end / 2 < skip_limit_s ? end / 2 : skip_limit_s;   /* as mrsgen.study.metrics */
    m->fig.steady_s = end * 2 / 3;                                      /* the last third */
    m->fig.min_pair = m->fig.min_observer = HUGE_VAL;
    m->prepare_failures = m->plant_failed = m->samples = 0;
    status = closed_loop(m, estimate, noise, log);
    if (status != 0) return status;
    say(EXAMPLE_NAME ": closed loop of %d samples of %g s (%g s), estimator %s, noise %s\n",
        m->samples, DT, m->samples * DT,
        truth ? "none (true states)" : estimate == MHE_VS_EKF_ESTIMATE_MHE ? "mhe" : "ekf", noise_name);
    print_timing(m, truth);
    print_figures(m, truth);
    failures = mhe_vs_ekf_station_control_failures(&m->station) + mhe_vs_ekf_station_estimator_failures(&m->station)
               + m->prepare_failures + m->plant_failed;
    say("solver failures %d, estimator failures %d, failed preparations %d, plant %s; replans %d, "
        "constraint relaxations %d\n",
        mhe_vs_ekf_station_control_failures(&m->station), mhe_vs_ekf_station_estimator_failures(&m->station),
        m->prepare_failures, m->plant_failed ? "failed" : "ok", mhe_vs_ekf_station_replans(&m->station),
        mhe_vs_ekf_nmpc_relaxations(mhe_vs_ekf_station_nmpc(&m->station)));
#if !HOSTED
    say("board: RAM %lu bytes static (.data + .bss: the station %lu), stack %lu of %lu bytes used\n",
        (unsigned long)board_static_bytes(), (unsigned long)sizeof(m->station),
        (unsigned long)board_stack_used(), (unsigned long)board_stack_size());
#endif
    for (i = 0; i < M; ++i) {   /* --silent: what the station made of it */
        int lost = 0, episodes = 0;
        double heard = 0.0, since = 0.0;
        mhe_vs_ekf_station_lost(&m->station, i, &lost, &heard, &since, &episodes);
        if (episodes) say("robot %s lost %d time(s), last heard %.6g s, %s %.6g s\n", robot_name[i],
                          episodes, heard, lost ? "lost since" : "found at", since);
    }
    say("status: %s\n", failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}

#if HOSTED
/* ---- the station on recorded inputs */

/* One sample line "t y y_valid u_odometry xi_odometry" of a replay; 0 (said why) when it is not. */
static int read_sample(text_line *l, double *t, double *y, double *valid, double *uo, double *xo)
{
    int at = 0;
    return read_values(l, "t", t, 1, &at, REPLAY_VALUES, ANY_NUMBER)
           && read_values(l, "y", y, M * NY, &at, REPLAY_VALUES, ANY_NUMBER)
           && read_values(l, "y_valid", valid, M, &at, REPLAY_VALUES, FLAG)
           && read_values(l, "u_odometry", uo, MNU, &at, REPLAY_VALUES, ANY_NUMBER)
           && read_values(l, "xi_odometry", xo, M * NXI, &at, REPLAY_VALUES, ANY_NUMBER)
           && line_end(l, REPLAY_VALUES);
}

static int replay(mhe_vs_ekf_station *station, const char *path)
{
    static const char first[] = "a first line 'estimate mhe' or 'estimate ekf'";
    double t, y[M * NY], valid[M], uo[MNU], xo[M * NXI], u[MNU], x[MNX], P[MNX * NX];
    int flags[M], i, status, got, mhe = 0, failed = 0;
    char *kind;
    text_line line;
    FILE *f = fopen(path, "r");
    if (!f) {
        complain("%s: cannot open\n", path);
        return 2;
    }
    line.path = path;
    line.number = 0;
    got = read_line(f, &line) >= 0 && header_word(&line, "estimate", 0, 0, first);
    if (got) {
        kind = next_word(&line);
        mhe = kind && strcmp(kind, "mhe") == 0;
        got = mhe || (kind && strcmp(kind, "ekf") == 0);
        if (!got) refuse(&line, first, kind);
    }
    if (got && (kind = next_word(&line)) != NULL) {
        refuse(&line, first, kind);
        got = 0;
    }
    if (!got) {
        fclose(f);
        return 2;
    }
    mhe_vs_ekf_station_init(station);
    mhe_vs_ekf_station_set_modes(station, mhe ? MHE_VS_EKF_ESTIMATE_MHE : MHE_VS_EKF_ESTIMATE_EKF, MHE_VS_EKF_CONTROL_NMPC);
    while ((got = read_line(f, &line)) > 0) {
        if (!read_sample(&line, &t, y, valid, uo, xo)) break;
        for (i = 0; i < M; ++i) flags[i] = valid[i] != 0.0;
        for (i = 0; i < MNU; ++i) u[i] = NAN;
        status = mhe_vs_ekf_station_step(station, t, y, flags, uo, xo, NULL, u);
        failed |= !MHE_VS_EKF_SUCCEEDED(status);
        if (isnan(u[0])) {   /* u unwritten: the step was refused and changed nothing (station.h) */
            complain("%s:%d: the station refused the sample (%s): nothing printed for it\n", path,
                     line.number, mhe_vs_ekf_status_string(status));
            continue;
        }
        mhe_vs_ekf_station_get_estimate(station, x, P);
        for (i = 0; i < M; ++i) say("%d ", mhe_vs_ekf_station_estimator_status(station, i));
        say("%d", mhe_vs_ekf_station_control_status(station));
        print_values(u, MNU);
        print_values(x, MNX);
        print_values(P, MNX * NX);
        say("\n");
        mhe_vs_ekf_station_prepare(station);
    }
    fclose(f);
    return got != 0 ? 2 : failed;
}
#endif

static int usage(const char *program)
{
#if HOSTED
    complain("usage: %s [--mhe | --ekf | --truth] [--seed N] [--steps N] [--noise FILE] [--log FILE]\n"
             "       [--silent ROBOT@T]...\n       %s --replay FILE\n", program, program);
#else
    complain("usage: %s [--mhe | --ekf | --truth] [--seed N] [--steps N] [--silent ROBOT@T]...   (no files on a board)\n", program);
#endif
    return 2;
}

/* A whole number in [lo, hi] from an option's text (digits only: no sign; one that overflows
 * is refused, not saturated); 0 when it is not one (said why). */
static int whole_number(const char *text, unsigned long long lo, unsigned long long hi,
                        unsigned long long *value)
{
    char *end = NULL;
    int ok = text[0] >= '0' && text[0] <= '9';
    if (ok) {
        errno = 0;
        *value = strtoull(text, &end, 10);
        ok = *end == '\0' && errno == 0 && *value >= lo && *value <= hi;
    }
    if (!ok) complain("expected a whole number in [%llu, %llu], found '%.40s'\n", lo, hi, text);
    return ok;
}

/* --silent ROBOT@T: the robot's silence from T s on (digits, an optional fraction: no strtod,
 * which would bring newlib's malloc onto a board); 0 when the text is not one. */
static int silence(const char *text, double *silent_from)
{
    const char *at = strchr(text, '@'), *c;
    double t = 0.0, scale = 0.0;
    int i, digits = 0;
    if (!at) return 0;
    for (c = at + 1; *c; ++c) {
        if (*c == '.' && scale == 0.0) scale = 1.0;
        else if (*c >= '0' && *c <= '9') {
            if (scale > 0.0) t += (*c - '0') * (scale /= 10.0);
            else t = 10.0 * t + (*c - '0');
            ++digits;
        } else return 0;
    }
    if (!digits) return 0;
    for (i = 0; i < M; ++i) {
        if (strlen(robot_name[i]) == (size_t)(at - text) && strncmp(robot_name[i], text, (size_t)(at - text)) == 0) {
            silent_from[i] = t;
            return 1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    static loop_memory mem;   /* all the memory (large): static storage, not the stack */
    noise_source noise;
    unsigned long long seed = 0, steps = STEPS;
    int estimate = EXAMPLE_ESTIMATE, a, status;
    char noise_name[96];
    FILE *log = NULL;
#if HOSTED
    const char *noise_path = NULL, *log_path = NULL;
    if (argc == 3 && strcmp(argv[1], "--replay") == 0) return replay(&mem.station, argv[2]);
#endif
    for (a = 0; a < M; ++a) mem.silent_from[a] = HUGE_VAL;
    for (a = 1; a < argc; ++a) {
        if (strcmp(argv[a], "--silent") == 0 && a + 1 < argc) {
            if (!silence(argv[++a], mem.silent_from)) return usage(argv[0]);
        } else if (strcmp(argv[a], "--mhe") == 0) estimate = MHE_VS_EKF_ESTIMATE_MHE;
        else if (strcmp(argv[a], "--ekf") == 0) estimate = MHE_VS_EKF_ESTIMATE_EKF;
        else if (strcmp(argv[a], "--truth") == 0) estimate = MHE_VS_EKF_ESTIMATE_EXTERNAL;
        else if (strcmp(argv[a], "--seed") == 0 && a + 1 < argc) {
            if (!whole_number(argv[++a], 0, ~0ULL, &seed)) return usage(argv[0]);
        } else if (strcmp(argv[a], "--steps") == 0 && a + 1 < argc) {
            if (!whole_number(argv[++a], 1, STEPS, &steps)) return usage(argv[0]);
        }
#if HOSTED
        else if (strcmp(argv[a], "--noise") == 0 && a + 1 < argc) noise_path = argv[++a];
        else if (strcmp(argv[a], "--log") == 0 && a + 1 < argc) log_path = argv[++a];
#endif
        else return usage(argv[0]);
    }
    mem.steps = (int)steps;
    memset(&noise, 0, sizeof(noise));
    seed_noise(&noise, (uint64_t)seed);
    text(noise_name, sizeof(noise_name), "seed %llu (xoshiro256**)", seed);
#if HOSTED
    if (noise_path) {
        if (!open_noise(&noise, noise_path)) return 2;
        text(noise_name, sizeof(noise_name), "from %.80s", noise_path);
    }
    if (log_path && !(log = fopen(log_path, "w"))) {
        complain("%s: cannot write\n", log_path);
        if (noise.file) fclose(noise.file);
        return 2;
    }
#endif
    status = run(&mem, estimate, &noise, log, noise_name);
#if HOSTED
    if (noise.file) fclose(noise.file);
    if (log) fclose(log);
#endif
    return status;
}
