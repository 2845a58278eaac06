"""The MHE's NLP in CasADi + IPOPT: the benchmark peer of the generated solver (and a reference).

The same problem as templates/mhe.c.j2: multiple shooting over a window of n samples, decision
variables the states and the speeds [u; xi] of each interval, the LSQ cost of the arrival prior
(mean xbar, covariance P0 = A^-1), the measurements (V) and the odometry (W), the speed and
state bounds of the MheProblem. One NLP per window length (built once), solved from a given
initial point.
"""

from __future__ import annotations

import time
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from ..model import team_models
from ..problems.mhe import NO_BOUND, mhe_problem
from ..spec import Spec


def _ipopt_bounds(bounds: ArrayLike) -> np.ndarray:
    """The IR's +-NO_BOUND as IPOPT's infinities."""
    b = np.asarray(bounds, dtype=float)
    return np.where(np.abs(b) >= NO_BOUND, np.sign(b) * np.inf, b)


class IpoptMhe:
    """CasADi+IPOPT on the MHE window of one robot."""

    def __init__(self, spec: Spec, robot: str, tol: float = 1e-8,
                 options: dict[str, Any] | None = None) -> None:
        self.spec = spec
        self.model = next(m for m in team_models(spec) if m.name == robot)
        self.problem = mhe_problem(spec, self.model)
        self.tol = tol
        self.options = options or {}
        self._solvers: dict[int, tuple[Any, np.ndarray, np.ndarray, int]] = {}

    def _solver(self, n: int) -> tuple[Any, np.ndarray, np.ndarray, int]:
        if n in self._solvers:
            return self._solvers[n]
        m, p = self.model, self.problem
        nx, nw, ny = m.nx, p.nw, m.ny
        X = ca.SX.sym("X", nx, n)
        Wv = ca.SX.sym("W", nw, max(n - 1, 0))
        xbar = ca.SX.sym("xbar", nx)
        A = ca.SX.sym("A", nx, nx)
        Y = ca.SX.sym("Y", ny, n)
        Od = ca.SX.sym("O", nw, max(n - 1, 0))
        vw = ca.SX.sym("V", ny)
        ww = ca.SX.sym("Wd", nw)
        e0 = X[:, 0] - xbar
        J = ca.mtimes([e0.T, A, e0])
        g = []
        for k in range(n):
            r = m.measurement_residual(Y[:, k], X[:, k])
            J += ca.sum1(vw * r**2)
        for k in range(n - 1):
            e = Wv[:, k] - Od[:, k]
            J += ca.sum1(ww * e**2)
            g.append(X[:, k + 1] - m.discrete(X[:, k], Wv[:nw - m.nxi, k], Wv[nw - m.nxi:, k]))
        z = ca.vertcat(ca.vec(X), ca.vec(Wv))
        par = ca.vertcat(xbar, ca.vec(A), ca.vec(Y), ca.vec(Od), vw, ww)
        opts: dict[str, Any] = {"ipopt.print_level": 0, "print_time": False, "ipopt.tol": self.tol,
                "ipopt.sb": "yes"}
        opts.update(self.options)
        solver = ca.nlpsol("mhe", "ipopt", {"x": z, "f": J, "g": ca.vertcat(*g), "p": par}, opts)
        lbz = np.concatenate([np.tile(_ipopt_bounds(p.x_lower), n),
                              np.tile(_ipopt_bounds(p.w_lower), n - 1)])
        ubz = np.concatenate([np.tile(_ipopt_bounds(p.x_upper), n),
                              np.tile(_ipopt_bounds(p.w_upper), n - 1)])
        self._solvers[n] = (solver, lbz, ubz, len(g) * nx if g else 0)
        return self._solvers[n]

    def solve(self, window: dict[str, Any], odometry_weight: ArrayLike,
              measurement_weight: ArrayLike, x_init: ArrayLike | None = None,
              w_init: ArrayLike | None = None) -> dict[str, Any]:
        """window: as Mhe.window() (n, y, odometry, xbar, P0 and the initial x, w)."""
        n = int(window["n"])
        solver, lbz, ubz, ng = self._solver(n)
        nx = self.model.nx
        x_init = window["x"] if x_init is None else x_init
        w_init = window["w"] if w_init is None else w_init
        z0 = np.concatenate([np.asarray(x_init).reshape(n, nx).ravel(),
                             np.asarray(w_init).reshape(max(n - 1, 0), -1).ravel()])
        A = np.linalg.inv(np.asarray(window["P0"]))
        A = 0.5 * (A + A.T)
        par = np.concatenate([window["xbar"], A.T.ravel(), np.asarray(window["y"]).ravel(),
                              np.asarray(window["odometry"]).ravel(),
                              measurement_weight, odometry_weight])
        t0 = time.perf_counter()
        sol = solver(x0=z0, p=par, lbx=lbz, ubx=ubz, lbg=np.zeros(ng), ubg=np.zeros(ng))
        wall = time.perf_counter() - t0
        stats = solver.stats()
        z = np.asarray(sol["x"]).ravel()
        return {"x": z[:nx * n].reshape(n, nx), "w": z[nx * n:].reshape(max(n - 1, 0), -1),
                "cost": float(sol["f"]), "success": bool(stats["success"]),
                "iterations": int(stats.get("iter_count", -1)),
                "time_s": float(stats.get("t_wall_total", wall)), "wall_s": wall}
