"""Tests of the structured QP c_runtime/mrs_qps.inc (through tests/c/qps_shim.c, cffi): on random
QPs of the condensed team's structure (robots with random linear dynamics A_k, B_k, state and
speed weights: H block-diagonal, Gamma' W Gamma + R per robot; speed bounds; collision rows on
one or two robots at one stage) it returns the dense solver's (mrs_qp.c, given H and the rows
formed densely here) optimum, satisfies the KKT conditions, detects infeasibility, warm starts,
and keeps to its iteration cap; for a team whose robots have the same number of speeds and for
one whose robots have their own (the shim built with SHIM_OWN_SPEEDS)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import cffi
import numpy as np
import pytest
from test_c_runtime_qp import (
    CC,
    INFEASIBLE,
    MAX_ITER,
    NOT_CONVEX,
    OK,
    STRICT,
    Qp,
    cdef_source,
    compile_lib,
)

ROOT = Path(__file__).resolve().parents[1]
SHIM = ROOT / "tests" / "c" / "qps_shim.c"
INF = 1e20

pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler")

CDEF = """
extern int shim_dims[6];
extern int shim_nur[4];
void shim_init(void);
int shim_factor(const double *a, const double *b, const double *w, const double *r);
void shim_set(int nrow, const int *ra, const int *rb, const int *rk, const double *ja,
              const double *jb);
void shim_block_solve(int i, double *v);
int shim_warm(int nw, const int *codes);
int shim_solve(const double *g, const double *b, const double *lb, const double *ub, int max_iter);
double shim_half_quad(const double *y);
int shim_result(double *x, double *u, int *active, int *iter);
"""


@pytest.fixture(scope="session")
def qplib(tmp_path_factory):
    """The dense solver mrs_qp.c, the reference."""
    ffi = cffi.FFI()
    ffi.cdef(cdef_source())
    return ffi, ffi.dlopen(str(compile_lib(tmp_path_factory.mktemp("qp"), ["-O2"])))


@pytest.fixture(scope="session", params=["same_speeds", "own_speeds"])
def shim(tmp_path_factory, request):
    so = tmp_path_factory.mktemp("qps") / "libqps.so"
    own = ["-DSHIM_OWN_SPEEDS"] if request.param == "own_speeds" else []
    subprocess.run([CC, *STRICT, "-O2", *own, f"-I{ROOT / 'c_runtime'}", "-shared", "-fPIC",
                    str(SHIM), "-o", str(so), "-lm"], check=True, capture_output=True, text=True)
    ffi = cffi.FFI()
    ffi.cdef(CDEF)
    return ffi, ffi.dlopen(str(so))


class Dims(list):
    """The shim's M, NX, NU (the most), N, NR, NW, and each robot's own speeds (nur)."""

    def __init__(self, shim):
        super().__init__(shim[1].shim_dims)
        self.nur = list(shim[1].shim_nur)


class Team:
    """A random QP of the team's structure and its dense form (H, A for mrs_qp)."""

    def __init__(self, rng, dims, nrow, frac_rows=0.3, frac_bounds=0.15, single=0.3):
        M, NX, NU, N, NR, NW = dims
        self.M, self.NX, self.NU, self.N = M, NX, NU, N
        self.nur = list(dims.nur)
        self.bsz = [N * nu for nu in self.nur]                 # variables of each robot
        self.vo = [int(v) for v in np.cumsum([0] + self.bsz[:-1])]   # their first
        n = sum(self.bsz)
        self.n = n
        self.Ad = np.array([[np.eye(NX) + 0.3 * rng.standard_normal((NX, NX)) for _ in range(N)]
                            for _ in range(M)])
        Bfull = 0.5 * rng.standard_normal((M, N, NX, NU))
        self.Bd = [Bfull[i, :, :, :nu] for i, nu in enumerate(self.nur)]
        self.Bslots = np.zeros((M, N, NX * NU))   # mrs_qps.inc's B: robot i's NX x nur[i] first
        for i, nu in enumerate(self.nur):
            self.Bslots[i, :, :NX * nu] = self.Bd[i].reshape(N, NX * nu)
        self.Wd = rng.uniform(0.0, 2.0, (M, N, NX)) * (rng.random((M, N, NX)) < 0.8)
        R = rng.uniform(0.2, 1.5, NU)
        self.Rr = [R] * M if len(set(self.nur)) == 1 else \
            [rng.uniform(0.2, 1.5, nu) for nu in self.nur]
        self.R = np.concatenate(self.Rr)           # robot after robot (the model's R)
        self.H = np.zeros((n, n))
        self.gam = [[self.gamma_rows(i, k) for k in range(N + 1)] for i in range(M)]
        for i in range(M):
            blk = np.diag(np.tile(self.Rr[i], N))
            for k in range(1, N + 1):
                G = self.gam[i][k]
                blk += G.T @ np.diag(self.Wd[i, k - 1]) @ G
            self.H[self.block(i), self.block(i)] = blk
        self.Hpacked = np.concatenate([self.H[self.block(i), self.block(i)].ravel()
                                       for i in range(M)])
        self.ra = rng.integers(0, M, nrow)
        self.rb = np.array([-1 if rng.random() < single else
                            int(rng.choice([j for j in range(M) if j != a])) for a in self.ra])
        self.rk = rng.integers(1, N + 1, nrow)
        self.ja = rng.standard_normal((nrow, NX))
        self.jb = rng.standard_normal((nrow, NX))
        self.A = np.zeros((nrow, n))
        for r in range(nrow):
            for rob, J in ((self.ra[r], self.ja[r]), (self.rb[r], self.jb[r])):
                if rob >= 0:
                    self.A[r, self.block(rob)] += J @ self.gam[rob][self.rk[r]]
        self.m = nrow
        self.g = 3.0 * rng.standard_normal(n)
        x0 = np.linalg.solve(self.H, -self.g)
        xf = x0 + 0.5 * rng.standard_normal(n)
        margin = rng.uniform(0.05, 1.0, nrow)
        cut = rng.random(nrow) < frac_rows
        ax0, axf = self.A @ x0, self.A @ xf
        self.b = np.where(cut, np.maximum(ax0 - margin, axf + 0.1 * margin), ax0 + margin)
        self.b = np.maximum(self.b, axf + 0.01)
        lo, hi = np.minimum(x0, xf), np.maximum(x0, xf)
        w1, w2 = rng.uniform(0.05, 1.0, n), rng.uniform(0.05, 1.0, n)
        cut = rng.random(n) < frac_bounds
        self.lb = np.where(cut & (rng.random(n) < 0.5), np.minimum(x0 + w1, xf - 0.01), lo - w1)
        self.ub = np.where(cut & (self.lb < x0), np.maximum(x0 - w2, xf + 0.01), hi + w2)
        self.lb[rng.random(n) < 0.2] = -INF
        self.ub[rng.random(n) < 0.2] = INF

    def block(self, i):
        """Robot i's variables."""
        return slice(self.vo[i], self.vo[i] + self.bsz[i])

    def gamma_rows(self, i, k):
        """d x_k / d u of robot i (NX x N nur[i]), by simulating the linear model."""
        nu = self.nur[i]
        G = np.zeros((self.NX, self.bsz[i]))
        for j in range(k):
            col = self.Bd[i][j]
            for step in range(j + 1, k):
                col = self.Ad[i, step] @ col
            G[:, j * nu:(j + 1) * nu] = col
        return G


