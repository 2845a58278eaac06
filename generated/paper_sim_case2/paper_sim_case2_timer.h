/* Wall-clock timing of solver phases, read inside C so Python's overhead is not counted. */
#ifndef PAPER_SIM_CASE2_TIMER_H
#define PAPER_SIM_CASE2_TIMER_H

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double paper_sim_case2_seconds(void);

#endif
