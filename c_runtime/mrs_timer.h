/* Wall-clock timing of solver phases, read inside C so Python's overhead is not counted. */
#ifndef MRS_TIMER_H
#define MRS_TIMER_H

/* Seconds from an arbitrary fixed point (monotonic where the platform has it). */
double mrs_seconds(void);

#endif
