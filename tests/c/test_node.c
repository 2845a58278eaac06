/* The station node's C (c_runtime/mrs_node.inc) where it lives: compiled against a stand-in
 * station (tests/c/mrs_station.h, bodies below: it records what it is given and answers fixed
 * numbers) and a stand-in DDS (tests/c/dds/dds.h, tests/c/ros2_msgs.h, bodies below: a network
 * inside this process whose robots answer each sample as soon as the node has taken the one
 * before), on a toy team of two ground robots. Checked here: the command line and its
 * refusals, the stamps, a Twist's and a pose's slots, the inboxes (late, too early, a lost
 * robot not waited for, no odometry at k = 0), and whole runs: what reaches the station from
 * which topic, what the node writes on which topic (commands, estimates with their covariance,
 * plans, diagnostics), the record's lines and counts, a silent robot lost, exit statuses. The
 * node on the real Cyclone DDS is tests/test_field_node.py's. */
#define _POSIX_C_SOURCE 200809L   /* as mrs_node.inc defines it, before any header */
#include <string.h>

#include "check.h"
#include "mrs_station.h"

/* The spec's numbers, as a package's node/node.c gives them. */
#define NODE_STEPS 10
#define NODE_DT 0.1
#define NODE_ESTIMATE MRS_ESTIMATE_EKF
#define NODE_LOST_AFTER 3
#define NODE_WINDOW 0.5
#define NODE_OBSERVER "observer"
#define NODE_DIAGNOSTICS_TOPIC "rt/station/diagnostics"
#define NODE_ROBOTS "A", "B"
#define NODE_SPEED_SLOTS { 0, 5 }, { 0, 5 }
#define NODE_OBSERVER_SLOTS 0, 5
#define NODE_STATE_SLOTS 0, 1, 5

#define main node_main
#include "mrs_node.inc"
#undef main

static int fail_control = 0;   /* the stand-in station's control failures (a run's exit status) */

/* ---- the stand-in station */

void mrs_station_init(mrs_station *st) { memset(st, 0, sizeof(*st)); }
int mrs_station_set_modes(mrs_station *st, int estimate, int control)
{
    st->estimate = estimate;
    st->control = control;
    return MRS_OK;
}
int mrs_station_set_lost_after(mrs_station *st, int samples)
{
    st->lost_after = samples;
    return MRS_OK;
}
int mrs_station_heard(mrs_station *st, int robot, double t)
{
    ++st->heard_calls;
    if (t > st->heard[robot]) st->heard[robot] = t;
    return MRS_OK;
}
int mrs_station_observer_odometry(mrs_station *st, double t, const double *xi)
{
    ++st->observer_calls;
    st->observer_t = t;
    memcpy(st->xi, xi, sizeof(st->xi));
    return MRS_OK;
}
static void given(mrs_station *st, const double *y, const int *y_valid, const double *u_odometry,
                  const int *odometry_valid)
{
    memcpy(st->y, y, sizeof(st->y));
    memcpy(st->y_valid, y_valid, sizeof(st->y_valid));
    memcpy(st->u_odometry, u_odometry, sizeof(st->u_odometry));
    memcpy(st->odometry_valid, odometry_valid, sizeof(st->odometry_valid));
}
static void estimated(mrs_station *st, double t)
{
    int i;
    for (i = 0; i < M; ++i) {   /* a robot unheard for more than lost_after samples is lost */
        const int lost = st->lost_after > 0 && t - st->heard[i] > st->lost_after * DT + 1e-9;
        if (lost != st->lost[i]) st->lost_changed[i] = t;
        st->lost[i] = lost;
        st->x[i * NX] = 1.0 + i;
        st->x[i * NX + 1] = 2.0 + i;
        st->x[i * NX + 2] = 0.5 * (i + 1);
    }
    st->last_t = t;
}
int mrs_station_step(mrs_station *st, double t, const double *y, const int *y_valid, const double *u_odometry, const double *xi_odometry, const int *odometry_valid, double *u)
{
    int i;
    CHECK(xi_odometry == NULL);   /* the observer's odometry comes by _observer_odometry */
    given(st, y, y_valid, u_odometry, odometry_valid);
    estimated(st, t);
    for (i = 0; i < M; ++i) {
        u[i * NU] = 0.5 + i;
        u[i * NU + 1] = -0.25 * (i + 1);
    }
    ++st->steps;
    return MRS_OK;
}
int mrs_station_estimate(mrs_station *st, const double *y, const int *y_valid, const double *u_odometry, const double *xi_odometry, const int *odometry_valid)
{
    CHECK(xi_odometry == NULL);
    given(st, y, y_valid, u_odometry, odometry_valid);
    estimated(st, st->last_t + DT);
    ++st->estimates;
    return MRS_OK;
}
int mrs_station_prepare(mrs_station *st) { ++st->prepares; return MRS_OK; }
void mrs_station_get_estimate(mrs_station const *st, double *x, double *P)
{
    int i, a, b;
    memcpy(x, st->x, sizeof(st->x));
    for (i = 0; i < M; ++i)
        for (a = 0; a < NX; ++a)
            for (b = 0; b < NX; ++b) P[(i * NX + a) * NX + b] = 100.0 * i + 10.0 * a + b + 1.0;
}
void mrs_nmpc_get(mrs_nmpc const *ws, double *u, double *x, double *u0)
{
    int j, i, l;
    (void)ws;
    CHECK(u == NULL && u0 == NULL && x != NULL);
    for (j = 0; j < STAGES; ++j)
        for (i = 0; i < M; ++i)
            for (l = 0; l < NX; ++l) x[(j * M + i) * NX + l] = 1000.0 * j + 100.0 * i + l;
}
int mrs_station_estimator_status(mrs_station const *st, int robot) { (void)st; return robot == 1 ? MRS_NOT_STARTED : MRS_OK; }
int mrs_station_control_status(mrs_station const *st) { (void)st; return MRS_CAPPED; }
int mrs_station_prepare_status(mrs_station const *st) { (void)st; return MRS_OK; }
int mrs_station_replans(mrs_station const *st) { (void)st; return 7; }
int mrs_station_control_failures(mrs_station const *st) { (void)st; return fail_control; }
int mrs_station_estimator_failures(mrs_station const *st) { (void)st; return 0; }
double mrs_station_step_time(mrs_station const *st) { (void)st; return 2e-6; }
double mrs_station_prepare_time(mrs_station const *st) { (void)st; return 1e-6; }
double mrs_station_estimator_time(mrs_station const *st, int robot) { (void)st; return 1e-6 * (robot + 1); }
double mrs_station_control_time(mrs_station const *st) { (void)st; return 3e-6; }
double mrs_station_nmpc_preparation_time(mrs_station const *st) { (void)st; return 4e-6; }
int mrs_station_turn_restarts(mrs_station const *st) { (void)st; return 1; }
int mrs_station_capped_samples(mrs_station const *st) { (void)st; return 2; }
int mrs_station_longest_capped_run(mrs_station const *st) { (void)st; return 3; }
int mrs_station_degraded_samples(mrs_station const *st) { (void)st; return 4; }
int mrs_station_still_samples(mrs_station const *st, int robot) { (void)st; return 10 * robot; }
int mrs_station_data_counts(mrs_station const *st, int robot, int *gated, int *held, int *reacquired)
{
    (void)st;
    *gated = robot + 1;
    *held = robot + 2;
    *reacquired = robot + 3;
    return MRS_OK;
}
int mrs_station_lost(mrs_station const *st, int robot, int *lost, double *last_heard, double *changed_at, int *episodes)
{
    CHECK(episodes == NULL);
    *lost = st->lost[robot];
    *last_heard = st->heard[robot];
    *changed_at = st->lost_changed[robot];
    return MRS_OK;
}
mrs_nmpc *mrs_station_nmpc(mrs_station *st) { return &st->nmpc; }
int mrs_nmpc_relaxations(mrs_nmpc const *ws) { (void)ws; return 5; }

