/* Wall-clock timing of solver phases, read inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = four_turning_seconds();
 *     ... work ...
 *     ws->feedback_time = four_turning_seconds() - t0;
 */
#ifndef FOUR_TURNING_TIMER_H
#define FOUR_TURNING_TIMER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double four_turning_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
