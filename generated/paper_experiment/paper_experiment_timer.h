/* Wall-clock timing of solver phases, read inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = paper_experiment_seconds();
 *     ... work ...
 *     ws->feedback_time = paper_experiment_seconds() - t0;
 */
#ifndef PAPER_EXPERIMENT_TIMER_H
#define PAPER_EXPERIMENT_TIMER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double paper_experiment_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