/* ---- the stand-in DDS: a network inside this process */

const dds_topic_descriptor_t geometry_msgs_msg_dds__Twist__desc = { "geometry_msgs::msg::dds_::Twist_" };
const dds_topic_descriptor_t nav_msgs_msg_dds__Odometry__desc = { "nav_msgs::msg::dds_::Odometry_" };
const dds_topic_descriptor_t nav_msgs_msg_dds__Path__desc = { "nav_msgs::msg::dds_::Path_" };
const dds_topic_descriptor_t mrsgen_msgs_msg_dds__RangeBearing__desc = { "mrsgen_msgs::msg::dds_::RangeBearing_" };
const dds_topic_descriptor_t mrsgen_msgs_msg_dds__StationDiagnostics__desc = { "mrsgen_msgs::msg::dds_::StationDiagnostics_" };

#define ENTITIES 64
#define FIRST_ENTITY 10
#define WATCHED 3   /* the sample whose messages the test keeps */

typedef struct {
    const dds_topic_descriptor_t *type;
    char name[160];
    int writer, src;   /* a reader's source (-1: none) */
} entity;

static struct {
    entity e[ENTITIES];
    int n, fail_participant, deleted, attached;
    long silent_from[M];     /* the robot answers nothing from this sample on */
    long next[SOURCES];      /* the next sample each source sends */
    int late_sent, invalid_sent;
    Odometry odo[TAKE];
    RangeBearing rb[TAKE];
    /* what the node wrote */
    long cmds[M], estimates[M], plans[M], diagnostics;
    Twist cmd_last[M];
    Odometry estimate_watched[M];
    char child_watched[M][64];
    Path plan_watched[M];
    PoseStamped plan_poses[M][STAGES];
    Diagnostics diag_last;
    int32_t diag_status[M];
    bool diag_lost[M];
} net;

static void reset_net(void)
{
    int i;
    memset(&net, 0, sizeof(net));
    for (i = 0; i < M; ++i) net.silent_from[i] = -1;
    for (i = 0; i < SOURCES; ++i) net.next[i] = i % 2 == 1 && i < 2 * M ? 0 : 1;   /* odometry from k = 1 */
}

static entity *entity_of(dds_entity_t id)
{
    return id >= FIRST_ENTITY && id < FIRST_ENTITY + net.n ? &net.e[id - FIRST_ENTITY] : NULL;
}