class Structured:
    def __init__(self, shim, team: Team):
        self.ffi, self.lib = shim
        self.t = team
        self.lib.shim_init()
        self._keep = []

    def _d(self, a):
        a = np.ascontiguousarray(a, dtype=np.float64)
        self._keep.append(a)
        return self.ffi.from_buffer("double[]", a)

    def _i(self, a):
        return self.ffi.new("int[]", [int(v) for v in a] or [0])

    def prepare(self, working=()):
        t = self.t
        st = self.lib.shim_factor(self._d(t.Ad.ravel()), self._d(t.Bslots.ravel()),
                                  self._d(t.Wd.ravel()), self._d(t.R))
        if st != OK:
            return st
        self.lib.shim_set(t.m, self._i(t.ra), self._i(t.rb), self._i(t.rk),
                          self._d(t.ja.ravel()), self._d(t.jb.ravel()))
        return self.lib.shim_warm(len(working), self._i(working))

    def solve(self, max_iter=10000):
        t = self.t
        return self.lib.shim_solve(self._d(t.g), self._d(t.b), self._d(t.lb), self._d(t.ub),
                                   max_iter)

    def result(self):
        n = self.t.n
        x = self.ffi.new("double[]", n)
        u = self.ffi.new("double[]", 2 * n + self.t.m)
        act = self.ffi.new("int[]", 2 * n + self.t.m)
        it = self.ffi.new("int *")
        na = self.lib.shim_result(x, u, act, it)
        lam = np.zeros(2 * n + self.t.m)
        for k in range(na):
            lam[act[k]] = u[k]
        return np.array(list(x)), lam, [act[k] for k in range(na)], it[0]


def dense(qplib, team):
    qp = Qp(qplib, team.bsz, team.m)
    st = qp.run(team)
    return st, qp


