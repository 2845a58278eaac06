/* mixed_team_seconds() for the clock chosen in mixed_team_timer.h (hosted by default). */
#if !defined(MIXED_TEAM_TIMER_SYSTICK) && !defined(MIXED_TEAM_TIMER_EXTERNAL) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif
#include "mixed_team_timer.h"

#if defined(MIXED_TEAM_TIMER_EXTERNAL)

typedef int mixed_team_timer_external;   /* the program's own mixed_team_seconds(); ISO C wants a declaration */

#elif defined(MIXED_TEAM_TIMER_SYSTICK)

#include <stdint.h>

#ifndef MIXED_TEAM_TIMER_HZ
#define MIXED_TEAM_TIMER_HZ 25000000.0
#endif
#define MIXED_TEAM_SYST_CSR (*(volatile uint32_t *)0xE000E010u)   /* control and status */
#define MIXED_TEAM_SYST_RVR (*(volatile uint32_t *)0xE000E014u)   /* reload value */
#define MIXED_TEAM_SYST_CVR (*(volatile uint32_t *)0xE000E018u)   /* current value (counts down) */

double mixed_team_seconds(void)
{
    /* the counter widened by its readings: the one piece of state of the package outside a
     * workspace, as there is one SysTick */
    static uint32_t last;
    static uint64_t ticks;
    uint32_t now, period;
    if (!(MIXED_TEAM_SYST_CSR & 1u)) {
        MIXED_TEAM_SYST_RVR = 0xFFFFFFu;
        MIXED_TEAM_SYST_CVR = 0u;
        MIXED_TEAM_SYST_CSR = 5u;                    /* enabled, the processor clock, no interrupt */
        last = MIXED_TEAM_SYST_CVR;
    }
    period = (MIXED_TEAM_SYST_RVR & 0xFFFFFFu) + 1u;
    now = MIXED_TEAM_SYST_CVR & 0xFFFFFFu;
    ticks += (last >= now ? last - now : last + period - now) % period;
    last = now;
    return (double)ticks / MIXED_TEAM_TIMER_HZ;
}

#else

#include <time.h>

double mixed_team_seconds(void)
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
