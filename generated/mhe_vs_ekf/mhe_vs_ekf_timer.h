/* Wall-clock timing of solver phases, read inside C so Python's overhead is not counted. */
#ifndef MHE_VS_EKF_TIMER_H
#define MHE_VS_EKF_TIMER_H

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double mhe_vs_ekf_seconds(void);

#endif
