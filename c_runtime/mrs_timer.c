/* mrs_seconds() for the clock chosen in mrs_timer.h (hosted by default). */
#if !defined(MRS_TIMER_SYSTICK) && !defined(MRS_TIMER_EXTERNAL) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif
#include "mrs_timer.h"

#if defined(MRS_TIMER_EXTERNAL)

typedef int mrs_timer_external;   /* the program's own mrs_seconds(); ISO C wants a declaration */

#elif defined(MRS_TIMER_SYSTICK)

#include <stdint.h>

#ifndef MRS_TIMER_HZ
#define MRS_TIMER_HZ 25000000.0
#endif
#define MRS_SYST_CSR (*(volatile uint32_t *)0xE000E010u)   /* control and status */
#define MRS_SYST_RVR (*(volatile uint32_t *)0xE000E014u)   /* reload value */
#define MRS_SYST_CVR (*(volatile uint32_t *)0xE000E018u)   /* current value (counts down) */

double mrs_seconds(void)
{
    /* the counter widened by its readings: the one piece of state of the package outside a
     * workspace, as there is one SysTick */
    static uint32_t last;
    static uint64_t ticks;
    uint32_t now, period;
    if (!(MRS_SYST_CSR & 1u)) {
        MRS_SYST_RVR = 0xFFFFFFu;
        MRS_SYST_CVR = 0u;
        MRS_SYST_CSR = 5u;                    /* enabled, the processor clock, no interrupt */
        last = MRS_SYST_CVR;
    }
    period = (MRS_SYST_RVR & 0xFFFFFFu) + 1u;
    now = MRS_SYST_CVR & 0xFFFFFFu;
    ticks += (last >= now ? last - now : last + period - now) % period;
    last = now;
    return (double)ticks / MRS_TIMER_HZ;
}

#else

#include <time.h>

double mrs_seconds(void)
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
