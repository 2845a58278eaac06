/* turning_observer_seconds() for the clock chosen in turning_observer_timer.h (hosted by default). */
#if !defined(TURNING_OBSERVER_TIMER_SYSTICK) && !defined(TURNING_OBSERVER_TIMER_EXTERNAL) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif
#include "turning_observer_timer.h"

#if defined(TURNING_OBSERVER_TIMER_EXTERNAL)

typedef int turning_observer_timer_external;   /* the program's own turning_observer_seconds(); ISO C wants a declaration */

#elif defined(TURNING_OBSERVER_TIMER_SYSTICK)

#include <stdint.h>

#ifndef TURNING_OBSERVER_TIMER_HZ
#define TURNING_OBSERVER_TIMER_HZ 25000000.0
#endif
#define TURNING_OBSERVER_SYST_CSR (*(volatile uint32_t *)0xE000E010u)   /* control and status */
#define TURNING_OBSERVER_SYST_RVR (*(volatile uint32_t *)0xE000E014u)   /* reload value */
#define TURNING_OBSERVER_SYST_CVR (*(volatile uint32_t *)0xE000E018u)   /* current value (counts down) */

double turning_observer_seconds(void)
{
    /* the counter widened by its readings: the one piece of state of the package outside a
     * workspace, as there is one SysTick */
    static uint32_t last;
    static uint64_t ticks;
    uint32_t now, period;
    if (!(TURNING_OBSERVER_SYST_CSR & 1u)) {
        TURNING_OBSERVER_SYST_RVR = 0xFFFFFFu;
        TURNING_OBSERVER_SYST_CVR = 0u;
        TURNING_OBSERVER_SYST_CSR = 5u;                    /* enabled, the processor clock, no interrupt */
        last = TURNING_OBSERVER_SYST_CVR;
    }
    period = (TURNING_OBSERVER_SYST_RVR & 0xFFFFFFu) + 1u;
    now = TURNING_OBSERVER_SYST_CVR & 0xFFFFFFu;
    ticks += (last >= now ? last - now : last + period - now) % period;
    last = now;
    return (double)ticks / TURNING_OBSERVER_TIMER_HZ;
}

#else

#include <time.h>

double turning_observer_seconds(void)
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
