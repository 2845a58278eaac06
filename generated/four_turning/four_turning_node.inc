/* The station node: a package's station as a program on a DDS network, with ROS 2's topics
 * (Eclipse Cyclone DDS's C library: Debian's cyclonedds-dev and cyclonedds-tools, the version
 * ROS 2's rmw_cyclonedds uses). The package's node/node.c defines the spec's numbers and
 * includes this file (below: what it must define); the program is the same for every spec. The
 * message types are the package's node/ros2_msgs.idl, compiled by Cyclone's idlc (ros2_msgs.h).
 * The package's CMake builds it as four_turning_node when find_package(CycloneDDS) finds the library.
 *
 * Usage:
 *   ./four_turning_node [--mhe | --ekf] [--domain N] [--speed X] [--window F] [--lost-after N]
 *                 [--steps N] [--end T] [--priority P] [--handshake] [--record FILE]
 *       --mhe, --ekf     each robot's estimator (default: the spec's, NODE_ESTIMATE)
 *       --domain N       the DDS domain (default $ROS_DOMAIN_ID, else 0)
 *       --speed X        team time runs X times faster than the wall clock (default 1)
 *       --window F       a sample waits for its data at most F of a sample (0 < F < 1, default
 *                        NODE_WINDOW)
 *       --lost-after N   samples unheard before a robot is lost (default NODE_LOST_AFTER; 0: never)
 *       --steps N        samples 0..N (default NODE_STEPS, the spec's duration)
 *       --end T          after the last sample, go on taking (and counting) messages until team time T
 *       --priority P     run at real-time priority P (SCHED_FIFO, 1..99; default 0: as started), as a
 *                        robot's control loop does: the samples are not delayed by other programs
 *       --handshake      wait for every topic's peers, print "ready" on stdout, then read
 *                        "start T0" on stdin: team time 0 is CLOCK_MONOTONIC's T0 (mrsgen field);
 *                        without it team time 0 is the program's start
 *       --record FILE    one JSON line per sample (what mrsgen field reads: mrsgen.field.node)
 *   Exit status 0; 1 when a solver failed or DDS could not be set up; 2 on a bad command line.
 *   It stops after the last sample, on SIGINT or SIGTERM (status 0), and when its parent dies.
 *
 * Topics (best effort, volatile, XCDR1; a ROS 2 topic /R1/odom is the DDS topic rt/R1/odom):
 *   in:  rt/<robot>/odom (nav_msgs/msg/Odometry: the robot's speeds over the last sample),
 *        rt/<robot>/range_bearing (mrsgen_msgs/msg/RangeBearing), rt/NODE_OBSERVER/odom (the
 *        observer's)
 *   out: rt/<robot>/cmd_vel (geometry_msgs/msg/Twist), rt/<robot>/estimate (nav_msgs/msg/Odometry:
 *        the estimate in the observer's frame with its covariance, the commanded speeds),
 *        rt/<robot>/plan (nav_msgs/msg/Path: the NMPC's plan, stages 0..N at t + j dt),
 *        NODE_DIAGNOSTICS_TOPIC (mrsgen_msgs/msg/StationDiagnostics: statuses, counts, times)
 *   Every message of sample k is stamped t_k = k dt in team time.
 *
 * Sample k: the station takes what came for t_k as soon as all of it is there (every robot's
 * measurement and odometry, the observer's odometry; a robot the station holds lost is not waited
 * for), at the latest at t_k + F dt; then, without waiting on the network: the C step, the
 * commands sent, the C prepare (the sample's work ends here), the estimates, plans and
 * diagnostics published; a sample all of which is not done by t_{k+1} is a deadline miss. Data for a
 * sample already taken are late (counted, not used). Every message heard from a robot is told to
 * the station (four_turning_station_heard) and every observer odometry too (_observer_odometry): the
 * decisions (lost robots, stale data) are the station's. The station's memory is static; the DDS
 * library allocates its own.
 *
 * What node.c defines before it includes this file (problems/node.py gives the numbers; node.c
 * includes no header before it: this file sets _POSIX_C_SOURCE):
 *   NODE_STEPS, NODE_DT            samples 0..STEPS of DT s (the spec's duration)
 *   NODE_ESTIMATE                  the spec's estimator (FOUR_TURNING_ESTIMATE_MHE or _EKF)
 *   NODE_LOST_AFTER, NODE_WINDOW   the defaults of --lost-after and --window
 *   NODE_OBSERVER                  the observing robot's namespace, the frame of every pose (a string)
 *   NODE_DIAGNOSTICS_TOPIC         the diagnostics' DDS topic (a string)
 *   NODE_ROBOTS                    the robots' names, in team order (M strings)
 *   NODE_SPEED_SLOTS               per robot, each own speed's place in a Twist (0-2 linear x y z,
 *                                  3-5 angular x y z): M rows { ... } of at most NU (the rest 0)
 *   NODE_OBSERVER_SLOTS            the observer's speeds' places in a Twist (NXI, xi's order)
 *   NODE_STATE_SLOTS               each robot state's place in a pose (x y z, roll pitch yaw) (NX) */
