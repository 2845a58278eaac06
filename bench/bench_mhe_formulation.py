"""Why the MHE is solved stage-wise: the condensed alternative's factorisation alone (not a test).

    python bench/bench_mhe_formulation.py [examples/mhe_vs_ekf.yaml]

Condensing the MHE window leaves the first state and every interval's speeds as variables,
nx + NE * (nu + nxi) of them, with a dense Hessian. This times one Cholesky factorisation of a
dense SPD matrix of that size with the runtime's own kernel (best of 50, -O3 -march=native,
measured in C), and one step of the generated stage-wise MHE in the same process
(mrsgen.study.bench_mhe), and prints both.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

HARNESS = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "mrs_linalg.h"
#define NMAX 600
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
int main(int argc, char **argv)
{
    static double B[NMAX * NMAX], H[NMAX * NMAX], A[NMAX * NMAX];
    int n = atoi(argv[1]), i, j, l, r;
    double best = 1e9;
    if (n < 1 || n > NMAX) return 2;
    srand(1);
    for (i = 0; i < n * n; ++i) B[i] = (double)rand() / RAND_MAX - 0.5;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            double s = i == j ? n : 0.0;
            for (l = 0; l < n; ++l) s += B[i * n + l] * B[j * n + l];
            H[i * n + j] = s;
        }
    }
    for (r = 0; r < 50; ++r) {
        double t0;
        for (i = 0; i < n * n; ++i) A[i] = H[i];
        t0 = now();
        if (mrs_cholesky(n, A)) return 1;
        t0 = now() - t0;
        if (t0 < best) best = t0;
    }
    printf("%.6f\n", best);
    return 0;
}
"""


def cholesky_seconds(n: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        src, exe = Path(tmp) / "chol.c", Path(tmp) / "chol"
        src.write_text(HARNESS)
        subprocess.run(["cc", "-std=c99", "-O3", "-march=native", "-I", str(ROOT / "c_runtime"),
                        str(src), str(ROOT / "c_runtime" / "mrs_linalg.c"), "-lm", "-o",
                        str(exe)], check=True)
        return float(subprocess.run([str(exe), str(n)], check=True, capture_output=True,
                                    text=True).stdout)


def main(spec_path: str) -> None:
    from mrsgen.model import team_models
    from mrsgen.spec import load_spec
    from mrsgen.study.bench_mhe import bench_mhe

    spec = load_spec(spec_path)
    m = team_models(spec)[0]
    n = m.nx + spec.estimator.horizon * (m.nu + m.nxi)
    dense = cholesky_seconds(n) * 1e3
    step = bench_mhe(spec, runs=1)["mhe"][m.name]["step_ms"]["median"]
    print(f"{spec.name}: NE = {spec.estimator.horizon}, condensed variables {n}")
    print(f"  dense Cholesky of the condensed Hessian alone: {dense:.3f} ms")
    print(f"  generated stage-wise MHE, whole step (median): {step:.4f} ms "
          f"({dense / step:.0f}x less)")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "examples" / "mhe_vs_ekf.yaml"))
