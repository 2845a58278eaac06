/* The innovation gate of the estimators: a chi-square test of a measurement's innovation on its
 * predicted covariance, and the state that keeps the gate from locking an estimate out. Header
 * only (the workspaces hold an turning_observer_gate_state).
 *
 * Usage (S = L L' the innovation covariance, nu the innovation):
 *     if (turning_observer_gate(&ws->gate, NY, L, nu, threshold)) ... treat the measurement as missing
 */
#ifndef TURNING_OBSERVER_GATE_H
#define TURNING_OBSERVER_GATE_H

#ifdef __cplusplus
extern "C" {
#endif

/* The chi-square innovation gate: 1 when nu' S^-1 nu > threshold for S = L L' (L from
 * turning_observer_cholesky, n x n); threshold 0: no gate (never 1). A forward substitution, no solve. */
static inline int turning_observer_gated(int n, const double *L, const double *nu, double threshold)
{
    double z[16], d2 = 0.0; /* measurement vectors have at most 3 rows */
    int i, l;
    if (!(threshold > 0.0) || n > 16) return 0;
    for (i = 0; i < n; ++i) {
        double s = nu[i];
        for (l = 0; l < i; ++l) s -= L[i * n + l] * z[l];
        z[i] = s / L[i * n + i];
        d2 += z[i] * z[i];
    }
    return !(d2 <= threshold); /* NaN counts as an outlier */
}

/* The gate refuses at most this many measurements in a row. One more outside it means the
 * estimate is off (a wrong heading, a long dropout), not the data: the gate is suspended (every
 * measurement taken) until this many in a row pass it again; otherwise it would refuse every
 * measurement that could correct the estimate (gate lockout). Outliers rarely come 3 in a row. */
#define TURNING_OBSERVER_GATE_PATIENCE 3

/* The gate across samples: refused in a row while armed; suspended, and passed in a row since. */
typedef struct {
    int refused, suspended, passed;
} turning_observer_gate_state;

/* The gate's decision on one measurement (1: refuse it) given its innovation test. */
static inline int turning_observer_gate(turning_observer_gate_state *g, int n, const double *L, const double *nu,
                           double threshold)
{
    const int outside = turning_observer_gated(n, L, nu, threshold);
    if (g->suspended) {
        g->passed = outside ? 0 : g->passed + 1;
        if (g->passed >= TURNING_OBSERVER_GATE_PATIENCE) g->suspended = g->refused = 0;
        return 0;
    }
    if (!outside) {
        g->refused = 0;
        return 0;
    }
    if (g->refused < TURNING_OBSERVER_GATE_PATIENCE) {
        ++g->refused;
        return 1;
    }
    g->suspended = 1;
    g->passed = 0;
    return 0;
}

#ifdef __cplusplus
}
#endif

#endif
