/* Run-time choices of the station: where the robots' states come from and what commands them.
 *
 * Usage:
 *     turning_observer_station_set_modes(&station, TURNING_OBSERVER_ESTIMATE_MHE, TURNING_OBSERVER_CONTROL_NMPC);
 */
#ifndef TURNING_OBSERVER_MODES_H
#define TURNING_OBSERVER_MODES_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum turning_observer_estimate {
    TURNING_OBSERVER_ESTIMATE_MHE = 0,       /* each robot's MHE, with heading hypotheses while it fills */
    TURNING_OBSERVER_ESTIMATE_EKF = 1,       /* each robot's EKF */
    TURNING_OBSERVER_ESTIMATE_EXTERNAL = 2   /* states given by the caller (motion capture, a simulation) */
};

enum turning_observer_control {
    TURNING_OBSERVER_CONTROL_NMPC = 0,       /* the team's NMPC */
    TURNING_OBSERVER_CONTROL_REFERENCE = 1   /* the reference speeds, no feedback */
};
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
