/* Run-time choices of the station: where the robots' states come from and what commands them.
 *
 * Usage:
 *     mrs_station_set_modes(&station, MRS_ESTIMATE_MHE, MRS_CONTROL_NMPC);
 */
#ifndef MRS_MODES_H
#define MRS_MODES_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum mrs_estimate {
    MRS_ESTIMATE_MHE = 0,       /* each robot's MHE, with heading hypotheses while it fills */
    MRS_ESTIMATE_EKF = 1,       /* each robot's EKF */
    MRS_ESTIMATE_EXTERNAL = 2   /* states given by the caller (motion capture, a simulation) */
};

enum mrs_control {
    MRS_CONTROL_NMPC = 0,       /* the team's NMPC */
    MRS_CONTROL_REFERENCE = 1   /* the reference speeds, no feedback */
};
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
