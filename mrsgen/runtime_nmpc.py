"""The generated team NMPC from Python, and its adapter to the simulation's controller protocol.

`Nmpc` wraps one workspace of the generated `<spec>_nmpc` solver (numpy in, numpy out; all the
numerics and timing happen in C). `NmpcController` runs it as a real-time iteration: feedback on
the new state, read the first control, shift, preparation for the next sample.
"""

from __future__ import annotations

import numpy as np

from .model import wrap_angle
from .runtime import CSolver, Package, RtiTiming


class Nmpc(RtiTiming, CSolver):
    """The generated team NMPC. Team vectors: robot-major (M*nx states, M*nu controls)."""

    def __init__(self, package: Package, prefix: str, iterations: int | None = None,
                 kkt_tolerance: float | None = None, qp_max_iter: int | None = None):
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        p = self.problem
        self.M, self.nx, self.nu, self.N = p.M, p.nx, p.nu, p.N
        self.mnx, self.mnu = p.M * p.nx, p.M * p.nu
        self.iterations = p.iterations if iterations is None else int(iterations)
        self.kkt_tolerance = p.kkt_tolerance if kkt_tolerance is None else float(kkt_tolerance)
        self._fn("set_options")(self._ws, self.iterations, self.kkt_tolerance,
                                int(qp_max_iter or 0))
        # buffers reused every call (no allocation per step)
        self._x0 = np.zeros(self.mnx)
        self._cx0 = self._ffi.from_buffer("double[]", self._x0)
        self._u0 = np.zeros(self.mnu)
        self._cu0 = self._ffi.from_buffer("double[]", self._u0)
        self._feedback = self._fn("feedback")
        self._iterate = self._fn("iterate")
        self._prep = self._fn("preparation")
        self._shift = self._fn("shift")
        self._get = self._fn("get")

    def _set_x0(self, x_team) -> None:
        self._x0[:] = np.asarray(x_team, dtype=np.float64).reshape(-1)

    # --- the RTI phases
    def initialize(self, x_team, t: float) -> int:
        self._set_x0(x_team)
        return int(self._fn("initialize")(self._ws, self._cx0, float(t)))

    def preparation(self) -> int:
        return int(self._prep(self._ws))

    def feedback(self, x_team) -> int:
        """One QP (RTI) or, with iterations > 1, up to that many Gauss-Newton steps."""
        self._set_x0(x_team)
        fn = self._iterate if self.iterations > 1 else self._feedback
        return int(fn(self._ws, self._cx0))

    def shift(self) -> None:
        self._shift(self._ws)

    def set_time(self, t: float) -> None:
        self._fn("set_time")(self._ws, float(t))

    # --- iterated to convergence
    def solve(self, x_team, t: float, max_iter: int = 200, tol: float | None = None) -> dict:
        """Iterated to convergence from scratch (KKT residual < tol, default the spec's)."""
        self._set_x0(x_team)
        tol = self.kkt_tolerance if tol is None else float(tol)
        status = int(self._fn("solve_to")(self._ws, self._cx0, float(t), int(max_iter), tol))
        return {"u": self.controls, "x": self.states, "cost": self.cost, "kkt": self.kkt,
                "status": status, "iterations": self.gn_iterations,
                "qp_iterations": self.qp_iterations}

    # --- results
    @property
    def u0(self) -> np.ndarray:
        self._get(self._ws, self._ffi.NULL, self._ffi.NULL, self._cu0)
        return self._u0.copy()

    @property
    def controls(self) -> np.ndarray:
        cu, u = self._out(self.N * self.mnu)
        self._get(self._ws, cu, self._ffi.NULL, self._ffi.NULL)
        return u.reshape(self.N, self.mnu)

    @property
    def states(self) -> np.ndarray:
        cx, x = self._out((self.N + 1) * self.mnx)
        self._get(self._ws, self._ffi.NULL, cx, self._ffi.NULL)
        return x.reshape(self.N + 1, self.mnx)

    def reference(self) -> tuple[np.ndarray, np.ndarray]:
        cx, x = self._out((self.N + 1) * self.mnx)
        cu, u = self._out(self.N * self.mnu)
        self._fn("get_reference")(self._ws, cx, cu)
        return x.reshape(self.N + 1, self.mnx), u.reshape(self.N, self.mnu)

    def simulate(self, x_team, u_team, t: float) -> np.ndarray:
        """One step of the team model (the plant of a simulation with the solver's model)."""
        cx, _a = self._vec(x_team, self.mnx)
        cu, _b = self._vec(u_team, self.mnu)
        cn, xn = self._out(self.mnx)
        self._fn("simulate")(self._ws, cx, cu, float(t), cn)
        return xn

    @property
    def active_set(self) -> np.ndarray:
        p = self.problem
        codes = self._ffi.new("int[]", 2 * p.nq + max(p.nc, 1))
        n = int(self._fn("active_set")(self._ws, codes))
        return np.array([codes[i] for i in range(n)], dtype=int)

    @property
    def time(self) -> float:
        return float(self._fn("time")(self._ws))

    @property
    def cost(self) -> float:
        return float(self._fn("cost")(self._ws))

    @property
    def kkt(self) -> float:
        return float(self._fn("kkt")(self._ws))

    @property
    def status(self) -> int:
        return int(self._fn("status")(self._ws))

    @property
    def qp_iterations(self) -> int:
        return int(self._fn("qp_iterations")(self._ws))

    @property
    def gn_iterations(self) -> int:
        return int(self._fn("gn_iterations")(self._ws))

    @property
    def relaxations(self) -> int:
        """QPs that were infeasible and solved with the violated rows of their first stages kept
        no worse than the plan."""
        return int(self._fn("relaxations")(self._ws))

    def set_options(self, iterations: int | None = None, kkt_tolerance: float | None = None,
                    qp_max_iter: int | None = None) -> None:
        """Gauss-Newton steps per sample, KKT tolerance, QP iteration limit (None: unchanged)."""
        if iterations is not None:
            self.iterations = int(iterations)
        if kkt_tolerance is not None:
            self.kkt_tolerance = float(kkt_tolerance)
        self._fn("set_options")(self._ws, self.iterations, self.kkt_tolerance,
                                int(qp_max_iter or 0))

    def set_row_distances(self, d) -> None:
        """Distances each collision row of a stage keeps (pairs, then observer rows)."""
        cd, _ = self._vec(d, self.problem.nc_stage)
        self._checked("set_row_distances", cd)