static int robot_of(const char *topic)
{
    int i;
    for (i = 0; i < M; ++i) {
        const size_t n = strlen(robot_name[i]);
        if (strncmp(topic, "rt/", 3) == 0 && strncmp(topic + 3, robot_name[i], n) == 0 && topic[3 + n] == '/')
            return i;
    }
    return -1;
}

static int starts_with(const char *s, const char *head)
{
    return strncmp(s, head, strlen(head)) == 0;
}

static int ends_with(const char *s, const char *tail)
{
    const size_t a = strlen(s), b = strlen(tail);
    return a >= b && strcmp(s + a - b, tail) == 0;
}

dds_entity_t dds_create_participant(const dds_domainid_t domain, const dds_qos_t *qos, const dds_listener_t *listener)
{
    (void)qos, (void)listener;
    CHECK(domain <= 232);
    return net.fail_participant ? DDS_RETCODE_ERROR : 1;
}
dds_entity_t dds_create_waitset(dds_entity_t participant) { return participant == 1 ? 2 : DDS_RETCODE_ERROR; }
dds_entity_t dds_create_topic(dds_entity_t participant, const dds_topic_descriptor_t *descriptor, const char *name,
                              const dds_qos_t *qos, const dds_listener_t *listener)
{
    entity *e = &net.e[net.n];
    (void)qos, (void)listener;
    if (participant != 1 || net.n + 1 >= ENTITIES) return DDS_RETCODE_ERROR;
    e->type = descriptor;
    snprintf(e->name, sizeof(e->name), "%s", name);
    e->src = -1;
    return FIRST_ENTITY + net.n++;
}
static dds_entity_t endpoint_of(dds_entity_t topic, int writer)
{
    entity *t = entity_of(topic), *e;
    int r;
    if (!t || net.n + 1 >= ENTITIES) return DDS_RETCODE_ERROR;
    e = &net.e[net.n];
    *e = *t;
    e->writer = writer;
    r = robot_of(e->name);
    if (!writer && r >= 0 && ends_with(e->name, "/odom")) e->src = 2 * r;
    else if (!writer && r >= 0 && ends_with(e->name, "/range_bearing")) e->src = 2 * r + 1;
    else if (!writer && strcmp(e->name, "rt/observer/odom") == 0) e->src = 2 * M;
    return FIRST_ENTITY + net.n++;
}
dds_entity_t dds_create_reader(dds_entity_t participant, dds_entity_t topic, const dds_qos_t *qos, const dds_listener_t *listener)
{
    (void)participant, (void)qos, (void)listener;
    return endpoint_of(topic, 0);
}
dds_entity_t dds_create_writer(dds_entity_t participant, dds_entity_t topic, const dds_qos_t *qos, const dds_listener_t *listener)
{
    (void)participant, (void)qos, (void)listener;
    return endpoint_of(topic, 1);
}
dds_entity_t dds_create_readcondition(dds_entity_t reader, uint32_t mask)
{
    CHECK(mask == DDS_ANY_STATE);
    return reader;
}
dds_return_t dds_waitset_attach(dds_entity_t waitset, dds_entity_t entity_, dds_attach_t x)
{
    (void)entity_, (void)x;
    ++net.attached;
    return waitset == 2 ? DDS_RETCODE_OK : DDS_RETCODE_ERROR;
}
dds_return_t dds_waitset_wait(dds_entity_t waitset, dds_attach_t *xs, size_t nxs, dds_duration_t reltimeout)
{
    struct timespec ts = { 0, 100000L };   /* at most 0.1 ms: the robots answer at once */
    (void)waitset, (void)xs, (void)nxs;
    if (reltimeout < ts.tv_nsec) ts.tv_nsec = (long)reltimeout;
    nanosleep(&ts, NULL);
    return 0;
}
void dds_sleepfor(dds_duration_t reltime) { (void)reltime; }
dds_return_t dds_get_subscription_matched_status(dds_entity_t reader, dds_subscription_matched_status_t *status)
{
    (void)reader;
    memset(status, 0, sizeof(*status));
    status->current_count = 1;
    return DDS_RETCODE_OK;
}
dds_return_t dds_get_publication_matched_status(dds_entity_t writer, dds_publication_matched_status_t *status)
{
    (void)writer;
    memset(status, 0, sizeof(*status));
    status->current_count = 1;
    return DDS_RETCODE_OK;
}
static dds_qos_t *the_qos = (dds_qos_t *)&net;   /* an opaque pointer the node only passes on */
dds_qos_t *dds_create_qos(void) { return the_qos; }
void dds_delete_qos(dds_qos_t *qos) { CHECK(qos == the_qos); }
void dds_qset_reliability(dds_qos_t *qos, dds_reliability_kind_t kind, dds_duration_t max_blocking_time)
{
    (void)qos, (void)max_blocking_time;
    CHECK(kind == DDS_RELIABILITY_BEST_EFFORT);
}
void dds_qset_durability(dds_qos_t *qos, dds_durability_kind_t kind)
{
    (void)qos;
    CHECK(kind == DDS_DURABILITY_VOLATILE);
}
void dds_qset_history(dds_qos_t *qos, dds_history_kind_t kind, int32_t depth)
{
    (void)qos;
    CHECK(kind == DDS_HISTORY_KEEP_LAST && depth == 16);
}
void dds_qset_data_representation(dds_qos_t *qos, uint32_t n, const dds_data_representation_id_t *values)
{
    (void)qos;
    CHECK(n == 1 && values[0] == DDS_DATA_REPRESENTATION_XCDR1);
}
dds_return_t dds_delete(dds_entity_t entity_)
{
    CHECK(entity_ == 1);
    ++net.deleted;
    return DDS_RETCODE_OK;
}
const char *dds_strretcode(dds_return_t ret) { return ret == DDS_RETCODE_OK ? "ok" : "error"; }

