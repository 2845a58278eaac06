/* four_turning_seconds() for the clock chosen in four_turning_timer.h (hosted by default). */
#if !defined(FOUR_TURNING_TIMER_SYSTICK) && !defined(FOUR_TURNING_TIMER_EXTERNAL) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif
#include "four_turning_timer.h"

#if defined(FOUR_TURNING_TIMER_EXTERNAL)

typedef int four_turning_timer_external;   /* the program's own four_turning_seconds(); ISO C wants a declaration */

#elif defined(FOUR_TURNING_TIMER_SYSTICK)

#include <stdint.h>

#ifndef FOUR_TURNING_TIMER_HZ
#define FOUR_TURNING_TIMER_HZ 25000000.0
#endif
#define FOUR_TURNING_SYST_CSR (*(volatile uint32_t *)0xE000E010u)   /* control and status */
#define FOUR_TURNING_SYST_RVR (*(volatile uint32_t *)0xE000E014u)   /* reload value */
#define FOUR_TURNING_SYST_CVR (*(volatile uint32_t *)0xE000E018u)   /* current value (counts down) */

double four_turning_seconds(void)
{
    /* the counter widened by its readings: the one piece of state of the package outside a
     * workspace, as there is one SysTick */
    static uint32_t last;
    static uint64_t ticks;
    uint32_t now, period;
    if (!(FOUR_TURNING_SYST_CSR & 1u)) {
        FOUR_TURNING_SYST_RVR = 0xFFFFFFu;
        FOUR_TURNING_SYST_CVR = 0u;
        FOUR_TURNING_SYST_CSR = 5u;                    /* enabled, the processor clock, no interrupt */
        last = FOUR_TURNING_SYST_CVR;
    }
    period = (FOUR_TURNING_SYST_RVR & 0xFFFFFFu) + 1u;
    now = FOUR_TURNING_SYST_CVR & 0xFFFFFFu;
    ticks += (last >= now ? last - now : last + period - now) % period;
    last = now;
    return (double)ticks / FOUR_TURNING_TIMER_HZ;
}

#else

#include <time.h>

double four_turning_seconds(void)
{
#if defined(CLOCK_MONOTONIC)
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#else
    return (double)clock() / (double)CLOCKS_PER_SEC;
#endif
}

#endif
