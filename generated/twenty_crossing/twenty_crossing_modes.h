/* Run-time choices of the station: where the robots' states come from and what commands them.
 *
 * Usage:
 *     twenty_crossing_station_set_modes(&station, TWENTY_CROSSING_ESTIMATE_MHE, TWENTY_CROSSING_CONTROL_NMPC);
 */
#ifndef TWENTY_CROSSING_MODES_H
#define TWENTY_CROSSING_MODES_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum twenty_crossing_estimate {
    TWENTY_CROSSING_ESTIMATE_MHE = 0,       /* each robot's MHE, with heading hypotheses while it fills */
    TWENTY_CROSSING_ESTIMATE_EKF = 1,       /* each robot's EKF */
    TWENTY_CROSSING_ESTIMATE_EXTERNAL = 2   /* states given by the caller (motion capture, a simulation) */
};

enum twenty_crossing_control {
    TWENTY_CROSSING_CONTROL_NMPC = 0,       /* the team's NMPC */
    TWENTY_CROSSING_CONTROL_REFERENCE = 1   /* the reference speeds, no feedback */
};
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
