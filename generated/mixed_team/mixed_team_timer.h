/* Wall-clock timing of solver phases, read inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = mixed_team_seconds();
 *     ... work ...
 *     ws->feedback_time = mixed_team_seconds() - t0;
 */
#ifndef MIXED_TEAM_TIMER_H
#define MIXED_TEAM_TIMER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double mixed_team_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