def kkt(team, x, lam, tol):
    n = team.n
    ll, lu, lr = lam[:n], lam[n:2 * n], lam[2 * n:]
    st = team.H @ x + team.g - ll + lu + team.A.T @ lr
    assert np.abs(st).max() < tol, "stationarity"
    assert (lam >= 0).all(), "dual feasibility"
    assert (team.A @ x <= team.b + tol).all() and (x >= team.lb - tol).all() \
        and (x <= team.ub + tol).all(), "primal feasibility"
    lbf = np.where(team.lb > -INF, x - team.lb, 0.0)
    ubf = np.where(team.ub < INF, team.ub - x, 0.0)
    comp = max(np.abs(ll * lbf).max(), np.abs(lu * ubf).max(),
               np.abs(lr * (team.b - team.A @ x)).max())
    assert comp < tol, "complementarity"


@pytest.mark.parametrize("seed", range(40))
def test_equals_the_dense_solver_and_kkt(shim, qplib, seed):
    rng = np.random.default_rng(seed)
    dims = Dims(shim)
    team = Team(rng, dims, nrow=int(rng.integers(1, dims[4] + 1)))
    s = Structured(shim, team)
    assert s.prepare() == OK
    st = s.solve()
    std, qp = dense(qplib, team)
    assert std == OK and st == OK
    x, lam, active, _ = s.result()
    assert np.abs(x - qp.x).max() < 1e-8 * (1 + np.abs(qp.x).max())
    assert np.abs(lam - qp.lam).max() < 1e-6 * (1 + np.abs(qp.lam).max())
    kkt(team, x, lam, 1e-7)


@pytest.mark.parametrize("seed", range(10))
def test_warm_start_from_the_solution_takes_no_step(shim, seed):
    rng = np.random.default_rng(100 + seed)
    dims = Dims(shim)
    team = Team(rng, dims, nrow=dims[4])
    s = Structured(shim, team)
    assert s.prepare() == OK and s.solve() == OK
    x, lam, active, it_cold = s.result()
    assert s.prepare(active) == OK and s.solve() == OK
    x2, lam2, _, it = s.result()
    assert it == 0
    assert np.abs(x2 - x).max() < 1e-9 * (1 + np.abs(x).max())
    team.g += 1e-3 * rng.standard_normal(team.n)   # a nearby QP: the warm set is nearly right
    assert s.prepare(active) == OK and s.solve() == OK
    x3, lam3, _, it = s.result()
    kkt(team, x3, lam3, 1e-7)


def test_infeasible_rows_are_detected(shim, qplib):
    rng = np.random.default_rng(7)
    dims = Dims(shim)
    team = Team(rng, dims, nrow=2)
    # two opposite rows on the same robot and stage that no x satisfies
    team.ra[:] = 0
    team.rb[:] = -1
    team.rk[:] = 3
    team.ja[1] = -team.ja[0]
    team.A[1] = -team.A[0]
    team.b[:] = -1.0
    s = Structured(shim, team)
    assert s.prepare() == OK
    assert s.solve() == INFEASIBLE
    assert dense(qplib, team)[0] == INFEASIBLE


def test_iteration_cap(shim):
    rng = np.random.default_rng(3)
    dims = Dims(shim)
    team = Team(rng, dims, nrow=dims[4], frac_rows=0.6, frac_bounds=0.4)
    s = Structured(shim, team)
    assert s.prepare() == OK and s.solve() == OK
    needed = s.result()[3]
    assert needed > 1
    assert s.prepare() == OK and s.solve(max_iter=1) == MAX_ITER
    assert s.result()[3] == 1
    assert s.prepare() == OK and s.solve(max_iter=needed) == OK


def test_riccati_sweep_and_half_quad_are_the_condensed_hessian(shim):
    rng = np.random.default_rng(5)
    dims = Dims(shim)
    team = Team(rng, dims, nrow=4)
    s = Structured(shim, team)
    assert s.prepare() == OK
    y = rng.standard_normal(team.n)
    assert abs(s.lib.shim_half_quad(s._d(y)) - 0.5 * y @ team.H @ y) < 1e-9 * (1 + y @ team.H @ y)
    for i in range(team.M):
        v = rng.standard_normal(team.bsz[i])
        out = v.copy()
        s.lib.shim_block_solve(i, s.ffi.from_buffer("double[]", out))
        ref = np.linalg.solve(team.H[team.block(i), team.block(i)], v)
        assert np.abs(out - ref).max() < 1e-10 * (1 + np.abs(ref).max())
    team.R = -team.R   # R + B'PB not positive definite
    assert s.prepare() == NOT_CONVEX
