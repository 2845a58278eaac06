/* A stand-in for a package's generated <name>_station.h, for tests/c/test_example.c and
 * tests/c/test_node.c: the calls the example program (c_runtime/mrs_example.inc) and the station
 * node (c_runtime/mrs_node.inc) make, with the generated header's signatures, on a toy team of
 * two ground robots (x, y, phi; vx, wz; range, bearing). Their bodies are each test's: a station
 * that holds the true states and sends fixed speeds (the example's), one that records what it
 * was given and answers fixed numbers (the node's). */
#ifndef MRS_STATION_H
#define MRS_STATION_H

#include "mrs_modes.h"
#include "mrs_status.h"

#define MRS_STATION_M 2
#define MRS_STATION_NX 3
#define MRS_STATION_NU 2
#define MRS_STATION_NY 2
#define MRS_STATION_NXI 2
#define MRS_STATION_NXR(i) 3
#define MRS_STATION_STATE_SLOT(i, l) (l)
#define MRS_STATION_NUR(i) 2
#define MRS_STATION_UO(i) (2 * (i))
#define MRS_STATION_NYR(i) 2
#define MRS_NMPC_MNU 4
#define MRS_NMPC_N 3

typedef struct { double t; } mrs_nmpc;
typedef struct {
    mrs_nmpc nmpc;
    double x[MRS_STATION_M * MRS_STATION_NX];
    int estimate, steps, prepares;
    /* the node's (test_node.c): what it was told and given */
    int control, lost_after, heard_calls, observer_calls, estimates, failures;
    double heard[MRS_STATION_M], observer_t, xi[MRS_STATION_NXI];
    int lost[MRS_STATION_M];
    double lost_changed[MRS_STATION_M], last_t;
    double y[MRS_STATION_M * MRS_STATION_NY], u_odometry[MRS_STATION_M * MRS_STATION_NU];
    int y_valid[MRS_STATION_M], odometry_valid[MRS_STATION_M];
} mrs_station;

void mrs_station_init(mrs_station *st);
int mrs_station_set_modes(mrs_station *st, int estimate, int control);
int mrs_station_step(mrs_station *st, double t, const double *y, const int *y_valid, const double *u_odometry, const double *xi_odometry, const int *odometry_valid, double *u);
int mrs_station_step_with_states(mrs_station *st, double t, const double *x, const double *P, double *u);
int mrs_station_estimate(mrs_station *st, const double *y, const int *y_valid, const double *u_odometry, const double *xi_odometry, const int *odometry_valid);
int mrs_station_prepare(mrs_station *st);
void mrs_station_get_estimate(mrs_station const *st, double *x, double *P);
int mrs_station_estimator_status(mrs_station const *st, int robot);
int mrs_station_control_status(mrs_station const *st);
int mrs_station_replans(mrs_station const *st);
int mrs_station_control_failures(mrs_station const *st);
int mrs_station_estimator_failures(mrs_station const *st);
double mrs_station_step_time(mrs_station const *st);
double mrs_station_prepare_time(mrs_station const *st);
double mrs_station_estimator_time(mrs_station const *st, int robot);
double mrs_station_control_time(mrs_station const *st);
double mrs_station_nmpc_preparation_time(mrs_station const *st);
int mrs_station_lost(mrs_station const *st, int robot, int *lost, double *last_heard, double *changed_at, int *episodes);
mrs_nmpc *mrs_station_nmpc(mrs_station *st);
int mrs_station_heard(mrs_station *st, int robot, double t);
int mrs_station_set_lost_after(mrs_station *st, int samples);
int mrs_station_observer_odometry(mrs_station *st, double t, const double *xi);
int mrs_station_prepare_status(mrs_station const *st);
int mrs_station_turn_restarts(mrs_station const *st);
int mrs_station_capped_samples(mrs_station const *st);
int mrs_station_longest_capped_run(mrs_station const *st);
int mrs_station_degraded_samples(mrs_station const *st);
int mrs_station_still_samples(mrs_station const *st, int robot);
int mrs_station_data_counts(mrs_station const *st, int robot, int *gated, int *held, int *reacquired);
void mrs_nmpc_get(mrs_nmpc const *ws, double *u, double *x, double *u0);
int mrs_nmpc_relaxations(mrs_nmpc const *ws);
void mrs_nmpc_reference_at(mrs_nmpc const *ws, double t, double *xr, double *ur);
void mrs_nmpc_observer_speeds_at(mrs_nmpc const *ws, double t, double *xi);
int mrs_nmpc_simulate(mrs_nmpc const *ws, const double *x, const double *u, double t, double *xn);

#endif
