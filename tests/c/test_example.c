/* The example program's C (c_runtime/mrs_example.inc) where it lives: compiled against a
 * stand-in station (tests/c/mrs_station.h, bodies below: it holds the true states and sends
 * fixed speeds) on a toy team, and checked against computations made here: the noise generator
 * (xoshiro256** seeded by splitmix64) against outputs of an independent implementation, the
 * normals' moments, numpy's percentile, the sensors' wrap by whole turns, the strict reading of
 * an input line, and the program's run and refusals of its command line. */
#include <string.h>

#include "check.h"
#include "mrs_station.h"

static int toy_measure(const double *x, double *y)
{
    y[0] = sqrt(x[0] * x[0] + x[1] * x[1]);
    y[1] = atan2(x[1], x[0]);
    return 0;
}

/* The spec's numbers, as a package's main.c gives them. */
#define EXAMPLE_NAME "toy"
#define EXAMPLE_NOISE_MAGIC "mrsgen-noise"
#define EXAMPLE_STEPS 20
#define EXAMPLE_DT 0.1
#define EXAMPLE_ESTIMATE MRS_ESTIMATE_EKF
#define EXAMPLE_HEADING 2
#define EXAMPLE_NPOS 2
static const double initial[] = { 1.0, 0.5, 0.0, -1.0, 1e-3, 3.0 };
static const double measurement_sigma[] = { 0.02, 0.02, 0.02, 0.02 };
static const double speed_sigma[] = { 0.01, 0.05, 0.01, 0.05 };
static const double observer_sigma[] = { 0.01, 0.05, 0.01, 0.05 };
static const int angle_row[] = { 0, 1, 0, 1 };
static const int position[] = { 0, 1 };
static const char *const robot_name[] = { "A", "B" };
static int (*const measure[])(const double *x, double *y) = { toy_measure, toy_measure };
static const double skip_limit_s = 5.0;
static const double pair_distance = 0.6;
static const double observer_distance = 0.5;

#define main example_main
#include "mrs_example.inc"
#undef main

/* ---- the stand-in station */

void mrs_station_init(mrs_station *st) { memset(st, 0, sizeof(*st)); }
int mrs_station_set_modes(mrs_station *st, int estimate, int control)
{
    st->estimate = estimate;
    return control == MRS_CONTROL_NMPC ? MRS_OK : MRS_BAD_ARGUMENT;
}
static void fixed_speeds(mrs_station *st, double *u)
{
    int i;
    for (i = 0; i < MNU; ++i) u[i] = i % 2 ? 0.1 : 0.2;
    ++st->steps;
}
int mrs_station_step(mrs_station *st, double t, const double *y, const int *y_valid, const double *u_odometry, const double *xi_odometry, const int *odometry_valid, double *u)
{
    (void)t, (void)y, (void)y_valid, (void)u_odometry, (void)xi_odometry, (void)odometry_valid;
    fixed_speeds(st, u);
    return MRS_OK;
}
int mrs_station_step_with_states(mrs_station *st, double t, const double *x, const double *P, double *u)
{
    (void)t, (void)P;
    memcpy(st->x, x, sizeof(st->x));
    fixed_speeds(st, u);
    return MRS_OK;
}
int mrs_station_estimate(mrs_station *st, const double *y, const int *y_valid, const double *u_odometry, const double *xi_odometry, const int *odometry_valid)
{
    (void)st, (void)y, (void)y_valid, (void)u_odometry, (void)xi_odometry, (void)odometry_valid;
    return MRS_OK;
}
int mrs_station_prepare(mrs_station *st) { ++st->prepares; return MRS_OK; }
void mrs_station_get_estimate(mrs_station const *st, double *x, double *P)
{
    (void)P;
    memcpy(x, st->x, sizeof(st->x));
}
int mrs_station_estimator_status(mrs_station const *st, int robot) { (void)st, (void)robot; return MRS_OK; }
int mrs_station_control_status(mrs_station const *st) { (void)st; return MRS_OK; }
int mrs_station_replans(mrs_station const *st) { (void)st; return 0; }
int mrs_station_control_failures(mrs_station const *st) { (void)st; return 0; }
int mrs_station_estimator_failures(mrs_station const *st) { (void)st; return 0; }
double mrs_station_step_time(mrs_station const *st) { (void)st; return 2e-6; }
double mrs_station_prepare_time(mrs_station const *st) { (void)st; return 1e-6; }
double mrs_station_estimator_time(mrs_station const *st, int robot) { (void)st, (void)robot; return 1e-6; }
double mrs_station_control_time(mrs_station const *st) { (void)st; return 1e-6; }
double mrs_station_nmpc_preparation_time(mrs_station const *st) { (void)st; return 1e-6; }
int mrs_station_lost(mrs_station const *st, int robot, int *lost, double *last_heard, double *changed_at, int *episodes)
{
    (void)st, (void)robot;
    *lost = *episodes = 0;
    *last_heard = *changed_at = 0.0;
    return MRS_OK;
}
mrs_nmpc *mrs_station_nmpc(mrs_station *st) { return &st->nmpc; }
int mrs_nmpc_relaxations(mrs_nmpc const *ws) { (void)ws; return 0; }
void mrs_nmpc_reference_at(mrs_nmpc const *ws, double t, double *xr, double *ur)
{
    (void)ws, (void)t, (void)ur;
    memcpy(xr, initial, sizeof(initial));
}
void mrs_nmpc_observer_speeds_at(mrs_nmpc const *ws, double t, double *xi)
{
    (void)ws, (void)t;
    xi[0] = xi[1] = 0.0;
}
int mrs_nmpc_simulate(mrs_nmpc const *ws, const double *x, const double *u, double t, double *xn)
{
    int i;
    (void)ws, (void)t;
    for (i = 0; i < M; ++i) {   /* the toy plant: the heading turns, the position moves along x */
        xn[i * NX] = x[i * NX] + DT * u[UO(i)];
        xn[i * NX + 1] = x[i * NX + 1];
        xn[i * NX + 2] = x[i * NX + 2] + DT * u[UO(i) + 1];
    }
    return MRS_OK;
}