/* Robot i's (or the observer's, i = M) message of sample k, as the test's robots send it. */
static void odometry_message(Odometry *m, int i, long k)
{
    memset(m, 0, sizeof(*m));
    stamp(&m->header.stamp, k * DT);
    m->twist.twist.linear.x = i < M ? 0.1 * (i + 1) + 0.001 * k : 0.3;
    m->twist.twist.angular.z = i < M ? -0.02 * k : 0.05;
    m->twist.twist.linear.y = m->twist.twist.linear.z = 99.0;   /* slots the robots do not use */
    m->twist.twist.angular.x = m->twist.twist.angular.y = 99.0;
}
static void measurement_message(RangeBearing *m, int i, long k)
{
    memset(m, 0, sizeof(*m));
    stamp(&m->header.stamp, k * DT);
    m->range = 1.0 + i + 0.01 * k;
    m->bearing = 0.1 * (i + 1);
    m->elevation = 7.0;   /* a ground robot's: not used */
}

dds_return_t dds_take(dds_entity_t reader, void **buf, dds_sample_info_t *si, size_t bufsz, uint32_t maxs)
{
    entity *e = entity_of(reader);
    int n = 0;
    if (!e || e->writer || e->src < 0 || bufsz < maxs) return DDS_RETCODE_ERROR;
    if (e->src == 2 * M && !net.invalid_sent) {   /* a sample without data (a writer gone): not used */
        odometry_message(&net.odo[n], M, 1000);
        si[n].valid_data = false;
        buf[n] = &net.odo[n];
        ++n;
        net.invalid_sent = 1;
    }
    if (e->src == 1 && the_node.taken >= 3 && !net.late_sent) {   /* robot A's sample 2 again: late */
        measurement_message(&net.rb[n], 0, 2);
        si[n].valid_data = true;
        buf[n] = &net.rb[n];
        ++n;
        net.late_sent = 1;
    }
    while (n < (int)maxs && net.next[e->src] <= the_node.taken + 1) {   /* each sample once it is asked */
        const long k = net.next[e->src]++;
        const int robot = e->src / 2;
        if (robot < M && net.silent_from[robot] >= 0 && k >= net.silent_from[robot]) continue;
        if (e->src % 2 == 1 && e->src < 2 * M) {
            measurement_message(&net.rb[n], robot, k);
            buf[n] = &net.rb[n];
        } else {
            odometry_message(&net.odo[n], robot, k);
            buf[n] = &net.odo[n];
        }
        si[n].valid_data = true;
        ++n;
    }
    return n;
}
dds_return_t dds_return_loan(dds_entity_t entity_, void **buf, int32_t bufsz)
{
    (void)buf;
    CHECK(entity_of(entity_) != NULL && bufsz > 0);
    return DDS_RETCODE_OK;
}

static long sample_of(const builtin_interfaces_msg_dds__Time_ *s)
{
    return lround(seconds(s) / DT);
}

dds_return_t dds_write(dds_entity_t writer, const void *data)
{
    entity *e = entity_of(writer);
    int r;
    if (!e || !e->writer) return DDS_RETCODE_ERROR;
    r = robot_of(e->name);
    if (e->type == &geometry_msgs_msg_dds__Twist__desc && r >= 0 && ends_with(e->name, "/cmd_vel")) {
        net.cmd_last[r] = *(const Twist *)data;
        ++net.cmds[r];
    } else if (e->type == &nav_msgs_msg_dds__Odometry__desc && r >= 0 && ends_with(e->name, "/estimate")) {
        const Odometry *m = data;
        if (sample_of(&m->header.stamp) == WATCHED) {
            net.estimate_watched[r] = *m;
            snprintf(net.child_watched[r], sizeof(net.child_watched[r]), "%s", m->child_frame_id);
        }
        ++net.estimates[r];
    } else if (e->type == &nav_msgs_msg_dds__Path__desc && r >= 0 && ends_with(e->name, "/plan")) {
        const Path *m = data;
        if (sample_of(&m->header.stamp) == WATCHED && m->poses._length == STAGES) {
            net.plan_watched[r] = *m;
            memcpy(net.plan_poses[r], m->poses._buffer, sizeof(net.plan_poses[r]));
        }
        ++net.plans[r];
    } else if (e->type == &mrsgen_msgs_msg_dds__StationDiagnostics__desc
               && strcmp(e->name, "rt/station/diagnostics") == 0) {
        const Diagnostics *m = data;
        net.diag_last = *m;
        if (m->estimator_status._length == M) memcpy(net.diag_status, m->estimator_status._buffer, sizeof(net.diag_status));
        if (m->lost._length == M) memcpy(net.diag_lost, m->lost._buffer, sizeof(net.diag_lost));
        ++net.diagnostics;
    } else {
        return DDS_RETCODE_ERROR;
    }
    return DDS_RETCODE_OK;
}

