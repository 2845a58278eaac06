/* Wall-clock timing of solver phases, read inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = mrs_seconds();
 *     ... work ...
 *     ws->feedback_time = mrs_seconds() - t0;
 */
#ifndef MRS_TIMER_H
#define MRS_TIMER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double mrs_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
