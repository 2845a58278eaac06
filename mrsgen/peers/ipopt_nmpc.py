"""The team NMPC as a CasADi + IPOPT NLP: the peer the generated solver is benchmarked against.

The same problem as problems/nmpc.py (multiple shooting with the spec's integrator, LSQ cost with
the heading errors on the branch of the first state's (the references' headings continuous along
the horizon, whole turns of x0 against its reference taken off), each heading weight times the
share its reference keeps and, in formulation "reach", the turn's price at the last stage (times
the same share), control bounds, collision constraints at stages 1..N, hard or soft), with the
IR's weights, solved to convergence by IPOPT, warm-started from the previous solution shifted.
"""

from __future__ import annotations

from typing import Any, cast

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from ..model import (
    collision_pairs,
    lifted_discrete,
    observer_constraint,
    pair_constraint,
    team_layout,
    team_models,
    wrap_angle,
)
from ..problems.nmpc import SOFT_QUADRATIC, nmpc_problem, turn_price
from ..spec import Spec, load_spec


def heading_targets(reference: np.ndarray, heading0: float) -> np.ndarray:
    """A robot's reference headings over the horizon as the errors are measured from them: made
    continuous (no jump of 2 pi between stages) and moved by the whole turns between the first
    state's heading and the first reference (the generated NMPC's unwrap_reference and
    heading_branch)."""
    out = np.array(reference, dtype=float)
    for k in range(1, out.size):
        out[k] = out[k - 1] + wrap_angle(out[k] - out[k - 1])
    d = heading0 - out[0]
    return cast(np.ndarray, out + (d - wrap_angle(d)))


