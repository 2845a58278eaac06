/* Wall-clock timing of solver phases, read inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = turning_observer_seconds();
 *     ... work ...
 *     ws->feedback_time = turning_observer_seconds() - t0;
 */
#ifndef TURNING_OBSERVER_TIMER_H
#define TURNING_OBSERVER_TIMER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double turning_observer_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
