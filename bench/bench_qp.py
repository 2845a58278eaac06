"""Timing of c_runtime/mrs_qp.c on an NMPC-like QP (not a test).

    python bench/bench_qp.py [--blocks 60,60,60] [--m 120] [--active 6] [--reps 2000]

Compiles the solver with -O3 -march=native together with a small C timing loop (so that
Python's call overhead is not measured) and reports median microseconds of
  prep   = mrs_qp_factor + mrs_qp_warm (previous active set),
  warm   = mrs_qp_solve after prep (the feedback latency; data drift between calls),
  cold   = mrs_qp_solve after mrs_qp_factor alone (empty working set).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import tempfile
from pathlib import Path

import cffi
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RUNTIME = ROOT / "c_runtime"

HARNESS = r"""
#define _POSIX_C_SOURCE 199309L
#include <time.h>
#include "mrs_qp.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Problem k uses g + k*n, b + k*m; warm starts from the previous solution when warm != 0. */
int bench_run(mrs_qp *qp, const double *H, const double *A, const double *g, const double *b,
              const double *lb, const double *ub, int nprob, int reps, int warm,
              double *tprep, double *tsolve, int *nact, int *iters)
{
    int act[4096], na = 0, r, k, st, bad = 0;
    for (r = 0; r < reps; ++r) {
        const int p = r % nprob;
        double t0 = now(), t1, t2;
        mrs_qp_factor(qp, H);
        mrs_qp_warm(qp, A, warm ? na : 0, act);
        t1 = now();
        st = mrs_qp_solve(qp, g + (long)p * qp->n, A, b + (long)p * qp->m, lb, ub);
        t2 = now();
        bad += st != MRS_OK;
        tprep[r] = t1 - t0;
        tsolve[r] = t2 - t1;
        nact[r] = qp->nact;
        iters[r] = qp->iter;
        for (na = 0, k = 0; k < qp->nact; ++k) act[na++] = qp->active[k];
    }
    return bad;
}
"""

CDEF = """
typedef struct mrs_qp_opaque mrs_qp;  /* allocated by size */
size_t mrs_qp_sizeof(void);
int mrs_qp_dwork_len(int n, int m);
int mrs_qp_iwork_len(int n, int m);
void mrs_qp_init(mrs_qp *qp, int n, int m, int nblk, const int *bsz, double *dwork, int *iwork);
int bench_run(mrs_qp *qp, const double *H, const double *A, const double *g, const double *b,
              const double *lb, const double *ub, int nprob, int reps, int warm,
              double *tprep, double *tsolve, int *nact, int *iters);
"""


def build(tmp: Path):
    (tmp / "harness.c").write_text(HARNESS)
    so = tmp / "libbench.so"
    cc = shutil.which("cc") or "gcc"
    cmd = [cc, "-std=c99", "-O3", "-march=native", "-shared", "-fPIC", f"-I{RUNTIME}"]
    cmd += [str(RUNTIME / "mrs_qp.c"), str(tmp / "harness.c"), "-o", str(so), "-lm"]
    subprocess.run(cmd, check=True)
    ffi = cffi.FFI()
    ffi.cdef(CDEF)
    return ffi, ffi.dlopen(str(so))


def problem(rng, bsz, m, nactive, nprob, drift):
    """Collision-like rows touching two blocks; about nactive constraints active."""
    n = sum(bsz)
    st = np.cumsum([0, *bsz])
    H = np.zeros((n, n))
    packed = []
    for k, s in enumerate(bsz):
        M = rng.standard_normal((s, s))
        blk = M @ M.T / s + np.eye(s)
        H[st[k] : st[k + 1], st[k] : st[k + 1]] = blk
        packed.append(blk.ravel())
    A = np.zeros((m, n))
    for i in range(m):
        for k in rng.choice(len(bsz), size=min(2, len(bsz)), replace=False):
            A[i, st[k] : st[k + 1]] = rng.standard_normal(bsz[k])
    g = rng.standard_normal(n)
    x0 = np.linalg.solve(H, -g)
    b = A @ x0 + rng.uniform(0.5, 2.0, m)
    lb, ub = x0 - rng.uniform(0.5, 2.0, n), x0 + rng.uniform(0.5, 2.0, n)
    cut = rng.choice(m + n, size=nactive, replace=False)
    for c in cut:
        if c < m:
            b[c] = A[c] @ x0 - 0.2
        else:
            ub[c - m] = x0[c - m] - 0.2
    gs = g + drift * rng.standard_normal((nprob, n)).cumsum(axis=0)
    bs = b + drift * rng.standard_normal((nprob, m)).cumsum(axis=0)
    return np.concatenate(packed), A, gs, bs, lb, ub


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blocks", default="60,60,60")
    ap.add_argument("--m", type=int, default=120)
    ap.add_argument("--active", type=int, default=6)
    ap.add_argument("--reps", type=int, default=2000)
    ap.add_argument("--drift", type=float, default=1e-3)
    args = ap.parse_args()
    bsz = [int(s) for s in args.blocks.split(",")]
    n, m = sum(bsz), args.m
    rng = np.random.default_rng(0)
    nprob = 50
    Hp, A, gs, bs, lb, ub = problem(rng, bsz, m, args.active, nprob, args.drift)
    with tempfile.TemporaryDirectory() as tmp:
        ffi, lib = build(Path(tmp))
        qp_mem = ffi.new("double[]", (lib.mrs_qp_sizeof() + 7) // 8)
        qp = ffi.cast("mrs_qp *", qp_mem)
        dw = ffi.new("double[]", lib.mrs_qp_dwork_len(n, m))
        iw = ffi.new("int[]", lib.mrs_qp_iwork_len(n, m))
        cb = ffi.new("int[]", bsz)
        lib.mrs_qp_init(qp, n, m, len(bsz), cb, dw, iw)
        arrs = [np.ascontiguousarray(a, dtype=np.float64) for a in (Hp, A, gs, bs, lb, ub)]
        ptr = [ffi.from_buffer("double[]", a) for a in arrs]
        reps = args.reps
        for label, warm in (("warm", 1), ("cold", 0)):
            tp, ts = np.zeros(reps), np.zeros(reps)
            na, it = np.zeros(reps, dtype=np.int32), np.zeros(reps, dtype=np.int32)
            bad = lib.bench_run(
                qp, *ptr, nprob, reps, warm,
                ffi.from_buffer("double[]", tp), ffi.from_buffer("double[]", ts),
                ffi.from_buffer("int[]", na), ffi.from_buffer("int[]", it),
            )  # fmt: skip
            skip = min(50, reps // 2)
            print(
                f"{label}: n={n} m={m} nact~{int(np.median(na))} iter~{np.median(it[skip:]):.0f}"
                f" | prep {1e6 * np.median(tp[skip:]):.1f} us"
                f" | solve median {1e6 * np.median(ts[skip:]):.1f} us,"
                f" p90 {1e6 * np.percentile(ts[skip:], 90):.1f} us | failures {bad}"
            )
        del qp_mem


if __name__ == "__main__":
    main()
