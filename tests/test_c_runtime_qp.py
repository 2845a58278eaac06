"""Tests of the dual active-set QP solver c_runtime/mrs_qp.c, compiled and loaded with cffi."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import casadi as ca
import cffi
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
RUNTIME = ROOT / "c_runtime"
SRC = RUNTIME / "mrs_qp.c"
HDR = RUNTIME / "mrs_qp.h"
CC = shutil.which("cc") or shutil.which("gcc")
STRICT = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror"]
INF = 1e20

pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler")


# ----------------------------------------------------------------------------- helpers


def cdef_source() -> str:
    """The status enum and the QP header without its C++ guards, comments and preprocessor
    lines: what cffi's cdef accepts."""
    text = re.sub(r"#ifdef __cplusplus.*?#endif", "", HDR.read_text(), flags=re.S)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    qp = "\n".join(ln for ln in text.splitlines() if not ln.lstrip().startswith("#"))
    return status_block() + qp


def status_block() -> str:
    return re.search(r"/\* cffi-begin \*/(.*?)/\* cffi-end \*/",
                     (RUNTIME / "mrs_status.h").read_text(), re.S).group(1)


def _status_codes() -> dict[str, int]:
    ffi = cffi.FFI()
    ffi.cdef(status_block())
    lib = ffi.dlopen(None)  # the enum's constants need no library
    return {n: getattr(lib, f"MRS_{n}") for n in
            ("OK", "QP_INFEASIBLE", "QP_MAX_ITER", "QP_NOT_CONVEX", "QP_BAD_INPUT")}


_CODES = _status_codes()
OK, INFEASIBLE, MAX_ITER = _CODES["OK"], _CODES["QP_INFEASIBLE"], _CODES["QP_MAX_ITER"]
NOT_CONVEX, BAD_INPUT = _CODES["QP_NOT_CONVEX"], _CODES["QP_BAD_INPUT"]