/* ---- helpers: a fresh node, stderr captured */

static void fresh_node(void)
{
    memset(&the_node, 0, sizeof(the_node));
    stop_signal = 0;
    fail_control = 0;
    reset_net();
}

static int saved_stderr = -1;
static FILE *captured = NULL;

static void capture_stderr(void)
{
    fflush(stderr);
    captured = tmpfile();
    saved_stderr = dup(2);
    dup2(fileno(captured), 2);
}

/* Back to the real stderr; the lines written meanwhile (at most 8, into text). */
static int captured_lines(char text[8][512])
{
    int n = 0;
    fflush(stderr);
    dup2(saved_stderr, 2);
    close(saved_stderr);
    rewind(captured);
    while (n < 8 && fgets(text[n], 512, captured)) ++n;
    fclose(captured);
    return n;
}

/* ---- the checks */

static void test_the_command_line(void)
{
    static const char *const bad[][3] = {
        { "--bogus", NULL, NULL }, { "--speed", "0", NULL }, { "--steps", "11", NULL }, { "--steps", "0", NULL },
        { "--window", "1", NULL }, { "--domain", "x", NULL }, { "--domain", "233", NULL }, { "--record", NULL, NULL },
        { "--priority", "100", NULL }, { "--lost-after", "-1", NULL }, { "--end", "nan", NULL },
        { "--steps", "3x", NULL }, { "--speed", "", NULL },
    };
    options o;
    char text[8][512];
    char *defaults[] = { "toy_node", NULL };
    char *all[] = { "toy_node", "--mhe", "--domain", "7", "--speed", "2.5", "--window", "0.25", "--lost-after", "0",
                    "--steps", "4", "--end", "3.5", "--priority", "0", "--handshake", "--record", "r.jsonl", NULL };
    size_t b;
    unsetenv("ROS_DOMAIN_ID");
    CHECK(parse(1, defaults, &o));
    CHECK_INT(o.estimate, MRS_ESTIMATE_EKF);   /* the spec's */
    CHECK_INT(o.domain, 0);
    CHECK_INT(o.lost_after, NODE_LOST_AFTER);
    CHECK_INT(o.steps, NODE_STEPS);
    CHECK_INT(o.handshake, 0);
    CHECK_INT(o.priority, 0);
    CHECK(o.speed == 1.0 && o.window == NODE_WINDOW && o.end < 0.0 && o.record == NULL);
    CHECK(parse(19, all, &o));
    CHECK_INT(o.estimate, MRS_ESTIMATE_MHE);
    CHECK_INT(o.domain, 7);
    CHECK_INT(o.lost_after, 0);
    CHECK_INT(o.steps, 4);
    CHECK_INT(o.handshake, 1);
    CHECK(o.speed == 2.5 && o.window == 0.25 && o.end == 3.5 && o.record && strcmp(o.record, "r.jsonl") == 0);
    setenv("ROS_DOMAIN_ID", "42", 1);
    CHECK(parse(1, defaults, &o));
    CHECK_INT(o.domain, 42);
    setenv("ROS_DOMAIN_ID", "", 1);   /* empty: as unset */
    CHECK(parse(1, defaults, &o));
    CHECK_INT(o.domain, 0);
    setenv("ROS_DOMAIN_ID", "300", 1);
    capture_stderr();
    CHECK(!parse(1, defaults, &o));
    CHECK_INT(captured_lines(text), 1);
    CHECK(strstr(text[0], "ROS_DOMAIN_ID=300") != NULL);
    unsetenv("ROS_DOMAIN_ID");
    for (b = 0; b < sizeof(bad) / sizeof(bad[0]); ++b) {   /* one line each, the usage in it */
        char *argv[4] = { "toy_node", NULL, NULL, NULL };
        int argc = 1, n;
        while (argc < 3 && bad[b][argc - 1]) {
            argv[argc] = (char *)bad[b][argc - 1];
            ++argc;
        }
        capture_stderr();
        CHECK(!parse(argc, argv, &o));
        n = captured_lines(text);
        CHECK_INT(n, 1);
        CHECK(n == 1 && strstr(text[0], "usage: toy_node") != NULL && strstr(text[0], bad[b][0]) != NULL);
    }
}

static void test_stamps_and_slots(void)
{
    builtin_interfaces_msg_dds__Time_ s;
    Twist tw;
    geometry_msgs_msg_dds__Pose_ pose;
    const double x[NX] = { 1.5, -2.0, 0.8 };
    int slot;
    stamp(&s, 12.25);
    CHECK_INT(s.sec, 12);
    CHECK_INT(s.nanosec, 250000000);
    CHECK(seconds(&s) == 12.25);
    stamp(&s, 2.0 - 1e-10);   /* rounds to a whole second: held at its last nanosecond */
    CHECK_INT(s.sec, 1);
    CHECK_INT(s.nanosec, 999999999);
    stamp(&s, 0.7);
    CHECK_NEAR(seconds(&s), 0.7, 1e-15);
    CHECK_INT(lround(seconds(&s) / DT), 7);
    memset(&tw, 0, sizeof(tw));
    for (slot = 0; slot < 6; ++slot) twist_set(&tw, slot, 10.0 + slot);
    CHECK(tw.linear.x == 10.0 && tw.linear.y == 11.0 && tw.linear.z == 12.0);
    CHECK(tw.angular.x == 13.0 && tw.angular.y == 14.0 && tw.angular.z == 15.0);
    for (slot = 0; slot < 6; ++slot) CHECK(twist_get(&tw, slot) == 10.0 + slot);
    pose_of(x, &pose);   /* x y phi: position x y, yaw phi */
    CHECK(pose.position.x == 1.5 && pose.position.y == -2.0 && pose.position.z == 0.0);
    CHECK(pose.orientation.x == 0.0 && pose.orientation.y == 0.0);
    CHECK_NEAR(pose.orientation.z, sin(0.4), 1e-15);
    CHECK_NEAR(pose.orientation.w, cos(0.4), 1e-15);
}

