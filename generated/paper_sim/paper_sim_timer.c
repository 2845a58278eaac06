/* paper_sim_seconds() for the clock chosen in paper_sim_timer.h (hosted by default). */
#if !defined(PAPER_SIM_TIMER_SYSTICK) && !defined(PAPER_SIM_TIMER_EXTERNAL) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif
#include "paper_sim_timer.h"

#if defined(PAPER_SIM_TIMER_EXTERNAL)

typedef int paper_sim_timer_external;   /* the program's own paper_sim_seconds(); ISO C wants a declaration */

#elif defined(PAPER_SIM_TIMER_SYSTICK)

#include <stdint.h>

#ifndef PAPER_SIM_TIMER_HZ
#define PAPER_SIM_TIMER_HZ 25000000.0
#endif
#define PAPER_SIM_SYST_CSR (*(volatile uint32_t *)0xE000E010u)   /* control and status */
#define PAPER_SIM_SYST_RVR (*(volatile uint32_t *)0xE000E014u)   /* reload value */
#define PAPER_SIM_SYST_CVR (*(volatile uint32_t *)0xE000E018u)   /* current value (counts down) */

double paper_sim_seconds(void)
{
    /* the counter widened by its readings: the one piece of state of the package outside a
     * workspace, as there is one SysTick */
    static uint32_t last;
    static uint64_t ticks;
    uint32_t now, period;
    if (!(PAPER_SIM_SYST_CSR & 1u)) {
        PAPER_SIM_SYST_RVR = 0xFFFFFFu;
        PAPER_SIM_SYST_CVR = 0u;
        PAPER_SIM_SYST_CSR = 5u;                    /* enabled, the processor clock, no interrupt */
        last = PAPER_SIM_SYST_CVR;
    }
    period = (PAPER_SIM_SYST_RVR & 0xFFFFFFu) + 1u;
    now = PAPER_SIM_SYST_CVR & 0xFFFFFFu;
    ticks += (last >= now ? last - now : last + period - now) % period;
    last = now;
    return (double)ticks / PAPER_SIM_TIMER_HZ;
}

#else

#include <time.h>

double paper_sim_seconds(void)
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