#if !defined(NODE_STEPS) || !defined(NODE_DT) || !defined(NODE_ESTIMATE) || !defined(NODE_LOST_AFTER) \
    || !defined(NODE_WINDOW) || !defined(NODE_OBSERVER) || !defined(NODE_DIAGNOSTICS_TOPIC) \
    || !defined(NODE_ROBOTS) || !defined(NODE_SPEED_SLOTS) || !defined(NODE_OBSERVER_SLOTS) \
    || !defined(NODE_STATE_SLOTS)
#error "include four_turning_node.inc from the package's node/node.c, after the spec's numbers"
#endif
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif

#include "dds/dds.h"
#include "ros2_msgs.h"
#include "four_turning_station.h"

#define M FOUR_TURNING_STATION_M
#define NX FOUR_TURNING_STATION_NX
#define NU FOUR_TURNING_STATION_NU
#define NY FOUR_TURNING_STATION_NY
#define NXI FOUR_TURNING_STATION_NXI
#define NUR(i) FOUR_TURNING_STATION_NUR(i)
#define NYR(i) FOUR_TURNING_STATION_NYR(i)
#define STAGES (FOUR_TURNING_NMPC_N + 1)
#define STEPS NODE_STEPS
#define DT NODE_DT
#define SOURCES (2 * M + 1)    /* robot i's odometry 2i, its measurement 2i + 1, the observer's 2M */
#define RING 16                /* samples ahead a source's inbox keeps */
#define VALUES 4               /* the most values a message gives (speeds, or a measurement) */
#define TAKE 16                /* messages taken from a reader at once */
#define ARRIVALS 1024          /* arrivals recorded between two samples' lines */

typedef geometry_msgs_msg_dds__Twist_ Twist;
typedef nav_msgs_msg_dds__Odometry_ Odometry;
typedef nav_msgs_msg_dds__Path_ Path;
typedef geometry_msgs_msg_dds__PoseStamped_ PoseStamped;
typedef mrsgen_msgs_msg_dds__RangeBearing_ RangeBearing;
typedef mrsgen_msgs_msg_dds__StationDiagnostics_ Diagnostics;

static const char *const robot_name[M] = { NODE_ROBOTS };
/* where each speed sits in a Twist (0-2 linear x y z, 3-5 angular x y z), each state in a pose */
static const int speed_slot[M][NU] = { NODE_SPEED_SLOTS };
static const int observer_slot[NXI] = { NODE_OBSERVER_SLOTS };
static const int state_slot[NX] = { NODE_STATE_SLOTS };
/* node.c's tables have the station's sizes (a negative array size stops the compiler) */
typedef char node_tables_fit[(sizeof((const char *[]){ NODE_ROBOTS }) == sizeof(char *) * M
                              && sizeof((const int[][NU]){ NODE_SPEED_SLOTS }) == sizeof(int) * M * NU
                              && sizeof((const int[]){ NODE_OBSERVER_SLOTS }) == sizeof(int) * NXI
                              && sizeof((const int[]){ NODE_STATE_SLOTS }) == sizeof(int) * NX) ? 1 : -1];

static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig)
{
    stop_signal = sig;
}

