/* Wall-clock timing of solver phases, read inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = twenty_crossing_seconds();
 *     ... work ...
 *     ws->feedback_time = twenty_crossing_seconds() - t0;
 */
#ifndef TWENTY_CROSSING_TIMER_H
#define TWENTY_CROSSING_TIMER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double twenty_crossing_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
