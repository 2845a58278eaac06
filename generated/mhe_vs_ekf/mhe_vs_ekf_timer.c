/* mhe_vs_ekf_seconds() for the clock chosen in mhe_vs_ekf_timer.h (hosted by default). */
#if !defined(MHE_VS_EKF_TIMER_SYSTICK) && !defined(MHE_VS_EKF_TIMER_EXTERNAL) && !defined(_POSIX_C_SOURCE)
#define _POSIX_C_SOURCE 199309L
#endif
#include "mhe_vs_ekf_timer.h"

#if defined(MHE_VS_EKF_TIMER_EXTERNAL)

typedef int mhe_vs_ekf_timer_external;   /* the program's own mhe_vs_ekf_seconds(); ISO C wants a declaration */

#elif defined(MHE_VS_EKF_TIMER_SYSTICK)

#include <stdint.h>

#ifndef MHE_VS_EKF_TIMER_HZ
#define MHE_VS_EKF_TIMER_HZ 25000000.0
#endif
#define MHE_VS_EKF_SYST_CSR (*(volatile uint32_t *)0xE000E010u)   /* control and status */
#define MHE_VS_EKF_SYST_RVR (*(volatile uint32_t *)0xE000E014u)   /* reload value */
#define MHE_VS_EKF_SYST_CVR (*(volatile uint32_t *)0xE000E018u)   /* current value (counts down) */

double mhe_vs_ekf_seconds(void)
{
    /* the counter widened by its readings: the one piece of state of the package outside a
     * workspace, as there is one SysTick */
    static uint32_t last;
    static uint64_t ticks;
    uint32_t now, period;
    if (!(MHE_VS_EKF_SYST_CSR & 1u)) {
        MHE_VS_EKF_SYST_RVR = 0xFFFFFFu;
        MHE_VS_EKF_SYST_CVR = 0u;
        MHE_VS_EKF_SYST_CSR = 5u;                    /* enabled, the processor clock, no interrupt */
        last = MHE_VS_EKF_SYST_CVR;
    }
    period = (MHE_VS_EKF_SYST_RVR & 0xFFFFFFu) + 1u;
    now = MHE_VS_EKF_SYST_CVR & 0xFFFFFFu;
    ticks += (last >= now ? last - now : last + period - now) % period;
    last = now;
    return (double)ticks / MHE_VS_EKF_TIMER_HZ;
}

#else

#include <time.h>

double mhe_vs_ekf_seconds(void)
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
