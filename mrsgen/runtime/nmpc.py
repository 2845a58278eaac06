"""The generated team NMPC from Python: one workspace of `<spec>_nmpc` (numpy in, numpy out;
the numerics and timing happen in C). The loop around it (margins, replans) is the station's.

The per-sample calls (initialize, preparation, feedback, shift, set_time, solve) return the C
status; the settings (set_options, set_row_distances) and simulate raise SolverError on a
refusal (the C workspace is then unchanged)."""

from __future__ import annotations

from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from .csolver import CSolver, RtiTiming, SolverPackage


class Nmpc(RtiTiming, CSolver):
    """The generated team NMPC. Team vectors: robot-major (M*nx states in the team's state space,
    mnu controls: each robot's own speeds in turn)."""

    def __init__(self, package: SolverPackage, prefix: str, iterations: int | None = None,
                 kkt_tolerance: float | None = None, qp_cap: int | None = None,
                 inside: tuple[Any, Any] | None = None) -> None:
        super().__init__(package, prefix, inside)
        if inside is None:
            self._fn("init")(self._ws)
        p = self.problem
        self.M, self.nx, self.nu, self.N = p.M, p.nx, p.nu, p.N
        self.mnx, self.mnu = p.M * p.nx, p.mnu
        self.iterations = p.iterations if iterations is None else int(iterations)
        self.kkt_tolerance = p.kkt_tolerance if kkt_tolerance is None else float(kkt_tolerance)
        if inside is None or iterations is not None or kkt_tolerance is not None:
            self._checked("set_options", self.iterations, self.kkt_tolerance, int(qp_cap or 0))
        # buffers reused every call (no allocation per step)
        self._x0: np.ndarray = np.zeros(self.mnx)
        self._cx0 = self._ffi.from_buffer("double[]", self._x0)
        self._u0: np.ndarray = np.zeros(self.mnu)
        self._cu0 = self._ffi.from_buffer("double[]", self._u0)
        self._feedback = self._fn("feedback")
        self._iterate = self._fn("iterate")
        self._prep = self._fn("preparation")
        self._shift = self._fn("shift")
        self._get = self._fn("get")

    def _set_x0(self, x_team: ArrayLike) -> None:
        self._x0[:] = np.asarray(x_team, dtype=np.float64).reshape(-1)

    # --- the RTI phases
    def initialize(self, x_team: ArrayLike, t: float) -> int:
        """A new plan at t from the team state: the reference speeds and the states they produce."""
        self._set_x0(x_team)
        return int(self._fn("initialize")(self._ws, self._cx0, float(t)))

    def preparation(self) -> int:
        """Linearises and condenses at the plan (off the latency); its status."""
        return int(self._prep(self._ws))

    def feedback(self, x_team: ArrayLike) -> int:
        """One QP (RTI) or, with iterations > 1, up to that many Gauss-Newton steps."""
        self._set_x0(x_team)
        fn = self._iterate if self.iterations > 1 else self._feedback
        return int(fn(self._ws, self._cx0))

    def shift(self) -> int:
        """Moves the plan one stage (the last gets the reference speeds), time by dt."""
        return int(self._shift(self._ws))

    def restart_turns(self) -> int:
        """Robots whose plan (facing away from their path) was replaced by a turn, between
        shift and preparation."""
        count = self._ffi.new("int *")
        self._checked("restart_turns", count)
        return int(count[0])

    def set_time(self, t: float) -> int:
        """The plan's time moved to t (a resync); preparation must follow."""
        return int(self._fn("set_time")(self._ws, float(t)))

    # --- iterated to convergence
    def solve(self, x_team: ArrayLike, t: float, max_iter: int = 200,
              tol: float | None = None) -> dict[str, Any]:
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
        """The plan's first team controls (mnu), within the limits."""
        self._get(self._ws, self._ffi.NULL, self._ffi.NULL, self._cu0)
        return cast(np.ndarray, self._u0.copy())

    @property
    def controls(self) -> np.ndarray:
        """The plan's controls (N, mnu)."""
        cu, u = self._out(self.N * self.mnu)
        self._get(self._ws, cu, self._ffi.NULL, self._ffi.NULL)
        return u.reshape(self.N, self.mnu)

    @property
    def states(self) -> np.ndarray:
        """The plan's states (N + 1, M nx), stage j at time + j dt."""
        cx, x = self._out((self.N + 1) * self.mnx)
        self._get(self._ws, self._ffi.NULL, cx, self._ffi.NULL)
        return x.reshape(self.N + 1, self.mnx)

    def reference(self) -> tuple[np.ndarray, np.ndarray]:
        """The reference over the horizon: states (N + 1, M nx), speeds (N, mnu)."""
        cx, x = self._out((self.N + 1) * self.mnx)
        cu, u = self._out(self.N * self.mnu)
        self._fn("get_reference")(self._ws, cx, cu)
        return x.reshape(self.N + 1, self.mnx), u.reshape(self.N, self.mnu)

    def reference_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The team's reference state (M*nx) and speeds (M*nu) at time t."""
        cx, x = self._out(self.mnx)
        cu, u = self._out(self.mnu)
        self._fn("reference_at")(self._ws, float(t), cx, cu)
        return x, u

    def pack(self, u_rows: ArrayLike) -> np.ndarray:
        """(M, nu) rows, each robot's own speeds first (the station's commands) -> the NMPC's
        team controls (mnu)."""
        rows = np.asarray(u_rows, dtype=float).reshape(self.M, -1)
        p = self.problem
        return np.concatenate([rows[i, :n] for i, n in enumerate(p.nu_of)])

    def simulate(self, x_team: ArrayLike, u_team: ArrayLike, t: float) -> np.ndarray:
        """One step of the team model (the plant of a simulation with the solver's model)."""
        cx, _a = self._vec(x_team, self.mnx)
        cu, _b = self._vec(u_team, self.mnu)
        cn, xn = self._out(self.mnx)
        self._checked("simulate", cx, cu, float(t), cn)
        return xn

    @property
    def active_set(self) -> np.ndarray:
        """The working set for the next QP (codes as in mrs_qp.h)."""
        p = self.problem
        codes = self._ffi.new("int[]", 2 * p.nq + max(p.nc, 1))
        n = int(self._fn("active_set")(self._ws, codes))
        return np.array([codes[i] for i in range(n)], dtype=int)

    @property
    def time(self) -> float:
        """Time of the plan's stage 0."""
        return float(self._fn("time")(self._ws))

    @property
    def cost(self) -> float:
        """Cost of the plan."""
        return float(self._fn("cost")(self._ws))

    @property
    def kkt(self) -> float:
        """KKT residual at the last linearisation with the last QP's multipliers."""
        return float(self._fn("kkt")(self._ws))

    @property
    def status(self) -> int:
        """Status of the last feedback, iterate or solve that was not refused."""
        return int(self._fn("status")(self._ws))

    @property
    def qp_iterations(self) -> int:
        """QP iterations of the last feedback, iterate or solve."""
        return int(self._fn("qp_iterations")(self._ws))

    @property
    def live_rows(self) -> int:
        """Collision rows in the last prepared QP (the structured QP prunes the others)."""
        return int(self._fn("live_rows")(self._ws))

    @property
    def gn_iterations(self) -> int:
        """Gauss-Newton steps of the last feedback, iterate or solve."""
        return int(self._fn("gn_iterations")(self._ws))

    @property
    def relaxations(self) -> int:
        """QPs that were infeasible and solved with the violated rows of their first stages kept
        no worse than the plan."""
        return int(self._fn("relaxations")(self._ws))

    @property
    def capped(self) -> int:
        """Feedbacks the cap of active-set changes ended (a safe answer each), since init."""
        return int(self._fn("capped")(self._ws))

    def set_options(self, iterations: int | None = None, kkt_tolerance: float | None = None,
                    qp_cap: int | None = None) -> None:
        """Gauss-Newton steps per sample, KKT tolerance, the cap of one feedback's active-set
        changes (None: unchanged)."""
        iterations = self.iterations if iterations is None else int(iterations)
        kkt_tolerance = self.kkt_tolerance if kkt_tolerance is None else float(kkt_tolerance)
        self._checked("set_options", iterations, kkt_tolerance, int(qp_cap or 0))
        self.iterations, self.kkt_tolerance = iterations, kkt_tolerance

    def set_row_distances(self, d: ArrayLike) -> None:
        """Distances each collision row of a stage keeps (pairs, then observer rows)."""
        cd, _ = self._vec(d, self.problem.nc_stage)
        self._checked("set_row_distances", cd)
