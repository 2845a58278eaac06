/* twenty_crossing_seconds() for the clock chosen in twenty_crossing_timer.h (hosted by default). */
#if !defined(TWENTY_CROSSING_TIMER_SYSTICK) && !defined(TWENTY_CROSSING_TIMER_EXTERNAL) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif
#include "twenty_crossing_timer.h"

#if defined(TWENTY_CROSSING_TIMER_EXTERNAL)

typedef int twenty_crossing_timer_external;   /* the program's own twenty_crossing_seconds(); ISO C wants a declaration */

#elif defined(TWENTY_CROSSING_TIMER_SYSTICK)

#include <stdint.h>

#ifndef TWENTY_CROSSING_TIMER_HZ
#define TWENTY_CROSSING_TIMER_HZ 25000000.0
#endif
#define TWENTY_CROSSING_SYST_CSR (*(volatile uint32_t *)0xE000E010u)   /* control and status */
#define TWENTY_CROSSING_SYST_RVR (*(volatile uint32_t *)0xE000E014u)   /* reload value */
#define TWENTY_CROSSING_SYST_CVR (*(volatile uint32_t *)0xE000E018u)   /* current value (counts down) */

double twenty_crossing_seconds(void)
{
    /* the counter widened by its readings: the one piece of state of the package outside a
     * workspace, as there is one SysTick */
    static uint32_t last;
    static uint64_t ticks;
    uint32_t now, period;
    if (!(TWENTY_CROSSING_SYST_CSR & 1u)) {
        TWENTY_CROSSING_SYST_RVR = 0xFFFFFFu;
        TWENTY_CROSSING_SYST_CVR = 0u;
        TWENTY_CROSSING_SYST_CSR = 5u;                    /* enabled, the processor clock, no interrupt */
        last = TWENTY_CROSSING_SYST_CVR;
    }
    period = (TWENTY_CROSSING_SYST_RVR & 0xFFFFFFu) + 1u;
    now = TWENTY_CROSSING_SYST_CVR & 0xFFFFFFu;
    ticks += (last >= now ? last - now : last + period - now) % period;
    last = now;
    return (double)ticks / TWENTY_CROSSING_TIMER_HZ;
}

#else

#include <time.h>

double twenty_crossing_seconds(void)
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
