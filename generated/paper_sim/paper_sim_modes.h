/* Run-time choices of the station: where the robots' states come from and what commands them.
 *
 * Usage:
 *     paper_sim_station_set_modes(&station, PAPER_SIM_ESTIMATE_MHE, PAPER_SIM_CONTROL_NMPC);
 */
#ifndef PAPER_SIM_MODES_H
#define PAPER_SIM_MODES_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
enum paper_sim_estimate {
    PAPER_SIM_ESTIMATE_MHE = 0,       /* each robot's MHE, with heading hypotheses while it fills */
    PAPER_SIM_ESTIMATE_EKF = 1,       /* each robot's EKF */
    PAPER_SIM_ESTIMATE_EXTERNAL = 2   /* states given by the caller (motion capture, a simulation) */
};

enum paper_sim_control {
    PAPER_SIM_CONTROL_NMPC = 0,       /* the team's NMPC */
    PAPER_SIM_CONTROL_REFERENCE = 1   /* the reference speeds, no feedback */
};
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
