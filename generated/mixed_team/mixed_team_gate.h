/* The innovation gate of the estimators: a chi-square test of a measurement's innovation on its
 * predicted covariance, and the state that keeps the gate from locking an estimate out. Header
 * only (the workspaces hold an mixed_team_gate_state).
 *
 * Usage (S = L L' the innovation covariance, nu the innovation):
 *     if (mixed_team_gate(&ws->gate, NY, L, nu, threshold)) ... treat the measurement as missing
 */
#ifndef MIXED_TEAM_GATE_H
#define MIXED_TEAM_GATE_H

#ifdef __cplusplus
extern "C" {
#endif

/* The chi-square innovation gate: 1 when nu' S^-1 nu > threshold for S = L L' (L from
 * mixed_team_cholesky, n x n); threshold 0: no gate (never 1). A forward substitution, no solve. */
static inline int mixed_team_gated(int n, const double *L, const double *nu, double threshold)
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
#define MIXED_TEAM_GATE_PATIENCE 3

/* The gate across samples: refused in a row while armed; suspended, and passed in a row since. */
typedef struct {
    int refused, suspended, passed;
} mixed_team_gate_state;

/* The gate's decision on one measurement (1: refuse it) given its innovation test. */
static inline int mixed_team_gate(mixed_team_gate_state *g, int n, const double *L, const double *nu,
                           double threshold)
{
    const int outside = mixed_team_gated(n, L, nu, threshold);
    if (g->suspended) {
        g->passed = outside ? 0 : g->passed + 1;
        if (g->passed >= MIXED_TEAM_GATE_PATIENCE) g->suspended = g->refused = 0;
        return 0;
    }
    if (!outside) {
        g->refused = 0;
        return 0;
    }
    if (g->refused < MIXED_TEAM_GATE_PATIENCE) {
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
