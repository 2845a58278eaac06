/* The clock of the solvers' own timing: every call records its time with turning_observer_seconds(), read
 * inside C so that a caller's overhead is not counted.
 *
 * Usage:
 *     const double t0 = turning_observer_seconds();
 *     ... work ...
 *     ws->feedback_time = turning_observer_seconds() - t0;
 *
 * Which clock is a compile-time choice (a -D flag when turning_observer_timer.c is compiled):
 *   (default)           hosted: clock_gettime(CLOCK_MONOTONIC), or clock() without it
 *   TURNING_OBSERVER_TIMER_SYSTICK   an Arm Cortex-M's SysTick counting the processor clock of TURNING_OBSERVER_TIMER_HZ
 *                       Hz (default 25000000, QEMU's MPS2 boards). It starts the counter when it
 *                       is off (free-running, reload 2^24 - 1) and reads it when a program runs
 *                       it already (modulo its reload). The 24-bit count is widened by the
 *                       calls themselves: a time spans at most one period of the counter
 *                       (2^24 / TURNING_OBSERVER_TIMER_HZ s: 0.67 s at 25 MHz, 78 ms at 216 MHz).
 *   TURNING_OBSERVER_TIMER_EXTERNAL  nothing here: the program defines `double turning_observer_seconds(void)`, the
 *                       robot's own timer (a cycle counter, a hardware timer, the RTOS clock).
 * Only differences of two readings are used: any fixed origin will do. */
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