class IpoptNmpc:
    """Team vectors as the generated NMPC's: states in the team's state space (M*nx), controls
    each robot's own speeds in turn (mnu)."""

    def __init__(self, spec: Spec | str, tol: float = 1e-8, print_level: int = 0,
                 max_iter: int = 500) -> None:
        if not isinstance(spec, Spec):
            spec = load_spec(spec)
        self.spec, self.tol = spec, tol
        self.models = models = team_models(spec)
        self.layout = layout = team_layout(models)
        m0 = models[0]
        ir = nmpc_problem(spec, models)
        self.M, self.nx, self.mnu, self.N = len(models), layout.nx, ir.mnu, spec.controller.horizon
        self.uo, self.nu_of = ir.u_offsets, ir.nu_of
        self.dt = spec.dt
        M, nx, mnu, N = self.M, self.nx, self.mnu, self.N
        col = spec.controller.collision
        Q, P, R = np.array(ir.Q), np.array(ir.P), np.array(ir.R)
        self.soft = bool(col is not None and col.mode == "soft")

        X = ca.SX.sym("X", M * nx, N + 1)
        U = ca.SX.sym("U", mnu, N)
        x0 = ca.SX.sym("x0", M * nx)
        Xr = ca.SX.sym("Xr", M * nx, N + 1)
        Ur = ca.SX.sym("Ur", mnu, N)
        Xi = ca.SX.sym("Xi", m0.nxi, N)
        Hw = ca.SX.sym("Hw", M, N + 1)
        steps = [lifted_discrete(m, layout, i) for i, m in enumerate(models)]
        J: Any = 0   # the cost, a CasADi expression from its first term on
        g = [X[:, 0] - x0]
        lbg, ubg = [0.0] * (M * nx), [0.0] * (M * nx)
        hs = []
        for k in range(N):
            for i in range(M):
                xi_k = X[i * nx:(i + 1) * nx, k]
                us = slice(self.uo[i], self.uo[i] + self.nu_of[i])
                eu = U[us, k] - Ur[us, k]
                J += ca.sum1(R[us] * eu**2)
                g.append(steps[i](xi_k, U[us, k], Xi[:, k]) - X[i * nx:(i + 1) * nx, k + 1])
                lbg += [0.0] * nx
                ubg += [0.0] * nx
        head = layout.heading
        for k in range(1, N + 1):
            W = P if k == N else Q
            for i in range(M):
                e = X[i * nx:(i + 1) * nx, k] - Xr[i * nx:(i + 1) * nx, k]
                share = ca.vertcat(*[Hw[i, k] if j == head else 1 for j in range(nx)])
                J += ca.sum1(W[i * nx:(i + 1) * nx] * share * e**2)
                if k == N and ir.turn_price[i][3] > 0:  # the turn's price c(v) |e|^3
                    c = turn_price(ir.turn_price[i], Ur[self.uo[i] + ir.forward_speed, N - 1])
                    J += Hw[i, N] * c * ca.fabs(e[head]) ** 3
            if col is not None:
                pos = list(layout.position)
                p = [X[i * nx:(i + 1) * nx, k][pos] for i in range(M)]
                for a, b in collision_pairs(M):
                    hs.append(pair_constraint(p[a], p[b], col.robot_radius))
                for a in range(M):
                    hs.append(observer_constraint(p[a], col.robot_radius, col.observer_radius))
        w = [ca.vec(X), ca.vec(U)]
        self.ns = len(hs) if self.soft else 0
        if hs:
            h = ca.vertcat(*hs)
            if self.soft:
                assert col is not None   # soft rows are the collision section's
                S = ca.SX.sym("S", len(hs))
                w.append(S)
                J += col.soft_weight * ca.sum1(S) + SOFT_QUADRATIC * ca.sum1(S**2)
                h = h - S
            g.append(h)
            lbg += [-np.inf] * len(hs)
            ubg += [0.0] * len(hs)
        self.nh = len(hs)
        nlp = {"x": ca.vertcat(*w), "f": J, "g": ca.vertcat(*g),
               "p": ca.vertcat(x0, ca.vec(Xr), ca.vec(Ur), ca.vec(Xi), ca.vec(Hw))}
        opts: dict[str, Any] = {"ipopt.print_level": print_level, "print_time": False,
                                "record_time": True, "ipopt.tol": tol,
                                "ipopt.max_iter": max_iter, "ipopt.sb": "yes"}
        self.solver = ca.nlpsol("nmpc_ipopt", "ipopt", nlp, opts)
        self.lbg, self.ubg = np.array(lbg), np.array(ubg)
        lo = np.array([r.limits[n][0] for r, m in zip(spec.observed, models, strict=True)
                       for n in m.speeds])
        hi = np.array([r.limits[n][1] for r, m in zip(spec.observed, models, strict=True)
                       for n in m.speeds])
        self.u_min, self.u_max = lo, hi
        nX, nU = M * nx * (N + 1), mnu * N
        self.nX, self.nU = nX, nU
        self.lbx = np.concatenate([np.full(nX, -np.inf), np.tile(lo, N), np.zeros(self.ns)])
        self.ubx = np.concatenate([np.full(nX, np.inf), np.tile(hi, N), np.full(self.ns, np.inf)])
        self._steps = steps
        self._obs = m0.observer_speed_function
        self._prev: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self.last_time_s = 0.0

    def horizon_data(self, t: float, x_team: ArrayLike | None = None
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """References, speeds, observer speeds and heading-weight shares of the horizon at t;
        with x_team the reference headings are those the errors are measured from (continuous
        along the horizon, on the branch of x_team's headings)."""
        M, N, dt, nx = self.M, self.N, self.dt, self.nx
        Xr = np.zeros((M * nx, N + 1))
        Ur = np.zeros((self.mnu, N))
        Xi = np.zeros((self.models[0].nxi, N))
        Hw = np.zeros((M, N + 1))
        for k in range(N + 1):
            tk = t + k * dt
            for i, m in enumerate(self.models):
                xr, ur = m.reference(tk)
                Xr[i * nx:(i + 1) * nx, k] = self.layout.lift(i, np.array(xr).ravel())
                Hw[i, k] = float(m.heading_weight(tk))
                if k < N:
                    Ur[self.uo[i]:self.uo[i] + self.nu_of[i], k] = np.array(ur).ravel()
            if k < N:
                Xi[:, k] = np.array(self._obs(tk)).ravel()
        if x_team is not None:
            x0 = np.asarray(x_team, dtype=float).ravel()
            for i in range(M):
                row = i * nx + self.layout.heading
                Xr[row] = heading_targets(Xr[row], x0[row])
        return Xr, Ur, Xi, Hw

    def initial_guess(self, x_team: ArrayLike, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Reference speeds (clipped) and the states they produce from x_team."""
        Xr, Ur, Xi, _ = self.horizon_data(t)
        U = np.clip(Ur, self.u_min[:, None], self.u_max[:, None])
        X = np.zeros((self.M * self.nx, self.N + 1))
        X[:, 0] = np.asarray(x_team, dtype=float).ravel()
        nx = self.nx
        for k in range(self.N):
            for i in range(self.M):
                us = slice(self.uo[i], self.uo[i] + self.nu_of[i])
                X[i * nx:(i + 1) * nx, k + 1] = np.array(self._steps[i](
                    X[i * nx:(i + 1) * nx, k], U[us, k], Xi[:, k])).ravel()
        return X, U

    def solve(self, x_team: ArrayLike, t: float, warm: bool = True,
              shift: int = 1) -> dict[str, Any]:
        """Solve from x_team at time t; warm: start from the previous solution moved `shift`
        stages (its last stage repeated), else from reference speeds + forward simulation."""
        x_team = np.asarray(x_team, dtype=float).ravel()
        Xr, Ur, Xi, Hw = self.horizon_data(t, x_team)
        if warm and self._prev is not None:
            X, U, S = self._prev
            n = min(max(int(shift), 0), self.N)
            X = np.hstack([X[:, n:], np.repeat(X[:, -1:], n, axis=1)])
            U = np.hstack([U[:, n:], np.repeat(U[:, -1:], n, axis=1)])
            X[:, 0] = x_team
            if self.ns:
                per = self.nh // self.N
                S = np.concatenate([S[n * per:], np.zeros(n * per)])
        else:
            X, U = self.initial_guess(x_team, t)
            S = np.zeros(self.ns)
        w0 = np.concatenate([X.ravel(order="F"), U.ravel(order="F"), S])
        p = np.concatenate([x_team, Xr.ravel(order="F"), Ur.ravel(order="F"),
                            Xi.ravel(order="F"), Hw.ravel(order="F")])
        sol = self.solver(x0=w0, p=p, lbx=self.lbx, ubx=self.ubx, lbg=self.lbg, ubg=self.ubg)
        stats = self.solver.stats()
        w = np.array(sol["x"]).ravel()
        X = w[:self.nX].reshape((self.M * self.nx, self.N + 1), order="F")
        U = w[self.nX:self.nX + self.nU].reshape((self.mnu, self.N), order="F")
        S = w[self.nX + self.nU:]
        self._prev = (X, U, S)
        self.last_time_s = float(stats.get("t_wall_total", stats.get("t_wall_nmpc_ipopt", 0.0)))
        return {"u": U.T.copy(), "x": X.T.copy(), "cost": float(sol["f"]),
                "status": stats["return_status"], "success": bool(stats["success"]),
                "iterations": int(stats["iter_count"]), "time_s": self.last_time_s}

    def reset(self) -> None:
        """Forgets the last solution: the next warm solve starts cold."""
        self._prev = None
