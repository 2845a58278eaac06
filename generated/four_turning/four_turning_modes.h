/* Run-time choices of the station: where the robots' states come from and what commands them.
 *
 * Usage:
 *     four_turning_station_set_modes(&station, FOUR_TURNING_ESTIMATE_MHE, FOUR_TURNING_CONTROL_NMPC);
 */
#ifndef FOUR_TURNING_MODES_H
#define FOUR_TURNING_MODES_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum four_turning_estimate {
    FOUR_TURNING_ESTIMATE_MHE = 0,       /* each robot's MHE, with heading hypotheses while it fills */
    FOUR_TURNING_ESTIMATE_EKF = 1,       /* each robot's EKF */
    FOUR_TURNING_ESTIMATE_EXTERNAL = 2   /* states given by the caller (motion capture, a simulation) */
};

enum four_turning_control {
    FOUR_TURNING_CONTROL_NMPC = 0,       /* the team's NMPC */
    FOUR_TURNING_CONTROL_REFERENCE = 1   /* the reference speeds, no feedback */
};
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