static double monotonic(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- the options */

typedef struct {
    int estimate, domain, lost_after, steps, handshake, priority;
    double speed, window, end;
    const char *record;
} options;

/* A bad command line: one line, what was wrong and the usage. */
static void usage(const char *program, const char *opt, const char *value)
{
    fprintf(stderr, "%s: %s%s%s: an unknown option or a bad value (usage: %s [--mhe | --ekf] [--domain N] "
            "[--speed X] [--window F] [--lost-after N] [--steps N] [--end T] [--priority P] [--handshake] "
            "[--record FILE])\n",
            program, opt, value ? " " : "", value ? value : "", program);
}

static int whole(const char *text, long lo, long hi, int *value)
{
    char *end;
    long v;
    if (!text || text[0] < '0' || text[0] > '9') return 0;
    v = strtol(text, &end, 10);
    if (*end != '\0' || v < lo || v > hi) return 0;
    *value = (int)v;
    return 1;
}

static int real(const char *text, double lo, double hi, double *value)
{
    char *end;
    double v;
    if (!text || !*text) return 0;
    v = strtod(text, &end);
    if (*end != '\0' || !(v >= lo && v <= hi)) return 0;
    *value = v;
    return 1;
}

static int parse(int argc, char **argv, options *o)
{
    const char *env = getenv("ROS_DOMAIN_ID");
    int a;
    o->estimate = NODE_ESTIMATE;
    o->domain = 0;
    if (env && *env && !whole(env, 0, 232, &o->domain)) {
        fprintf(stderr, "%s: ROS_DOMAIN_ID=%s: expected a domain 0..232\n", argv[0], env);
        return 0;
    }
    o->lost_after = NODE_LOST_AFTER;
    o->steps = STEPS;
    o->handshake = 0;
    o->priority = 0;
    o->speed = 1.0;
    o->window = NODE_WINDOW;
    o->end = -1.0;
    o->record = NULL;
    for (a = 1; a < argc; ++a) {
        const char *opt = argv[a], *v = a + 1 < argc ? argv[a + 1] : NULL;
        int ok = 1;
        if (strcmp(opt, "--mhe") == 0) o->estimate = FOUR_TURNING_ESTIMATE_MHE;
        else if (strcmp(opt, "--ekf") == 0) o->estimate = FOUR_TURNING_ESTIMATE_EKF;
        else if (strcmp(opt, "--handshake") == 0) o->handshake = 1;
        else {   /* the options below take a value */
            ++a;
            if (strcmp(opt, "--domain") == 0) ok = whole(v, 0, 232, &o->domain);
            else if (strcmp(opt, "--lost-after") == 0) ok = whole(v, 0, 1000000, &o->lost_after);
            else if (strcmp(opt, "--steps") == 0) ok = whole(v, 1, STEPS, &o->steps);
            else if (strcmp(opt, "--priority") == 0) ok = whole(v, 0, 99, &o->priority);
            else if (strcmp(opt, "--speed") == 0) ok = real(v, 1e-3, 1e3, &o->speed);
            else if (strcmp(opt, "--window") == 0) ok = real(v, 1e-6, 1.0 - 1e-6, &o->window);
            else if (strcmp(opt, "--end") == 0) ok = real(v, 0.0, 1e9, &o->end);
            else if (strcmp(opt, "--record") == 0) ok = v != NULL, o->record = v;
            else ok = 0, v = NULL;
        }
        if (!ok) {
            usage(argv[0], opt, v);
            return 0;
        }
    }
    return 1;
}

/* ---- the clock: team time t = (monotonic - start) speed */

typedef struct {
    double start, speed;
} team_clock;

static double team_now(const team_clock *c)
{
    return (monotonic() - c->start) * c->speed;
}

static void stamp(builtin_interfaces_msg_dds__Time_ *s, double t)
{
    double sec = floor(t);
    long ns = lround((t - sec) * 1e9);
    if (ns > 999999999L) ns = 999999999L;
    s->sec = (int32_t)sec;
    s->nanosec = (uint32_t)ns;
}

static double seconds(const builtin_interfaces_msg_dds__Time_ *s)
{
    return s->sec + s->nanosec * 1e-9;
}

static double twist_get(const geometry_msgs_msg_dds__Twist_ *t, int slot)
{
    const double v[6] = { t->linear.x, t->linear.y, t->linear.z, t->angular.x, t->angular.y, t->angular.z };
    return v[slot];
}

static void twist_set(geometry_msgs_msg_dds__Twist_ *t, int slot, double value)
{
    double *v[6];
    v[0] = &t->linear.x; v[1] = &t->linear.y; v[2] = &t->linear.z;
    v[3] = &t->angular.x; v[4] = &t->angular.y; v[5] = &t->angular.z;
    *v[slot] = value;
}

/* ---- what came, by source and sample */

typedef struct {
    int src;
    double age;
    int late;
} arrival;

typedef struct {
    long sample[RING];          /* the sample a slot holds (-1: empty) */
    double value[RING][VALUES];
    long received, late;
} source_box;

typedef struct {
    four_turning_station station;                  /* the station: all its memory */
    source_box box[SOURCES];
    long taken;                                   /* the last sample taken */
    double observer_stamp;                        /* the newest observer odometry's (-1: none) */
    arrival arrivals[ARRIVALS];
    int n_arrivals, arrivals_dropped;
    /* DDS */
    dds_entity_t participant, waitset;
    dds_entity_t readers[SOURCES];
    dds_entity_t cmd[M], estimate[M], plan[M], diagnostics;
    /* messages written, with the memory their sequences and strings point to */
    PoseStamped poses[M][STAGES];
    double plan_x[STAGES * M * NX];
    int32_t estimator_status[M];
    bool lost[M];
    char frame[32], child[M][64];
    /* a sample's inputs and outputs */
    double y[M * NY], u_odometry[M * NU], u[M * NU], x[M * NX], P[M * NX * NX];
    int y_valid[M], odometry_valid[M], was_lost[M];
    long sent_commands[M];
} node;

static node the_node;   /* static storage: the station is large */

static void file_message(node *nd, const team_clock *c, int src, double t, const double *values, int n)
{
    source_box *b = &nd->box[src];
    const long k = t >= 0.0 && t < 1e9 ? lround(t / DT) : -1;   /* a stamp outside the run: late */
    const double age = team_now(c) - t;
    const int late = k <= nd->taken;
    b->received += 1;
    b->late += late;
    if (nd->n_arrivals < ARRIVALS) {
        arrival *a = &nd->arrivals[nd->n_arrivals++];
        a->src = src;
        a->age = age;
        a->late = late;
    } else {
        nd->arrivals_dropped += 1;
    }
    if (!late && k - nd->taken <= RING) {
        const int slot = (int)(k % RING);
        b->sample[slot] = k;
        memcpy(b->value[slot], values, sizeof(double) * (size_t)n);
    }
}

static int has(const node *nd, int src, long k)
{
    return nd->box[src].sample[k % RING] == k;
}

/* Every reader's messages into the boxes, and what they say of the robots into the station. */
static void drain(node *nd, const team_clock *c)
{
    void *samples[TAKE];
    dds_sample_info_t infos[TAKE];
    int src, j, i;
    for (src = 0; src < SOURCES; ++src) {
        dds_return_t n;
        memset(samples, 0, sizeof(samples));
        n = dds_take(nd->readers[src], samples, infos, TAKE, TAKE);
        for (j = 0; j < n; ++j) {
            double v[VALUES] = { 0.0, 0.0, 0.0, 0.0 }, t;
            if (!infos[j].valid_data) continue;
            if (src % 2 == 1 && src < 2 * M) {   /* a measurement of robot src / 2 */
                const RangeBearing *m = samples[j];
                i = src / 2;
                t = seconds(&m->header.stamp);
                v[0] = m->range;
                v[1] = m->bearing;
                v[2] = m->elevation;
                four_turning_station_heard(&nd->station, i, t);
                file_message(nd, c, src, t, v, NYR(i));
            } else {
                const Odometry *m = samples[j];
                t = seconds(&m->header.stamp);
                if (src == 2 * M) {
                    for (i = 0; i < NXI; ++i) v[i] = twist_get(&m->twist.twist, observer_slot[i]);
                    if (four_turning_station_observer_odometry(&nd->station, t, v) == FOUR_TURNING_OK && t > nd->observer_stamp)
                        nd->observer_stamp = t;
                    file_message(nd, c, src, t, v, NXI);
                } else {
                    const int r = src / 2;
                    for (i = 0; i < NUR(r); ++i) v[i] = twist_get(&m->twist.twist, speed_slot[r][i]);
                    four_turning_station_heard(&nd->station, r, t);
                    file_message(nd, c, src, t, v, NUR(r));
                }
            }
        }
        if (n > 0) dds_return_loan(nd->readers[src], samples, n);
    }
}

/* Everything sample k waits for is there (a lost robot's data are not waited for). */
static int complete(const node *nd, long k)
{
    int i;
    for (i = 0; i < M; ++i) {
        if (nd->was_lost[i]) continue;
        if (!has(nd, 2 * i + 1, k)) return 0;
        if (k > 0 && !has(nd, 2 * i, k)) return 0;
    }
    return k == 0 || has(nd, 2 * M, k);
}

static int parent_gone(pid_t parent)
{
    return getppid() != parent;
}

/* Takes messages until team time t, or until sample k is complete (k >= 0). */
static void wait_until(node *nd, const team_clock *c, double t, long k, pid_t parent)
{
    drain(nd, c);
    while (!stop_signal && !(k >= 0 && complete(nd, k))) {
        const double left = t - team_now(c);
        if (left <= 0.0) break;
        dds_waitset_wait(nd->waitset, NULL, 0, (dds_duration_t)(left / c->speed * 1e9) + 1);
        drain(nd, c);
        if (parent_gone(parent)) stop_signal = SIGTERM;
    }
}

/* Sample k's inputs from the boxes: y, y_valid, the robots' own odometry and its flags. */
static void take(node *nd, long k)
{
    int i, j;
    memset(nd->y, 0, sizeof(nd->y));
    memset(nd->u_odometry, 0, sizeof(nd->u_odometry));
    for (i = 0; i < M; ++i) {
        source_box *ym = &nd->box[2 * i + 1], *uo = &nd->box[2 * i];
        const int slot = (int)(k % RING);
        nd->y_valid[i] = ym->sample[slot] == k;
        nd->odometry_valid[i] = uo->sample[slot] == k;
        for (j = 0; j < NYR(i) && nd->y_valid[i]; ++j) nd->y[i * NY + j] = ym->value[slot][j];
        for (j = 0; j < NUR(i) && nd->odometry_valid[i]; ++j) nd->u_odometry[i * NU + j] = uo->value[slot][j];
    }
    for (i = 0; i < SOURCES; ++i) {   /* this sample's and earlier ones' slots are done */
        for (j = 0; j < RING; ++j)
            if (nd->box[i].sample[j] <= k) nd->box[i].sample[j] = -1;
    }
    nd->taken = k;
}

/* ---- what the node publishes */

static void send_commands(node *nd)
{
    int i, c;
    for (i = 0; i < M; ++i) {
        Twist msg;
        memset(&msg, 0, sizeof(msg));
        for (c = 0; c < NUR(i); ++c) twist_set(&msg, speed_slot[i][c], nd->u[i * NU + c]);
        if (dds_write(nd->cmd[i], &msg) == DDS_RETCODE_OK) nd->sent_commands[i] += 1;
    }
}

static void pose_of(const double *x, geometry_msgs_msg_dds__Pose_ *pose)
{
    double p[6] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 };
    int s;
    for (s = 0; s < NX; ++s) p[state_slot[s]] = x[s];
    pose->position.x = p[0];
    pose->position.y = p[1];
    pose->position.z = p[2];
    pose->orientation.x = 0.0;
    pose->orientation.y = 0.0;
    pose->orientation.z = sin(p[5] / 2);
    pose->orientation.w = cos(p[5] / 2);
}