class NmpcController:
    """The controller protocol of mrsgen.sim over the generated NMPC (real-time iteration).

    reset(x_team, t0): initialise (reference speeds, forward simulation) and prepare.
    control(x_team, t, P_team) -> u (M, nu): feedback on the state, first control, shift,
    preparation. A failed feedback still returns the solver's fallback (the shifted previous
    plan), clipped to the limits, and is counted in `failures`.
    A fed-back heading that jumped from the plan's prediction by more than replan_heading_jump
    (an estimator that settled in another basin, say) restarts the plan from the reference
    speeds: the warm start only helps near its prediction, and a plan made for a heading off by
    pi drives the robot backwards for good.
    With the estimate's covariances P_team (M, nx, nx), the collision rows keep margin_sigmas
    standard deviations of the estimated distance more (at most max_margin), from the next
    preparation on: the robots' true distances then stay outside the radii too.
    """

    def __init__(self, package_or_solver, **options):
        self.solver = (package_or_solver if isinstance(package_or_solver, Nmpc)
                       else package_or_solver.nmpc(**options))
        p = self.solver.problem
        self.M, self.nu, self.dt = p.M, p.nu, p.dt
        self._lo = np.array(p.u_min).reshape(p.M, p.nu)
        self._hi = np.array(p.u_max).reshape(p.M, p.nu)
        self.status = 0
        self.failures = 0
        self.last_feedback_s = 0.0
        self.last_preparation_s = 0.0
        col = self.solver.package.spec.controller.collision
        self.margin_sigmas = col.margin_sigmas if col else 0.0
        self.max_margin = col.max_margin if col else 0.0
        self._position = [i for i, n in enumerate(p.states) if n != "phi"]
        self._heading = p.heading
        self.replan_heading_jump = self.solver.package.spec.solver.replan_heading_jump
        self.replans = 0
        self._rows = [(r.a, r.b) for r in p.rows]
        self._d0 = np.array(p.row_distances)

    def reset(self, x_team, t0: float) -> None:
        s = self.solver
        s.initialize(x_team, t0)
        self.status = s.preparation()
        self.failures = 0
        self.last_feedback_s = 0.0
        self.last_preparation_s = s.preparation_time

    @property
    def relaxations(self) -> int:
        return self.solver.relaxations

    def row_distances(self, x_team, P_team) -> np.ndarray:
        """Distances the collision rows keep given the estimates: the spec's plus margin_sigmas
        standard deviations of each estimated distance (along the line between the two
        robots, the estimates independent), at most max_margin."""
        pos = self._position
        x = np.asarray(x_team, dtype=float).reshape(self.M, -1)[:, pos]
        cov = [np.asarray(P)[np.ix_(pos, pos)] for P in P_team]
        sigma = np.zeros(len(self._rows))
        for r, (a, b) in enumerate(self._rows):
            d = x[a] - (x[b] if b >= 0 else 0.0)
            u = d / max(np.linalg.norm(d), 1e-9)
            var = u @ cov[a] @ u + (u @ cov[b] @ u if b >= 0 else 0.0)
            sigma[r] = np.sqrt(max(var, 0.0))
        return self._d0 + np.minimum(self.margin_sigmas * sigma, self.max_margin)

    def _heading_jumped(self, x_team) -> bool:
        if not self.replan_heading_jump > 0:
            return False
        predicted = self.solver.states[0].reshape(self.M, -1)[:, self._heading]
        now = np.asarray(x_team, dtype=float).reshape(self.M, -1)[:, self._heading]
        jump = np.abs(wrap_angle(now - predicted))
        return bool(np.any(jump > self.replan_heading_jump))

    def control(self, x_team, t: float, P_team=None) -> np.ndarray:
        s = self.solver
        drift = abs(s.time - t)
        if drift > 0.5 * self.dt:
            # out of step with the plan (e.g. a missed sample): start again at this time
            s.initialize(x_team, t)
            s.preparation()
        elif drift > 1e-9 * max(1.0, abs(t)):
            s.set_time(t)
            s.preparation()
        elif self._heading_jumped(x_team):
            s.initialize(x_team, t)
            s.preparation()
            self.replans += 1
        self.status = s.feedback(x_team)
        self.last_feedback_s = s.feedback_time
        if self.status != 0:
            self.failures += 1
        u = np.clip(s.u0.reshape(self.M, self.nu), self._lo, self._hi)
        s.shift()
        if P_team is not None and self.margin_sigmas > 0 and len(self._rows):
            s.set_row_distances(self.row_distances(x_team, P_team))
        s.preparation()
        self.last_preparation_s = s.preparation_time
        return u