/* ---- the checks */

static void test_generator(void)
{
    noise_source g;
    double sum = 0.0, squares = 0.0;
    int i, n = 20000;
    memset(&g, 0, sizeof(g));
    seed_noise(&g, 42);   /* an independent implementation's first outputs for seed 42 */
    CHECK(xoshiro256ss(&g) == 0x15780b2e0c2ec716ULL);
    CHECK(xoshiro256ss(&g) == 0x6104d9866d113a7eULL);
    CHECK(xoshiro256ss(&g) == 0xae17533239e499a1ULL);
    for (i = 0; i < n; ++i) {
        const double u = uniform(&g), z = normal(&g);
        CHECK(u > 0.0 && u <= 1.0);
        sum += z;
        squares += z * z;
    }
    CHECK_NEAR(sum / n, 0.0, 0.03);
    CHECK_NEAR(squares / n, 1.0, 0.05);
}

static void test_percentile(void)
{
    const double v[5] = { 0.1, 0.2, 0.3, 0.4, 0.5 };   /* numpy: 0.3, 0.46, 0.496 */
    CHECK_NEAR(percentile(v, 5, 50.0), 0.3, 1e-15);
    CHECK_NEAR(percentile(v, 5, 90.0), 0.46, 1e-15);
    CHECK_NEAR(percentile(v, 5, 99.0), 0.496, 1e-15);
    CHECK_NEAR(percentile(v, 1, 99.0), 0.1, 0.0);
}

static void test_sensors_wrap_by_whole_turns(void)
{
    const double x[MNX] = { -1.0, 1e-3, 0.0, 2.0, 0.0, 0.0 };   /* A nearly behind: bearing ~pi */
    const double n[M * NY] = { 0.0, 0.1, 0.0, 0.0 };
    double y[M * NY], clean[2];
    sense(x, n, y);
    toy_measure(x, clean);
    CHECK(y[1] == clean[1] + 0.1 - MRS_TWO_PI);   /* exact: a whole turn off */
    CHECK(y[1] > -MRS_PI && y[1] <= MRS_PI && y[3] == 0.0 && y[2] == 2.0);
}

static int line_reads(const char *text, enum value_kind kind, int n)
{
    text_line l;
    double v[4];
    int at = 0;
    l.path = "line";
    l.number = 1;
    l.at = 0;
    strcpy(l.text, text);
    return read_values(&l, "v", v, n, &at, n, kind) && line_end(&l, n);
}

static void test_a_line_is_read_strictly(void)
{
    CHECK(line_reads("1 2.5\t-3e2", FINITE_NUMBER, 3));
    CHECK(!line_reads("1 2 x", FINITE_NUMBER, 3));
    CHECK(!line_reads("1 2", FINITE_NUMBER, 3));          /* too few */
    CHECK(!line_reads("1 2 3 4", FINITE_NUMBER, 3));      /* too many */
    CHECK(!line_reads("1e999", ANY_NUMBER, 1));           /* beyond a double */
    CHECK(line_reads("nan", ANY_NUMBER, 1) && !line_reads("nan", FINITE_NUMBER, 1));
    CHECK(line_reads("0 1", FLAG, 2) && !line_reads("2", FLAG, 1));
}

static void test_the_program_runs_and_refuses_bad_options(void)
{
    char *truth[] = { "toy_example", "--truth", "--steps", "5", NULL };
    char *zero[] = { "toy_example", "--steps", "0", NULL };
    char *seed[] = { "toy_example", "--seed", "-1", NULL };
    char *silent[] = { "toy_example", "--silent", "C@1", NULL };
    CHECK_INT(example_main(4, truth), 0);
    CHECK_INT(example_main(3, zero), 2);
    CHECK_INT(example_main(3, seed), 2);
    CHECK_INT(example_main(3, silent), 2);   /* no robot C */
}

int main(void)
{
    test_generator();
    test_percentile();
    test_sensors_wrap_by_whole_turns();
    test_a_line_is_read_strictly();
    test_the_program_runs_and_refuses_bad_options();
    return check_report("test_example");
}