/* The estimates and the plan of the sample (read after its step, published after its prepare;
 * the last sample, only estimated, has no plan). */
static void publish_estimates(node *nd, double t, int planned)
{
    int i, a, b, j;
    for (i = 0; i < M; ++i) {
        Odometry odo;
        Path path;
        memset(&odo, 0, sizeof(odo));
        stamp(&odo.header.stamp, t);
        odo.header.frame_id = nd->frame;
        odo.child_frame_id = nd->child[i];
        pose_of(nd->x + i * NX, &odo.pose.pose);
        for (a = 0; a < NX; ++a)
            for (b = 0; b < NX; ++b)
                odo.pose.covariance[6 * state_slot[a] + state_slot[b]] = nd->P[(i * NX + a) * NX + b];
        for (a = 0; a < NUR(i); ++a) twist_set(&odo.twist.twist, speed_slot[i][a], nd->u[i * NU + a]);
        dds_write(nd->estimate[i], &odo);
        if (!planned) continue;
        memset(&path, 0, sizeof(path));
        stamp(&path.header.stamp, t);
        path.header.frame_id = nd->frame;
        for (j = 0; j < STAGES; ++j) {
            PoseStamped *ps = &nd->poses[i][j];
            stamp(&ps->header.stamp, t + j * DT);
            ps->header.frame_id = nd->frame;
            pose_of(nd->plan_x + (j * M + i) * NX, &ps->pose);
        }
        path.poses._buffer = nd->poses[i];
        path.poses._length = path.poses._maximum = STAGES;
        path.poses._release = false;
        dds_write(nd->plan[i], &path);
    }
}