static void test_the_inboxes(void)
{
    node *nd = &the_node;
    team_clock c;
    const double y0[VALUES] = { 1.0, 0.5, 0.0, 0.0 }, y1[VALUES] = { 2.0, -0.5, 0.0, 0.0 };
    const double u0[VALUES] = { 0.2, 0.1, 0.0, 0.0 }, xi[VALUES] = { 0.3, 0.0, 0.0, 0.0 };
    int i, j;
    fresh_node();
    for (i = 0; i < SOURCES; ++i)
        for (j = 0; j < RING; ++j) nd->box[i].sample[j] = -1;
    nd->taken = -1;
    c.start = monotonic();
    c.speed = 1.0;
    /* k = 0 waits for every measurement, no odometry */
    file_message(nd, &c, 1, 0.0, y0, NYR(0));
    CHECK(!complete(nd, 0));
    file_message(nd, &c, 3, 0.0, y1, NYR(1));
    CHECK(complete(nd, 0));
    take(nd, 0);
    CHECK(nd->y_valid[0] && nd->y_valid[1] && !nd->odometry_valid[0] && !nd->odometry_valid[1]);
    CHECK(nd->y[0] == 1.0 && nd->y[1] == 0.5 && nd->y[NY] == 2.0 && nd->y[NY + 1] == -0.5);
    CHECK_INT(nd->taken, 0);
    /* k = 1: measurements, odometry and the observer's; a lost robot is not waited for */
    file_message(nd, &c, 1, DT, y0, NYR(0));
    file_message(nd, &c, 0, DT, u0, NUR(0));
    file_message(nd, &c, 2 * M, DT, xi, NXI);
    CHECK(!complete(nd, 1));
    nd->was_lost[1] = 1;
    CHECK(complete(nd, 1));
    nd->was_lost[1] = 0;
    file_message(nd, &c, 3, 1.04 * DT, y1, NYR(1));   /* a stamp rounds to its sample */
    CHECK(!complete(nd, 1));                          /* robot 1's odometry is missing */
    file_message(nd, &c, 2, DT, u0, NUR(1));
    CHECK(complete(nd, 1));
    /* too early (beyond the ring), late, outside the run: counted, not kept */
    file_message(nd, &c, 1, (RING + 1) * DT, y0, NYR(0));   /* taken 0: samples 1..RING are kept */
    CHECK(!has(nd, 1, RING + 1));
    file_message(nd, &c, 1, RING * DT, y0, NYR(0));
    CHECK(has(nd, 1, RING));
    take(nd, 1);
    CHECK(nd->odometry_valid[0] && nd->odometry_valid[1] && nd->u_odometry[0] == 0.2 && nd->u_odometry[NU + 1] == 0.1);
    file_message(nd, &c, 1, DT, y0, NYR(0));
    file_message(nd, &c, 1, -1.0, y0, NYR(0));
    file_message(nd, &c, 1, 2e9, y0, NYR(0));
    CHECK_INT(nd->box[1].received, 7);
    CHECK_INT(nd->box[1].late, 3);
    CHECK_INT(nd->n_arrivals, 12);
    CHECK(nd->arrivals[11].src == 1 && nd->arrivals[11].late == 1 && nd->arrivals[0].late == 0);
    CHECK(has(nd, 1, RING));   /* a later sample's message stays until its sample is taken */
    take(nd, 2);
    CHECK(!nd->y_valid[0] && !nd->y_valid[1] && has(nd, 1, RING));
}

/* The record's lines (at most 64 of 4096 characters). */
static int read_lines(const char *path, char lines[64][4096])
{
    FILE *f = fopen(path, "r");
    int n = 0;
    if (!f) return -1;
    while (n < 64 && fgets(lines[n], 4096, f)) ++n;
    fclose(f);
    return n;
}