def compile_lib(out_dir: Path, flags: list[str]) -> Path:
    so = out_dir / "libmrs_qp.so"
    cmd = [CC, *STRICT, *flags, "-shared", "-fPIC", str(SRC), "-o", str(so), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return so


@pytest.fixture(scope="session")
def qplib(tmp_path_factory):
    ffi = cffi.FFI()
    ffi.cdef(cdef_source())
    lib = ffi.dlopen(str(compile_lib(tmp_path_factory.mktemp("qp"), ["-O2"])))
    return ffi, lib


class Qp:
    """Owns one mrs_qp and its workspace."""

    def __init__(self, qplib, bsz, m, n=None):
        self.ffi, self.lib = qplib
        self.bsz = list(bsz)
        self.n, self.m = (sum(bsz) if n is None else n), m
        self.qp = self.ffi.new("mrs_qp *")
        self.dw = self.ffi.new("double[]", self.lib.mrs_qp_dwork_len(self.n, m))
        self.iw = self.ffi.new("int[]", self.lib.mrs_qp_iwork_len(self.n, m))
        self._bsz = self.ffi.new("int[]", self.bsz)
        self.lib.mrs_qp_init(self.qp, self.n, m, len(self.bsz), self._bsz, self.dw, self.iw)
        self._keep: list = []

    def _d(self, a):
        if a is None:
            return self.ffi.NULL
        a = np.ascontiguousarray(a, dtype=np.float64)
        self._keep.append(a)
        return self.ffi.from_buffer("double[]", a)

    def factor(self, prob) -> int:
        self._keep.clear()
        return self.lib.mrs_qp_factor(self.qp, self._d(prob.Hpacked))

    def warm(self, prob, working) -> int:
        w = self.ffi.new("int[]", [int(c) for c in working] or [0])
        return self.lib.mrs_qp_warm(self.qp, self._d(prob.A), len(working), w)

    def solve(self, prob) -> int:
        return self.lib.mrs_qp_solve(
            self.qp,
            self._d(prob.g),
            self._d(prob.A),
            self._d(prob.b),
            self._d(prob.lb),
            self._d(prob.ub),
        )

    def run(self, prob, working=()) -> int:
        st = self.factor(prob)
        if st == OK:
            st = self.warm(prob, working)
        return self.solve(prob) if st == OK else st

    @property
    def x(self):
        return np.frombuffer(self.ffi.buffer(self.qp.x, 8 * self.n), dtype=np.float64).copy()

    @property
    def lam(self):
        k = 2 * self.n + self.m
        return np.frombuffer(self.ffi.buffer(self.qp.lam, 8 * k), dtype=np.float64).copy()

    @property
    def active(self):
        return [self.qp.active[k] for k in range(self.qp.nact)]


class Problem:
    """A random strictly convex QP with block-diagonal H (blocks packed row-major)."""

    def __init__(self, rng, bsz, m, frac_rows=0.15, frac_bounds=0.1, frac_inf=0.2, scale=1.0):
        n = sum(bsz)
        self.bsz, self.n, self.m = list(bsz), n, m
        blocks = []
        for s in bsz:
            M = rng.standard_normal((s, s))
            blocks.append(M @ M.T / s + (0.2 + rng.random()) * np.eye(s))
        self.blocks = blocks
        self.H = np.zeros((n, n))
        starts = np.cumsum([0, *bsz])
        for k, blk in enumerate(blocks):
            self.H[starts[k] : starts[k + 1], starts[k] : starts[k + 1]] = blk
        self.Hpacked = np.concatenate([blk.ravel() for blk in blocks])
        big = [k for k, s in enumerate(bsz) if s > 1] or list(range(len(bsz)))
        self.A = np.zeros((m, n))
        for i in range(m):
            touched = rng.choice(big, size=min(len(big), 1 + (rng.random() < 0.6)), replace=False)
            for k in touched:
                self.A[i, starts[k] : starts[k + 1]] = rng.standard_normal(bsz[k])
            small = [k for k, s in enumerate(bsz) if s == 1]
            if small and rng.random() < 0.5:
                self.A[i, starts[rng.choice(small)]] = -1.0
        self.A *= scale
        self.g = 3.0 * rng.standard_normal(n)
        x0 = np.linalg.solve(self.H, -self.g)
        # Some constraints are violated at the unconstrained optimum x0 (they become active),
        # all hold at xf, so that the problem is feasible.
        xf = x0 + 0.5 * rng.standard_normal(n)
        xf[0] = x0[0] + 0.5
        ax0, axf = self.A @ x0, self.A @ xf
        margin = rng.uniform(0.05, 1.0, m) * scale
        cut = rng.random(m) < frac_rows
        self.b = np.where(cut, np.maximum(ax0 - margin, axf + 0.1 * margin), ax0 + margin)
        self.b = np.maximum(self.b, axf + 0.01 * scale)
        lo, hi = np.minimum(x0, xf), np.maximum(x0, xf)
        w1, w2 = rng.uniform(0.05, 1.0, n), rng.uniform(0.05, 1.0, n)
        cut = rng.random(n) < frac_bounds
        self.lb = np.where(cut & (rng.random(n) < 0.5), np.minimum(x0 + w1, xf - 0.01), lo - w1)
        self.ub = np.where(cut & (self.lb < x0), np.maximum(x0 - w2, xf + 0.01), hi + w2)
        self.lb[rng.random(n) < frac_inf] = -np.inf
        self.ub[rng.random(n) < frac_inf] = np.inf
        self.lb[0], self.ub[0] = x0[0] + 0.3, np.inf  # at least one active constraint
        self.xf = xf

    def copy(self):
        p = Problem.__new__(Problem)
        for k, v in vars(self).items():
            setattr(p, k, v.copy() if isinstance(v, np.ndarray | list) else v)
        return p

    def perturbed(self, rng, eps=1e-3):
        p = self.copy()
        p.g += eps * rng.standard_normal(self.n)
        p.b += eps * rng.standard_normal(self.m)
        return p


def reference(prob):
    """Independent solution with qpOASES through casadi."""
    n, m = prob.n, prob.m
    solver = ca.conic(
        "ref",
        "qpoases",
        {"h": ca.Sparsity.dense(n, n), "a": ca.Sparsity.dense(m, n)},
        {"printLevel": "none", "error_on_fail": True},
    )
    big = 1e30
    res = solver(
        h=prob.H,
        g=prob.g,
        a=prob.A,
        lba=-big * np.ones(m),
        uba=prob.b,
        lbx=np.where(np.isfinite(prob.lb), prob.lb, -big),
        ubx=np.where(np.isfinite(prob.ub), prob.ub, big),
    )
    return np.array(res["x"]).ravel()


def check_kkt(prob, x, lam, tol=1e-9):
    """Stationarity, primal feasibility, complementarity and lam >= 0, all relative."""
    n = prob.n
    ll, lu, la = lam[:n], lam[n : 2 * n], lam[2 * n :]
    assert np.all(lam >= 0.0)
    assert np.all(ll[~np.isfinite(prob.lb)] == 0.0) and np.all(lu[~np.isfinite(prob.ub)] == 0.0)
    grad = prob.H @ x + prob.g
    stat = grad - ll + lu + prob.A.T @ la
    scale = 1.0 + np.abs(prob.H @ x).max() + np.abs(prob.g).max()
    assert np.abs(stat).max() <= tol * scale * 10
    ax = prob.A @ x
    rnorm = np.linalg.norm(prob.A, axis=1)
    assert np.all(ax - prob.b <= tol * (rnorm + np.abs(prob.b)) * 10)
    with np.errstate(invalid="ignore"):
        assert np.all(~np.isfinite(prob.lb) | (x - prob.lb >= -tol * (1 + np.abs(prob.lb)) * 10))
        assert np.all(~np.isfinite(prob.ub) | (prob.ub - x >= -tol * (1 + np.abs(prob.ub)) * 10))
    sl = np.where(np.isfinite(prob.lb), x - prob.lb, 0.0)
    su = np.where(np.isfinite(prob.ub), prob.ub - x, 0.0)
    lscale = 1.0 + lam.max(initial=0.0)
    xscale = 1.0 + np.abs(x).max() + np.abs(prob.b).max(initial=0.0)
    for mult, s in ((ll, sl), (lu, su), (la, prob.b - ax)):
        assert np.abs(mult * s).max(initial=0.0) <= tol * lscale * xscale * 100


def cinf(v):
    """Bounds as C sees them (numpy inf works too; this also exercises MRS_QP_INF)."""
    return np.where(np.isfinite(v), v, np.sign(v) * INF)


SIZES = [
    ([60, 60, 60], 120),
    ([60], 60),
    ([20, 20, 1, 1, 1, 1, 1], 25),
    ([5, 1, 3], 4),
    ([30, 30, 30, 30] + [1] * 8, 40),
    ([7], 0),
]


# ----------------------------------------------------------------------------- build rules


@pytest.mark.parametrize("flags", [["-O2"], ["-O3", "-march=native"]])
def test_compiles_strict_without_heap_or_globals(tmp_path, flags):
    obj = tmp_path / "mrs_qp.o"
    subprocess.run(
        [CC, *STRICT, *flags, "-c", str(SRC), "-o", str(obj)],
        check=True,
        capture_output=True,
    )
    undef = subprocess.run(["nm", "-u", str(obj)], check=True, capture_output=True, text=True)
    names = {ln.split()[-1] for ln in undef.stdout.splitlines() if ln.strip()}
    assert not names & {"malloc", "calloc", "realloc", "free", "printf"}
    assert names <= {"memcpy", "memmove", "memset", "sqrt", "fabs", "__stack_chk_fail"}, names
    defined = subprocess.run(["nm", str(obj)], check=True, capture_output=True, text=True)
    for ln in defined.stdout.splitlines():
        parts = ln.split()
        if len(parts) == 3:
            kind, name = parts[1], parts[2]
            assert kind not in "BbDdCG", f"global variable {name}"
            if kind == "T":
                assert name.startswith("mrs_"), name


def test_source_rules():
    src, hdr = SRC.read_text(), HDR.read_text()
    for text in (src, hdr):
        # Prefixes must only start identifiers, so that the textual rename stays correct.
        assert not re.search(r"[A-Za-z0-9_](mrs_|MRS_)", text)
        for inc in re.findall(r"#include\s*[<\"]([^>\"]+)", text):
            assert inc in {"mrs_qp.h", "mrs_status.h", "math.h", "string.h", "stddef.h"}
        assert not re.search(r"\b(malloc|calloc|realloc|free|printf)\s*\(", text)
    for name in re.findall(r"^#define\s+(\w+)", src + hdr, flags=re.M):
        assert name.startswith("MRS_"), name
    # Every non-static function of the source is declared in the header.
    for name in re.findall(r"^(?:int|void|size_t|double)\s+(\w+)\(", src, flags=re.M):
        assert name.startswith("mrs_") and name in hdr, name


def test_struct_layout_and_workspace_macros(qplib, tmp_path):
    ffi, lib = qplib
    assert ffi.sizeof("mrs_qp") == lib.mrs_qp_sizeof()
    assert lib.mrs_qp_dwork_len(180, 120) >= 3 * 180 * 180
    # The workspace macros are constant expressions: usable for arrays inside a struct.
    src = tmp_path / "use.c"
    src.write_text(
        '#include "mrs_qp.h"\n'
        "typedef struct { mrs_qp qp; double dw[MRS_QP_DWORK(180, 120)];"
        " int iw[MRS_QP_IWORK(180, 120)]; } solver;\n"
        "static solver s;\n"
        "int use(void);\n"
        "int use(void) { return (int)(sizeof s.dw / sizeof s.dw[0]); }\n"
    )
    cmd = [CC, *STRICT, "-Wvla", f"-I{RUNTIME}", "-c", str(src), "-o", str(tmp_path / "use.o")]
    subprocess.run(cmd, check=True, capture_output=True)


# ----------------------------------------------------------------------------- correctness


@pytest.mark.parametrize("bsz,m", SIZES)
def test_random_against_qpoases(qplib, bsz, m):
    rng = np.random.default_rng(sum(bsz) * 7 + m)
    for trial in range(3):
        prob = Problem(rng, bsz, m, scale=[1.0, 30.0, 0.05][trial])
        qp = Qp(qplib, bsz, m)
        assert qp.run(prob) == OK
        x, lam = qp.x, qp.lam
        assert qp.qp.nact > 0
        np.testing.assert_allclose(x, reference(prob), atol=1e-6 * (1 + np.abs(x).max()))
        check_kkt(prob, x, lam)
        assert np.all(lam[np.setdiff1d(np.arange(lam.size), qp.active)] == 0.0)


def test_big_bound_values_mean_absent(qplib):
    rng = np.random.default_rng(3)
    prob = Problem(rng, [10, 10], 8, frac_inf=0.5)
    qp1, qp2 = Qp(qplib, prob.bsz, 8), Qp(qplib, prob.bsz, 8)
    assert qp1.run(prob) == OK
    cprob = prob.copy()
    cprob.lb, cprob.ub = cinf(prob.lb), cinf(prob.ub)
    assert qp2.run(cprob) == OK
    np.testing.assert_allclose(qp1.x, qp2.x, rtol=0, atol=1e-12)


def test_null_bounds_and_no_rows(qplib):
    rng = np.random.default_rng(4)
    prob = Problem(rng, [4, 3], 0)
    prob.lb = prob.ub = None
    prob.b = prob.A = None
    qp = Qp(qplib, [4, 3], 0)
    assert qp.run(prob) == OK
    np.testing.assert_allclose(qp.x, np.linalg.solve(prob.H, -prob.g), atol=1e-12)
    assert qp.qp.nact == 0 and qp.qp.iter == 0


def test_degenerate_duplicates(qplib):
    """Duplicate rows, a row equal to a bound, and an equality given by lb == ub."""
    rng = np.random.default_rng(5)
    prob = Problem(rng, [6, 6], 6, frac_rows=0.5)
    prob.A[1] = prob.A[0]
    prob.b[1] = prob.b[0]
    prob.A[3] = 0.0
    prob.A[3, 2] = 2.0
    x0 = np.linalg.solve(prob.H, -prob.g)
    prob.lb[2], prob.ub[2] = -np.inf, x0[2] - 0.5
    prob.b[3] = 2.0 * prob.ub[2]
    prob.lb[5] = prob.ub[5] = x0[5] + 0.3
    qp = Qp(qplib, prob.bsz, prob.m)
    assert qp.run(prob) == OK
    check_kkt(prob, qp.x, qp.lam)
    np.testing.assert_allclose(qp.x, reference(prob), atol=1e-6)
    assert qp.x[5] == pytest.approx(prob.lb[5], abs=1e-12)


# ----------------------------------------------------------------------------- warm start


@pytest.mark.parametrize("bsz,m", [([60, 60, 60], 120), ([20, 20, 1, 1, 1, 1, 1], 25)])
def test_warm_start_matches_cold_with_fewer_iterations(qplib, bsz, m):
    rng = np.random.default_rng(11)
    prob = Problem(rng, bsz, m)
    qp = Qp(qplib, bsz, m)
    assert qp.run(prob) == OK
    act = qp.active
    for _ in range(3):
        prob = prob.perturbed(rng)
        cold = Qp(qplib, bsz, m)
        assert cold.run(prob) == OK
        assert qp.run(prob, act) == OK
        np.testing.assert_allclose(qp.x, cold.x, rtol=0, atol=1e-9)
        np.testing.assert_allclose(qp.lam, cold.lam, rtol=0, atol=1e-7)
        check_kkt(prob, qp.x, qp.lam)
        assert qp.qp.iter < cold.qp.iter
        assert qp.qp.iter <= 2
        act = qp.active


def test_warm_with_exact_active_set_needs_no_iteration(qplib):
    rng = np.random.default_rng(12)
    prob = Problem(rng, [60, 60, 60], 120)
    qp = Qp(qplib, prob.bsz, prob.m)
    assert qp.run(prob) == OK
    x, act = qp.x, qp.active
    assert qp.run(prob, act[::-1]) == OK
    assert qp.qp.iter == 0
    np.testing.assert_allclose(qp.x, x, rtol=0, atol=1e-10)
    # Solving again without refactoring continues from the last active set.
    assert qp.solve(prob) == OK and qp.qp.iter == 0
    prob2 = prob.perturbed(rng)
    assert qp.solve(prob2) == OK
    check_kkt(prob2, qp.x, qp.lam)


def eqp_multipliers(prob, codes):
    """Multipliers of min 0.5x'Hx + g'x s.t. n_c'x = b0_c (n'x >= b0 form) for the codes."""
    n = prob.n
    cols, b0 = [], []
    for c in codes:
        if c < n:
            cols.append(np.eye(n)[c])
            b0.append(prob.lb[c])
        elif c < 2 * n:
            cols.append(-np.eye(n)[c - n])
            b0.append(-prob.ub[c - n])
        else:
            cols.append(-prob.A[c - 2 * n])
            b0.append(-prob.b[c - 2 * n])
    N = np.array(cols).T
    Hi_N = np.linalg.solve(prob.H, N)
    x0 = np.linalg.solve(prob.H, -prob.g)
    return np.linalg.solve(N.T @ Hi_N, np.array(b0) - N.T @ x0)


def test_wrong_warm_set(qplib):
    rng = np.random.default_rng(13)
    bsz, m = [30, 30, 1, 1], 30
    prob = Problem(rng, bsz, m, frac_rows=0.3)
    cold = Qp(qplib, bsz, m)
    assert cold.run(prob) == OK
    n = prob.n
    bounds = np.concatenate([prob.lb, prob.ub])
    candidates = [
        c
        for c in rng.permutation(2 * n + m)
        if c not in cold.active and (c >= 2 * n or np.isfinite(bounds[c]))
    ]
    wrong = []
    for c in candidates:  # independent codes, never both bounds of one variable
        if len(wrong) < 25 and (c >= 2 * n or (c + n) % (2 * n) not in wrong):
            wrong.append(int(c))
    for working in (wrong, wrong + cold.active[: len(cold.active) // 2]):
        assert eqp_multipliers(prob, working).min() < 0.0  # the start is not dual feasible
        qp = Qp(qplib, bsz, m)
        assert qp.run(prob, working) == OK
        np.testing.assert_allclose(qp.x, cold.x, rtol=0, atol=1e-9)
        check_kkt(prob, qp.x, qp.lam)
        assert qp.qp.iter > 0


def test_solve_without_warm_and_absent_warm_codes(qplib):
    """mrs_qp_solve scans A itself after a bare factorisation; warm codes of absent bounds
    (infinite) or absent rows (b >= MRS_QP_INF) are dropped by mrs_qp_solve."""
    rng = np.random.default_rng(15)
    prob = Problem(rng, [8, 8, 1], 10)
    ref = Qp(qplib, prob.bsz, prob.m)
    assert ref.run(prob) == OK
    qp = Qp(qplib, prob.bsz, prob.m)
    assert qp.factor(prob) == OK and qp.solve(prob) == OK
    np.testing.assert_allclose(qp.x, ref.x, rtol=0, atol=1e-10)
    n = prob.n
    no_lb = int(np.flatnonzero(~np.isfinite(prob.lb))[0])
    prob.b[3] = 2 * INF
    ref = Qp(qplib, prob.bsz, prob.m)
    assert ref.run(prob) == OK
    assert qp.run(prob, [no_lb, 2 * n + 3, *ref.active]) == OK
    np.testing.assert_allclose(qp.x, ref.x, rtol=0, atol=1e-10)
    assert no_lb not in qp.active and 2 * n + 3 not in qp.active


def test_warm_skips_bad_codes(qplib):
    rng = np.random.default_rng(14)
    prob = Problem(rng, [5, 5], 4)
    qp = Qp(qplib, prob.bsz, 4)
    n = prob.n
    assert qp.factor(prob) == OK
    # duplicate, out of range, contradictory (upper of var 0 after its lower), and row 1 = row 0
    prob.A[1] = 2.0 * prob.A[0]
    working = [0, 0, -1, 2 * n + 4, 99999, n + 0, 2 * n + 0, 2 * n + 1, 3]
    assert qp.warm(prob, working) == OK
    assert qp.active == [0, 2 * n + 0, 3]
    assert qp.solve(prob) == OK
    check_kkt(prob, qp.x, qp.lam)


# ----------------------------------------------------------------------------- failures


def test_infeasible(qplib):
    rng = np.random.default_rng(21)
    prob = Problem(rng, [4, 4], 3)
    qp = Qp(qplib, prob.bsz, 3)
    assert qp.run(prob) == OK
    bad = prob.copy()
    bad.lb[1], bad.ub[1] = 1.0, 0.0
    assert qp.run(bad, qp.active) == INFEASIBLE
    assert qp.solve(prob) == OK  # recovers from the failed working set
    check_kkt(prob, qp.x, qp.lam)
    # Two rows that contradict each other: a'x <= -1 and -a'x <= -1.
    bad = prob.copy()
    bad.A[1] = -bad.A[0]
    bad.b[0] = bad.b[1] = -1.0
    assert qp.run(bad) == INFEASIBLE
    # A row against two bounds: x2 >= 1, x3 >= 0 and 3 x2 + x3 <= 2.
    bad = prob.copy()
    bad.A = np.zeros_like(prob.A)
    bad.b = np.zeros(3)
    bad.lb = np.full(prob.n, -np.inf)
    bad.ub = np.full(prob.n, np.inf)
    bad.lb[2], bad.lb[3] = 1.0, 0.0
    bad.A[0, 2], bad.A[0, 3] = 3.0, 1.0
    bad.b[0] = 2.0
    assert qp.run(bad) == INFEASIBLE
    # A zero row with negative right-hand side.
    bad.A[0] = 0.0
    bad.b[0] = -1.0
    bad.lb[:] = -np.inf
    assert qp.run(bad) == INFEASIBLE


def test_not_convex(qplib):
    rng = np.random.default_rng(22)
    prob = Problem(rng, [4, 4], 3)
    qp = Qp(qplib, prob.bsz, 3)
    bad = prob.copy()
    blk = prob.blocks[1]
    w, v = np.linalg.eigh(blk)
    w[0] = -0.1
    bad.Hpacked = np.concatenate([prob.blocks[0].ravel(), ((v * w) @ v.T).ravel()])
    assert qp.factor(bad) == NOT_CONVEX
    assert qp.solve(bad) == BAD_INPUT
    bad.Hpacked = np.concatenate([prob.blocks[0].ravel(), 0.0 * blk.ravel()])
    assert qp.factor(bad) == NOT_CONVEX
    bad.Hpacked = np.concatenate([prob.blocks[0].ravel(), np.nan * blk.ravel()])
    assert qp.factor(bad) == BAD_INPUT
    assert qp.run(prob) == OK


def test_max_iter(qplib):
    rng = np.random.default_rng(23)
    prob = Problem(rng, [10, 10], 10, frac_rows=0.4, frac_bounds=0.3)
    qp = Qp(qplib, prob.bsz, prob.m)
    assert qp.run(prob) == OK
    needed = qp.qp.iter
    assert needed > 1
    qp.qp.max_iter = 1
    assert qp.run(prob) == MAX_ITER
    assert qp.qp.iter == 1
    qp.qp.max_iter = needed
    assert qp.run(prob) == OK


def test_bad_input(qplib):
    ffi, lib = qplib
    rng = np.random.default_rng(24)
    prob = Problem(rng, [4, 4], 3)
    qp = Qp(qplib, [4, 3], 3, n=8)  # block sizes do not add up to n
    assert qp.factor(prob) == BAD_INPUT
    qp = Qp(qplib, [4, 4], 3)
    assert qp.solve(prob) == BAD_INPUT  # not factored
    bad = prob.copy()
    bad.g = prob.g.copy()
    bad.g[0] = np.nan
    assert qp.run(bad) == BAD_INPUT
    assert qp.run(prob) == OK


# ----------------------------------------------------------------------------- sanitizers


DRIVER = r"""
#include "mrs_qp.h"
#include <stdio.h>
#include "data.h"
int main(void)
{
    static double dw[MRS_QP_DWORK(NV, NC)];
    static int iw[MRS_QP_IWORK(NV, NC)];
    mrs_qp qp;
    int act[NV], na = 0, st, k, rep;
    mrs_qp_init(&qp, NV, NC, NB, bsz, dw, iw);
    for (rep = 0; rep < 2; ++rep) {
        st = mrs_qp_factor(&qp, H);
        if (st == MRS_OK) st = mrs_qp_warm(&qp, A, na, act);
        if (st == MRS_OK) st = mrs_qp_solve(&qp, g, A, b, lb, ub);
        if (st != MRS_OK) return 10 + st;
        for (na = 0; na < qp.nact; ++na) act[na] = qp.active[na];
    }
    for (k = 0; k < NV; ++k) printf("%.17g\n", qp.x[k]);
    return 0;
}
"""


def sanitizers_available(tmp_path: Path) -> bool:
    """Whether a trivial program builds with ASan and UBSan (the runtime libraries exist)."""
    src = tmp_path / "probe.c"
    src.write_text("int main(void) { return 0; }\n")
    cmd = [CC, "-fsanitize=address,undefined", str(src), "-o", str(tmp_path / "probe")]
    return subprocess.run(cmd, capture_output=True).returncode == 0


def _c_array(ctype, name, vals):
    body = ", ".join(repr(float(v)) if ctype == "double" else str(int(v)) for v in vals)
    return f"static const {ctype} {name}[] = {{{body}}};\n"


def test_sanitizers(tmp_path, qplib):
    rng = np.random.default_rng(31)
    prob = Problem(rng, [12, 12, 1, 1], 10)
    data = f"#define NV {prob.n}\n#define NC {prob.m}\n#define NB {len(prob.bsz)}\n"
    data += _c_array("int", "bsz", prob.bsz) + _c_array("double", "H", prob.Hpacked)
    data += _c_array("double", "A", prob.A.ravel()) + _c_array("double", "g", prob.g)
    data += _c_array("double", "b", prob.b)
    data += _c_array("double", "lb", cinf(prob.lb)) + _c_array("double", "ub", cinf(prob.ub))
    (tmp_path / "data.h").write_text(data)
    (tmp_path / "main.c").write_text(DRIVER)
    exe = tmp_path / "drv"
    cmd = [
        CC,
        "-std=c99",
        "-g",
        "-O1",
        "-fsanitize=address,undefined",
        "-fno-sanitize-recover=all",
        f"-I{RUNTIME}",
        f"-I{tmp_path}",
        str(SRC),
        str(tmp_path / "main.c"),
        "-o",
        str(exe),
        "-lm",
    ]
    if not sanitizers_available(tmp_path):
        pytest.skip("the C compiler has no ASan/UBSan runtime")
    subprocess.run(cmd, check=True, capture_output=True)
    out = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    x = np.array([float(v) for v in out.stdout.split()])
    qp = Qp(qplib, prob.bsz, prob.m)
    assert qp.run(prob) == OK
    np.testing.assert_allclose(x, qp.x, rtol=0, atol=1e-10)