static void publish_diagnostics(node *nd, long k, double t, double work, double latency, double wait,
                                int misses)
{
    four_turning_station *st = &nd->station;
    Diagnostics d;
    int i;
    memset(&d, 0, sizeof(d));
    stamp(&d.header.stamp, t);
    d.header.frame_id = nd->frame;
    d.sample = (uint32_t)k;
    d.control_status = four_turning_station_control_status(st);
    d.prepare_status = four_turning_station_prepare_status(st);
    for (i = 0; i < M; ++i) {
        nd->estimator_status[i] = four_turning_station_estimator_status(st, i);
        nd->lost[i] = nd->was_lost[i] != 0;
    }
    d.estimator_status._buffer = nd->estimator_status;
    d.estimator_status._length = d.estimator_status._maximum = M;
    d.lost._buffer = nd->lost;
    d.lost._length = d.lost._maximum = M;
    d.replans = (uint32_t)four_turning_station_replans(st);
    d.control_failures = (uint32_t)four_turning_station_control_failures(st);
    d.estimator_failures = (uint32_t)four_turning_station_estimator_failures(st);
    d.capped_samples = (uint32_t)four_turning_station_capped_samples(st);
    d.deadline_misses = (uint32_t)misses;
    d.step_ms = 1e3 * four_turning_station_step_time(st);
    d.prepare_ms = 1e3 * four_turning_station_prepare_time(st);
    d.work_ms = 1e3 * work;
    d.latency_ms = 1e3 * latency;
    d.wait_ms = 1e3 * wait;
    dds_write(nd->diagnostics, &d);
}

/* ---- the record (--record): one JSON line a sample, then the run's counts */

static void values(FILE *f, const char *key, const double *v, int n)
{
    int i;
    fprintf(f, ",\"%s\":[", key);
    for (i = 0; i < n; ++i) fprintf(f, "%s%.17g", i ? "," : "", v[i]);
    fputc(']', f);
}

