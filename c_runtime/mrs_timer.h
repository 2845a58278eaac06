/* The clock of the solvers' own timing: every call records its time with mrs_seconds(), read
 * inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = mrs_seconds();
 *     ... work ...
 *     ws->feedback_time = mrs_seconds() - t0;
 *
 * Which clock is a compile-time choice (a -D flag when mrs_timer.c is compiled):
 *   (default)           hosted: clock_gettime(CLOCK_MONOTONIC), or clock() without it
 *   MRS_TIMER_SYSTICK   an Arm Cortex-M's SysTick counting the processor clock of MRS_TIMER_HZ
 *                       Hz (default 25000000, QEMU's MPS2 boards). It starts the counter when it
 *                       is off (free-running, reload 2^24 - 1) and reads it when a program runs
 *                       it already (modulo its reload). The 24-bit count is widened by the
 *                       calls themselves: a time spans at most one period of the counter
 *                       (2^24 / MRS_TIMER_HZ s: 0.67 s at 25 MHz, 78 ms at 216 MHz).
 *   MRS_TIMER_EXTERNAL  nothing here: the program defines `double mrs_seconds(void)`, the
 *                       robot's own timer (a cycle counter, a hardware timer, the RTOS clock).
 * Only differences of two readings are used: any fixed origin will do. */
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