static void test_a_run(void)
{
    static char lines[64][4096];
    char text[8][512], want[64];
    builtin_interfaces_msg_dds__Time_ last_observer;
    char path[] = "/tmp/test_node_record_XXXXXX";
    char steps[8], *argv[] = { "toy_node", "--speed", "50", "--steps", steps, "--record", path, NULL };
    const int fd = mkstemp(path);
    int n, i, a, b, samples = 0, lost = 0, found = 0;
    const char *end = NULL, *sample_line[NODE_STEPS + 1] = { NULL };
    CHECK(fd >= 0);
    if (fd < 0) return;
    close(fd);
    snprintf(steps, sizeof(steps), "%d", NODE_STEPS);
    fresh_node();
    net.silent_from[1] = 5;   /* robot B answers nothing from sample 5 on: lost after 3 samples */
    capture_stderr();
    CHECK_INT(node_main(7, argv), 0);
    n = captured_lines(text);
    CHECK(n == 1 && starts_with(text[0], "mrs_node: 11 samples, "));
    /* the station was set up and given what came, from the right topics and slots */
    CHECK_INT(the_node.station.estimate, MRS_ESTIMATE_EKF);
    CHECK_INT(the_node.station.control, MRS_CONTROL_NMPC);
    CHECK_INT(the_node.station.lost_after, NODE_LOST_AFTER);
    CHECK_INT(the_node.station.steps, NODE_STEPS);   /* samples 0..9 stepped, 10 only estimated */
    CHECK_INT(the_node.station.estimates, 1);
    CHECK_INT(the_node.station.prepares, NODE_STEPS);
    CHECK(the_node.station.xi[0] == 0.3 && the_node.station.xi[1] == 0.05);
    CHECK_NEAR(the_node.station.observer_t, NODE_STEPS * DT, 1e-12);
    CHECK_NEAR(the_node.station.heard[0], NODE_STEPS * DT, 1e-12);
    CHECK_NEAR(the_node.station.heard[1], 4 * DT, 1e-12);
    CHECK_NEAR(the_node.station.y[0], 1.0 + 0.01 * NODE_STEPS, 1e-12);   /* A's range, bearing at k = 10 */
    CHECK_NEAR(the_node.station.y[1], 0.1, 1e-12);
    CHECK(the_node.station.y_valid[0] && !the_node.station.y_valid[1]);
    CHECK(the_node.station.y[NY] == 0.0 && the_node.station.y[NY + 1] == 0.0);
    CHECK(the_node.station.odometry_valid[0] && !the_node.station.odometry_valid[1]);
    CHECK_NEAR(the_node.station.u_odometry[0], 0.1 + 0.001 * NODE_STEPS, 1e-12);   /* linear x, angular z */
    CHECK_NEAR(the_node.station.u_odometry[1], -0.02 * NODE_STEPS, 1e-12);
    CHECK(the_node.station.lost[1] && !the_node.station.lost[0]);
    /* what it wrote: commands each stepped sample, estimates each sample, plans each stepped one */
    for (i = 0; i < M; ++i) {
        const Odometry *e = &net.estimate_watched[i];
        const double x[NX] = { 1.0 + i, 2.0 + i, 0.5 * (i + 1) };
        CHECK_INT(net.cmds[i], NODE_STEPS);
        CHECK_INT(net.estimates[i], NODE_STEPS + 1);
        CHECK_INT(net.plans[i], NODE_STEPS);
        CHECK(net.cmd_last[i].linear.x == 0.5 + i && net.cmd_last[i].angular.z == -0.25 * (i + 1));
        CHECK(net.cmd_last[i].linear.y == 0.0 && net.cmd_last[i].linear.z == 0.0);
        CHECK(net.cmd_last[i].angular.x == 0.0 && net.cmd_last[i].angular.y == 0.0);
        CHECK(strcmp(net.child_watched[i], i ? "B/base_link" : "A/base_link") == 0);
        CHECK(e->header.frame_id && strcmp(e->header.frame_id, "observer") == 0);
        CHECK(e->pose.pose.position.x == x[0] && e->pose.pose.position.y == x[1] && e->pose.pose.position.z == 0.0);
        CHECK_NEAR(e->pose.pose.orientation.z, sin(x[2] / 2), 1e-15);
        CHECK_NEAR(e->pose.pose.orientation.w, cos(x[2] / 2), 1e-15);
        for (a = 0; a < 6; ++a)
            for (b = 0; b < 6; ++b) {   /* states x y phi at pose slots 0 1 5 */
                const int sa = a == 5 ? 2 : a < 2 ? a : -1, sb = b == 5 ? 2 : b < 2 ? b : -1;
                const double want = sa >= 0 && sb >= 0 ? 100.0 * i + 10.0 * sa + sb + 1.0 : 0.0;
                CHECK(e->pose.covariance[6 * a + b] == want);
            }
        CHECK(e->twist.twist.linear.x == 0.5 + i && e->twist.twist.angular.z == -0.25 * (i + 1));
        CHECK_INT(net.plan_watched[i].poses._length, STAGES);
        CHECK(!net.plan_watched[i].poses._release);
        CHECK_INT(sample_of(&net.plan_watched[i].header.stamp), WATCHED);
        for (a = 0; a < STAGES; ++a) {   /* stage j at t + j dt, from the plan's stage j */
            const PoseStamped *p = &net.plan_poses[i][a];
            CHECK_INT(sample_of(&p->header.stamp), WATCHED + a);
            CHECK(p->pose.position.x == 1000.0 * a + 100.0 * i && p->pose.position.y == 1000.0 * a + 100.0 * i + 1);
            CHECK_NEAR(p->pose.orientation.z, sin((1000.0 * a + 100.0 * i + 2) / 2), 1e-15);
        }
    }
    CHECK_INT(net.diagnostics, NODE_STEPS + 1);
    CHECK_INT(net.diag_last.sample, NODE_STEPS);
    CHECK_INT(sample_of(&net.diag_last.header.stamp), NODE_STEPS);
    CHECK(strcmp(net.diag_last.header.frame_id, "observer") == 0);
    CHECK_INT(net.diag_last.control_status, MRS_CAPPED);
    CHECK_INT(net.diag_last.replans, 7);
    CHECK_INT(net.diag_last.capped_samples, 2);
    CHECK(net.diag_status[0] == MRS_OK && net.diag_status[1] == MRS_NOT_STARTED);
    CHECK(!net.diag_lost[0] && net.diag_lost[1]);
    CHECK_NEAR(net.diag_last.step_ms, 2e-3, 1e-12);
    CHECK_NEAR(net.diag_last.prepare_ms, 1e-3, 1e-12);
    CHECK_INT(net.deleted, 1);
    CHECK_INT(net.attached, SOURCES);
    /* the record: a line a sample, B's lost event, the run's counts */
    n = read_lines(path, lines);
    remove(path);
    for (i = 0; i < n; ++i) {
        if (starts_with(lines[i], "{\"k\":")) {
            CHECK(atol(lines[i] + 5) == samples);
            if (samples <= NODE_STEPS) sample_line[samples] = lines[i];
            ++samples;
        }
        if (starts_with(lines[i], "{\"event\":\"lost\",\"robot\":\"B\",\"lost_at_s\":0.80000000000000004,"
                                  "\"last_heard_s\":0.4")) {
            CHECK(strstr(lines[i], ",\"last_known\":[2,3,1]}\n") != NULL);
            ++lost;
        }
        if (starts_with(lines[i], "{\"event\":\"found\"")) ++found;
        if (starts_with(lines[i], "{\"end\":true,")) end = lines[i];
    }
    CHECK_INT(samples, NODE_STEPS + 1);
    CHECK_INT(lost, 1);
    CHECK_INT(found, 0);
    CHECK(n == NODE_STEPS + 3 && end == lines[n - 1]);
    CHECK(strstr(lines[0], ",\"y\":[1,0.10000000000000001,2,0.20000000000000001],\"y_valid\":[1,1],"
                           "\"odometry_valid\":[0,0],\"observer_stamp\":-1,\"x\":[1,2,0.5,2,3,1],") != NULL);
    CHECK(strstr(lines[0], ",\"u\":[0.5,-0.25,1.5,-0.5],\"plan\":[0,1,2,100,101,102,1000,") != NULL);
    CHECK(strstr(lines[0], ",\"control_status\":23,\"times\":[") != NULL);
    CHECK(strstr(lines[0], ",\"estimator_times\":[9.9999999999999995e-07,1.9999999999999999e-06],\"arrivals\":[[") != NULL);
    CHECK(sample_line[0] == lines[0] && sample_line[NODE_STEPS] == lines[n - 2]);
    CHECK(sample_line[NODE_STEPS] && strstr(sample_line[NODE_STEPS], "\"u\":") == NULL);   /* the last sample is only estimated */
    stamp(&last_observer, (NODE_STEPS - 1) * DT);   /* the newest observer odometry at sample 9: its */
    snprintf(want, sizeof(want), ",\"observer_stamp\":%.17g,", seconds(&last_observer));
    CHECK(sample_line[NODE_STEPS - 1] && strstr(sample_line[NODE_STEPS - 1], want) != NULL);
    CHECK(end && strstr(end, "{\"end\":true,\"stopped\":false,\"deadline_misses\":") == end);
    CHECK(end && strstr(end, ",\"controller_failures\":0,\"estimator_failures\":0,\"controller_relaxations\":5,"
                             "\"controller_replans\":7,\"turn_restarts\":1,\"capped_samples\":2,"
                             "\"longest_capped_run\":3,\"degraded_samples\":4,\"arrivals_dropped\":0,"
                             "\"gated\":[1,2],\"still_samples\":[0,10],\"held\":[2,3],\"reacquired\":[3,4],"
                             "\"sent_commands\":[10,10],\"received\":[10,12,4,5,10],\"late\":[0,1,0,0,0]}\n") != NULL);
}