static void flags(FILE *f, const char *key, const int *v, int n)
{
    int i;
    fprintf(f, ",\"%s\":[", key);
    for (i = 0; i < n; ++i) fprintf(f, "%s%d", i ? "," : "", v[i]);
    fputc(']', f);
}

static void record_sample(FILE *f, node *nd, long k, int stepped, const double *when)
{
    four_turning_station *st = &nd->station;
    double est[M];
    int i, status[M], valid[M];
    if (!f) return;
    for (i = 0; i < M; ++i) {
        status[i] = four_turning_station_estimator_status(st, i);
        est[i] = four_turning_station_estimator_time(st, i);
        valid[i] = nd->odometry_valid[i] || nd->was_lost[i];   /* a lost robot's row stands in */
    }
    fprintf(f, "{\"k\":%ld", k);
    values(f, "when", when, 4);
    values(f, "y", nd->y, M * NY);
    flags(f, "y_valid", nd->y_valid, M);
    flags(f, "odometry_valid", valid, M);
    fprintf(f, ",\"observer_stamp\":%.17g", nd->observer_stamp);   /* the observer odometry the step used */
    values(f, "x", nd->x, M * NX);
    values(f, "P", nd->P, M * NX * NX);
    flags(f, "estimator_status", status, M);
    if (stepped) {
        const double times[3] = { four_turning_station_control_time(st), four_turning_station_nmpc_preparation_time(st),
                                  four_turning_station_step_time(st) + four_turning_station_prepare_time(st) };
        values(f, "u", nd->u, M * NU);
        values(f, "plan", nd->plan_x, STAGES * M * NX);
        fprintf(f, ",\"control_status\":%d", four_turning_station_control_status(st));
        values(f, "times", times, 3);
        values(f, "estimator_times", est, M);
    }
    fprintf(f, ",\"arrivals\":[");
    for (i = 0; i < nd->n_arrivals; ++i)
        fprintf(f, "%s[%d,%.17g,%d]", i ? "," : "", nd->arrivals[i].src, nd->arrivals[i].age, nd->arrivals[i].late);
    fprintf(f, "]}\n");
    nd->n_arrivals = 0;
}

/* The robots the station lost or found in this sample, as event lines. */
static void lost_events(FILE *f, node *nd)
{
    int i;
    for (i = 0; i < M; ++i) {
        int lost = 0;
        double heard = 0.0, at = 0.0;
        four_turning_station_lost(&nd->station, i, &lost, &heard, &at, NULL);
        if (lost == nd->was_lost[i]) continue;
        nd->was_lost[i] = lost;
        if (!f) continue;
        if (lost) {
            fprintf(f, "{\"event\":\"lost\",\"robot\":\"%s\",\"lost_at_s\":%.17g,\"last_heard_s\":%.17g",
                    robot_name[i], at, heard);
            values(f, "last_known", nd->x + i * NX, NX);
            fprintf(f, "}\n");
        } else {
            fprintf(f, "{\"event\":\"found\",\"robot\":\"%s\",\"found_at_s\":%.17g}\n", robot_name[i], at);
        }
    }
}

static void record_end(FILE *f, node *nd, int misses, int stopped)
{
    four_turning_station *st = &nd->station;
    int i, gated[M], held[M], again[M], still[M], src;
    if (!f) return;
    for (i = 0; i < M; ++i) {
        four_turning_station_data_counts(st, i, &gated[i], &held[i], &again[i]);
        still[i] = four_turning_station_still_samples(st, i);
    }
    fprintf(f, "{\"end\":true,\"stopped\":%s,\"deadline_misses\":%d,\"controller_failures\":%d,"
            "\"estimator_failures\":%d,\"controller_relaxations\":%d,\"controller_replans\":%d,"
            "\"turn_restarts\":%d,\"capped_samples\":%d,\"longest_capped_run\":%d,"
            "\"degraded_samples\":%d,\"arrivals_dropped\":%d",
            stopped ? "true" : "false", misses, four_turning_station_control_failures(st),
            four_turning_station_estimator_failures(st), four_turning_nmpc_relaxations(four_turning_station_nmpc(st)),
            four_turning_station_replans(st), four_turning_station_turn_restarts(st), four_turning_station_capped_samples(st),
            four_turning_station_longest_capped_run(st), four_turning_station_degraded_samples(st),
            nd->arrivals_dropped);
    flags(f, "gated", gated, M);
    flags(f, "still_samples", still, M);
    flags(f, "held", held, M);
    flags(f, "reacquired", again, M);
    fprintf(f, ",\"sent_commands\":[");
    for (i = 0; i < M; ++i) fprintf(f, "%s%ld", i ? "," : "", nd->sent_commands[i]);
    fprintf(f, "],\"received\":[");
    for (src = 0; src < SOURCES; ++src) fprintf(f, "%s%ld", src ? "," : "", nd->box[src].received);
    fprintf(f, "],\"late\":[");
    for (src = 0; src < SOURCES; ++src) fprintf(f, "%s%ld", src ? "," : "", nd->box[src].late);
    fprintf(f, "]}\n");
}

