/* Run-time choices of the station: where the robots' states come from and what commands them.
 *
 * Usage:
 *     mhe_vs_ekf_station_set_modes(&station, MHE_VS_EKF_ESTIMATE_MHE, MHE_VS_EKF_CONTROL_NMPC);
 */
#ifndef MHE_VS_EKF_MODES_H
#define MHE_VS_EKF_MODES_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum mhe_vs_ekf_estimate {
    MHE_VS_EKF_ESTIMATE_MHE = 0,       /* each robot's MHE, with heading hypotheses while it fills */
    MHE_VS_EKF_ESTIMATE_EKF = 1,       /* each robot's EKF */
    MHE_VS_EKF_ESTIMATE_EXTERNAL = 2   /* states given by the caller (motion capture, a simulation) */
};

enum mhe_vs_ekf_control {
    MHE_VS_EKF_CONTROL_NMPC = 0,       /* the team's NMPC */
    MHE_VS_EKF_CONTROL_REFERENCE = 1   /* the reference speeds, no feedback */
};
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