static void test_exit_statuses(void)
{
    char text[8][512];
    char *short_run[] = { "toy_node", "--speed", "100", "--steps", "2", NULL };
    char *bad[] = { "toy_node", "--steps", "99", NULL };
    int n;
    fresh_node();
    fail_control = 1;   /* a solver failed: 1 */
    capture_stderr();
    CHECK_INT(node_main(5, short_run), 1);
    n = captured_lines(text);
    CHECK(n == 1 && starts_with(text[0], "mrs_node: 3 samples, ") && strstr(text[0], "solver failures 1,"));
    fresh_node();
    net.fail_participant = 1;   /* no DDS: 1, one line */
    capture_stderr();
    CHECK_INT(node_main(5, short_run), 1);
    n = captured_lines(text);
    CHECK(n == 1 && starts_with(text[0], "mrs_node: no DDS participant on domain 0: "));
    fresh_node();
    capture_stderr();
    CHECK_INT(node_main(3, bad), 2);   /* a bad command line: 2 */
    CHECK_INT(captured_lines(text), 1);
    CHECK_INT(net.n, 0);   /* nothing was opened */
}

int main(void)
{
    test_the_command_line();
    test_stamps_and_slots();
    test_the_inboxes();
    test_a_run();
    test_exit_statuses();
    return check_report("test_node");
}
