/* Wall-clock timing of solver phases, read inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = mhe_vs_ekf_seconds();
 *     ... work ...
 *     ws->feedback_time = mhe_vs_ekf_seconds() - t0;
 */
#ifndef MHE_VS_EKF_TIMER_H
#define MHE_VS_EKF_TIMER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double mhe_vs_ekf_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
