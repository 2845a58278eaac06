/* Unit test of c_runtime/mrs_gate.h: the chi-square test against its definition on a
 * correlated 2 x 2 innovation covariance, no gate at threshold 0, NaN an outlier, and the
 * lockout rule: at most MRS_GATE_PATIENCE refusals in a row, then suspended until as many
 * measurements in a row pass. */
#include <math.h>

#include "check.h"
#include "mrs_gate.h"

static void test_statistic(void)
{
    /* S = [4 1; 1 2], L its Cholesky factor; nu' S^-1 nu = (2 a^2 - 2 a b + 4 b^2) / 7 */
    const double L[4] = {2.0, 0.0, 0.5, sqrt(1.75)};
    const double nu[2] = {3.0, -1.0}, nan_nu[2] = {NAN, 0.0};
    const double d2 = (2.0 * 9.0 + 2.0 * 3.0 + 4.0) / 7.0;  /* 4.0 */
    CHECK_INT(mrs_gated(2, L, nu, d2 + 1e-9), 0);
    CHECK_INT(mrs_gated(2, L, nu, d2 - 1e-9), 1);
    CHECK_INT(mrs_gated(2, L, nu, 0.0), 0);       /* no gate */
    CHECK_INT(mrs_gated(2, L, nan_nu, 100.0), 1);  /* NaN counts as an outlier */
}

static void test_no_lockout(void)
{
    const double L[1] = {1.0}, in[1] = {0.5}, out[1] = {10.0};
    mrs_gate_state g = {0, 0, 0};
    int k;
    for (k = 0; k < MRS_GATE_PATIENCE; ++k) CHECK_INT(mrs_gate(&g, 1, L, out, 4.0), 1);
    CHECK_INT(mrs_gate(&g, 1, L, out, 4.0), 0);  /* the estimate is off: suspended */
    CHECK_INT(g.suspended, 1);
    for (k = 0; k < MRS_GATE_PATIENCE - 1; ++k) CHECK_INT(mrs_gate(&g, 1, L, in, 4.0), 0);
    CHECK_INT(mrs_gate(&g, 1, L, out, 4.0), 0);  /* still suspended: the run starts again */
    for (k = 0; k < MRS_GATE_PATIENCE; ++k) CHECK_INT(mrs_gate(&g, 1, L, in, 4.0), 0);
    CHECK_INT(g.suspended, 0);                   /* armed again */
    CHECK_INT(mrs_gate(&g, 1, L, out, 4.0), 1);
    CHECK_INT(mrs_gate(&g, 1, L, in, 4.0), 0);   /* a pass resets the refusals */
    CHECK_INT(g.refused, 0);
}

int main(void)
{
    test_statistic();
    test_no_lockout();
    return check_report("test_gate");
}
