/* Run-time choices of the station: where the robots' states come from and what commands them.
 *
 * Usage:
 *     mixed_team_station_set_modes(&station, MIXED_TEAM_ESTIMATE_MHE, MIXED_TEAM_CONTROL_NMPC);
 */
#ifndef MIXED_TEAM_MODES_H
#define MIXED_TEAM_MODES_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum mixed_team_estimate {
    MIXED_TEAM_ESTIMATE_MHE = 0,       /* each robot's MHE, with heading hypotheses while it fills */
    MIXED_TEAM_ESTIMATE_EKF = 1,       /* each robot's EKF */
    MIXED_TEAM_ESTIMATE_EXTERNAL = 2   /* states given by the caller (motion capture, a simulation) */
};

enum mixed_team_control {
    MIXED_TEAM_CONTROL_NMPC = 0,       /* the team's NMPC */
    MIXED_TEAM_CONTROL_REFERENCE = 1   /* the reference speeds, no feedback */
};
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