/* ---- DDS */

static dds_qos_t *best_effort(void)
{
    dds_qos_t *q = dds_create_qos();
    dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 16);
    dds_qset_data_representation(q, 1, &xcdr1);
    return q;
}

static dds_entity_t endpoint(dds_entity_t participant, const dds_topic_descriptor_t *type, const char *robot,
                             const char *what, const dds_qos_t *q, int writer)
{
    char name[160];
    dds_entity_t topic;
    if (robot) snprintf(name, sizeof(name), "rt/%s/%s", robot, what);
    else snprintf(name, sizeof(name), "%s", what);
    topic = dds_create_topic(participant, type, name, q, NULL);
    if (topic < 0) {
        fprintf(stderr, "four_turning_node: topic %s: %s\n", name, dds_strretcode(topic));
        return topic;
    }
    return writer ? dds_create_writer(participant, topic, q, NULL) : dds_create_reader(participant, topic, q, NULL);
}

static int open_dds(node *nd, int domain)
{
    dds_qos_t *q = best_effort();
    int i, failed = 0;
    nd->participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
    if (nd->participant < 0) {
        fprintf(stderr, "four_turning_node: no DDS participant on domain %d: %s\n", domain, dds_strretcode(nd->participant));
        dds_delete_qos(q);
        return 0;
    }
    nd->waitset = dds_create_waitset(nd->participant);
    for (i = 0; i < M; ++i) {
        nd->readers[2 * i] = endpoint(nd->participant, &nav_msgs_msg_dds__Odometry__desc, robot_name[i], "odom", q, 0);
        nd->readers[2 * i + 1] = endpoint(nd->participant, &mrsgen_msgs_msg_dds__RangeBearing__desc, robot_name[i],
                                          "range_bearing", q, 0);
        nd->cmd[i] = endpoint(nd->participant, &geometry_msgs_msg_dds__Twist__desc, robot_name[i], "cmd_vel", q, 1);
        nd->estimate[i] = endpoint(nd->participant, &nav_msgs_msg_dds__Odometry__desc, robot_name[i], "estimate", q, 1);
        nd->plan[i] = endpoint(nd->participant, &nav_msgs_msg_dds__Path__desc, robot_name[i], "plan", q, 1);
        failed |= nd->readers[2 * i] < 0 || nd->readers[2 * i + 1] < 0 || nd->cmd[i] < 0 || nd->estimate[i] < 0
                  || nd->plan[i] < 0;
        snprintf(nd->child[i], sizeof(nd->child[i]), "%s/base_link", robot_name[i]);
    }
    nd->readers[2 * M] = endpoint(nd->participant, &nav_msgs_msg_dds__Odometry__desc, NODE_OBSERVER, "odom", q, 0);
    nd->diagnostics = endpoint(nd->participant, &mrsgen_msgs_msg_dds__StationDiagnostics__desc, NULL,
                               NODE_DIAGNOSTICS_TOPIC, q, 1);
    failed |= nd->readers[2 * M] < 0 || nd->diagnostics < 0;
    for (i = 0; i < SOURCES && !failed; ++i) {
        dds_entity_t cond = dds_create_readcondition(nd->readers[i], DDS_ANY_STATE);
        failed |= cond < 0 || dds_waitset_attach(nd->waitset, cond, nd->readers[i]) < 0;
    }
    snprintf(nd->frame, sizeof(nd->frame), NODE_OBSERVER);
    dds_delete_qos(q);
    if (failed) fprintf(stderr, "four_turning_node: the DDS endpoints could not be made\n");
    return !failed;
}

/* Every reader has a writer and every command writer a reader (the handshake's condition). */
static int matched(const node *nd)
{
    int i;
    for (i = 0; i < SOURCES; ++i) {
        dds_subscription_matched_status_t s;
        if (dds_get_subscription_matched_status(nd->readers[i], &s) < 0 || s.current_count < 1) return 0;
    }
    for (i = 0; i < M; ++i) {
        dds_publication_matched_status_t s;
        if (dds_get_publication_matched_status(nd->cmd[i], &s) < 0 || s.current_count < 1) return 0;
    }
    return 1;
}

/* --handshake: "ready" once matched, then "start T0": team time 0 at CLOCK_MONOTONIC's T0. */
static int handshake(const node *nd, double *start, pid_t parent)
{
    char line[128];
    const double give_up = monotonic() + 60.0;
    while (!matched(nd)) {
        if (stop_signal || parent_gone(parent)) return 0;
        if (monotonic() > give_up) {
            fprintf(stderr, "four_turning_node: DDS peers not matched in 60 s\n");
            return 0;
        }
        dds_sleepfor(DDS_MSECS(10));
    }
    printf("ready\n");
    fflush(stdout);
    if (!fgets(line, sizeof(line), stdin) || sscanf(line, "start %lf", start) != 1) {
        fprintf(stderr, "four_turning_node: no start from the parent (%s)\n", line);
        return 0;
    }
    return 1;
}

/* ---- the run */

int main(int argc, char **argv)
{
    node *nd = &the_node;
    const pid_t parent = getppid();
    struct sigaction sa;
    options o;
    team_clock clock_;
    FILE *record = NULL;
    int i, misses = 0, failed = 0;
    long k;
    if (!parse(argc, argv, &o)) return 2;
#if defined(__linux__)
    prctl(PR_SET_PDEATHSIG, SIGTERM, 0, 0, 0);   /* it dies with its parent */
#endif
    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (o.priority > 0) {   /* refused (no privilege): one line, and it runs as it was started */
        struct sched_param sp;
        memset(&sp, 0, sizeof(sp));
        sp.sched_priority = o.priority;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
            fprintf(stderr, "%s: --priority %d: not allowed here; running at normal priority\n", argv[0], o.priority);
    }
    if (o.record && !(record = fopen(o.record, "w"))) {
        fprintf(stderr, "%s: %s: cannot write\n", argv[0], o.record);
        return 2;
    }
    four_turning_station_init(&nd->station);
    four_turning_station_set_modes(&nd->station, o.estimate, FOUR_TURNING_CONTROL_NMPC);
    four_turning_station_set_lost_after(&nd->station, o.lost_after);
    for (i = 0; i < SOURCES; ++i) {
        int j;
        for (j = 0; j < RING; ++j) nd->box[i].sample[j] = -1;
    }
    nd->taken = -1;
    nd->observer_stamp = -1.0;
    if (!open_dds(nd, o.domain)) {
        if (record) fclose(record);
        return 1;
    }
    clock_.speed = o.speed;
    clock_.start = monotonic();
    if (o.handshake && !handshake(nd, &clock_.start, parent)) {
        dds_delete(nd->participant);
        if (record) fclose(record);
        return stop_signal ? 0 : 1;
    }
    for (k = 0; k <= o.steps && !stop_signal; ++k) {
        const double t = k * DT;
        const int stepped = k < o.steps;
        double when[4];   /* team s: the sample's start, its commands sent, its work done, its messages out */
        wait_until(nd, &clock_, t, -1, parent);
        wait_until(nd, &clock_, t + o.window * DT, k, parent);
        if (stop_signal) break;
        when[0] = team_now(&clock_);
        take(nd, k);
        if (stepped) {
            const int status = four_turning_station_step(&nd->station, t, nd->y, nd->y_valid, nd->u_odometry, NULL,
                                                   nd->odometry_valid, nd->u);
            (void)status;   /* each part's status is kept by the station */
            send_commands(nd);
        } else {
            four_turning_station_estimate(&nd->station, nd->y, nd->y_valid, nd->u_odometry, NULL, nd->odometry_valid);
            memset(nd->u, 0, sizeof(nd->u));
        }
        when[1] = team_now(&clock_);
        four_turning_station_get_estimate(&nd->station, nd->x, nd->P);
        four_turning_nmpc_get(four_turning_station_nmpc(&nd->station), NULL, nd->plan_x, NULL);
        if (stepped) four_turning_station_prepare(&nd->station);
        when[2] = team_now(&clock_);
        lost_events(record, nd);
        publish_estimates(nd, t, stepped);
        publish_diagnostics(nd, k, t, (when[2] - when[0]) / o.speed, (when[1] - when[0]) / o.speed, when[0] - t,
                            misses + (stepped && team_now(&clock_) > t + DT));
        when[3] = team_now(&clock_);
        if (stepped && when[3] > t + DT) ++misses;   /* everything of the sample done before the next */
        record_sample(record, nd, k, stepped, when);
    }
    if (o.end > 0.0) wait_until(nd, &clock_, o.end, -1, parent);
    failed = four_turning_station_control_failures(&nd->station) + four_turning_station_estimator_failures(&nd->station) > 0;
    record_end(record, nd, misses, stop_signal != 0);
    if (record) fclose(record);
    fprintf(stderr, "four_turning_node: %ld samples, %d deadline misses, solver failures %d, estimator failures %d%s\n",
            k, misses, four_turning_station_control_failures(&nd->station),
            four_turning_station_estimator_failures(&nd->station), stop_signal ? " (stopped)" : "");
    dds_delete(nd->participant);
    return failed ? 1 : 0;
}
