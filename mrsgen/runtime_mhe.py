"""The generated MHE from Python: `Mhe` (one C workspace) and `MheEstimator` (the sim adapter).

`MheEstimator` implements the estimator protocol of mrsgen.sim: `start(y)`, then every sample
`step(y, u_odo, xi_odo)`, with `x`, `P`, `last_time_s` and `status` after each call. While the
window fills it runs several instances of the same generated solver side by side, one per initial
heading hypothesis (the heading is not measured and the MHE is not convex in it), reports the one of
lowest cost, and keeps only that one once the window is full.
"""

from __future__ import annotations

import numpy as np

from .model import wrap_angle
from .runtime import CSolver, EstimateAccess, Package, RtiTiming

# With several hypotheses the heading prior carries no information (each hypothesis would otherwise
# be pulled to its own arbitrary mean and their costs would not compare): effectively flat.
FLAT_HEADING_SIGMA = 100.0


class Mhe(EstimateAccess, RtiTiming, CSolver):
    """The generated MHE of one robot (one workspace)."""

    def __init__(self, package: Package, prefix: str, iterations: int | None = None):
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        p = self.problem
        self.nx, self.nu, self.nxi, self.ny, self.ne = p.nx, p.nu, p.nxi, p.ny, p.ne
        self.nw = p.nw
        if iterations is not None:
            self.set_iterations(iterations)

    # configuration
    def set_noise(self, odometry_sigma, measurement_sigma) -> None:
        odo, _a = self._vec(odometry_sigma, self.nw)
        meas, _b = self._vec(measurement_sigma, self.ny)
        self._fn("set_noise")(self._ws, odo, meas)

    def set_weights(self, odometry_weight, measurement_weight) -> None:
        odo, _a = self._vec(odometry_weight, self.nw)
        meas, _b = self._vec(measurement_weight, self.ny)
        self._fn("set_weights")(self._ws, odo, meas)

    def set_iterations(self, iterations: int) -> None:
        self._fn("set_iterations")(self._ws, int(iterations))

    def set_heading(self, phi: float) -> None:
        self._fn("set_heading")(self._ws, float(phi))

    def rotate_heading(self, delta: float) -> None:
        self._fn("rotate_heading")(self._ws, float(delta))

    def copy_from(self, other: Mhe) -> None:
        """This workspace becomes a copy of other's (same solver; the struct holds no pointers)."""
        if other.prefix != self.prefix:
            raise ValueError(f"cannot copy {other.prefix} into {self.prefix}")
        self._ffi.memmove(self._memory, other._memory, len(self._memory))

    def set_prior(self, xbar, P0) -> None:
        cx, _a = self._vec(xbar, self.nx)
        cP, _b = self._vec(P0, self.nx * self.nx)
        self._fn("set_prior")(self._ws, cx, cP)

    # the RTI cycle
    def start(self, y) -> int:
        cy, _ = self._vec(y, self.ny)
        return self._call("start", cy)

    def preparation(self) -> int:
        return self._call("preparation")

    def feedback(self, y, u, xi) -> int:
        cy, _a = self._vec(y, self.ny)
        cu, _b = self._vec(u, self.nu)
        cxi, _c = self._vec(xi, self.nxi)
        return self._call("feedback", cy, cu, cxi)

    def iterate(self, max_iter: int = 50, tol: float = 1e-10) -> int:
        return self._call("iterate", int(max_iter), float(tol))

    # results
    def window(self) -> dict:
        """The current window: n samples, states (n, nx), speeds (n-1, nw), data, prior."""
        ns = self.ne + 1
        cx, x = self._out(ns * self.nx)
        cw, w = self._out(self.ne * self.nw)
        cb, xbar = self._out(self.nx)
        cP, P0 = self._out(self.nx * self.nx)
        n = int(self._fn("get_window")(self._ws, cx, cw, cb, cP))
        cy, y = self._out(ns * self.ny)
        co, odo = self._out(self.ne * self.nw)
        self._fn("get_data")(self._ws, cy, co)
        return {"n": n, "x": x.reshape(ns, self.nx)[:n], "w": w.reshape(self.ne, self.nw)[:n - 1],
                "y": y.reshape(ns, self.ny)[:n], "odometry": odo.reshape(self.ne, self.nw)[:n - 1],
                "xbar": xbar, "P0": P0.reshape(self.nx, self.nx)}

    @property
    def cost(self) -> float:
        return float(self._fn("cost")(self._ws))

    @property
    def model_cost(self) -> float:
        return float(self._fn("model_cost")(self._ws))

    @property
    def n(self) -> int:
        return int(self._fn("window")(self._ws))

    @property
    def active_bounds(self) -> int:
        return int(self._fn("active_bounds")(self._ws))

    @property
    def last_iterations(self) -> int:
        return int(self._fn("last_iterations")(self._ws))


class MheEstimator:
    """Estimator protocol over the generated MHE with heading hypotheses while the window fills.

    hypotheses: number of initial headings spread over the circle (default: the spec's
    estimator.heading_hypotheses; 1 = a single MHE started at heading 0, as eq. 14).
    keep_until: samples after which only the best hypothesis is kept (default: the spec's
    estimator.hypotheses_samples, else NE + 1, the window is full). iterations: GN iterations per
    sample (default: the spec's estimator.iterations).
    heading_prior_sigma: the arrival prior's heading sigma at start (default: flat, 100 rad, with
    several hypotheses; the spec's estimator.initial.heading_sigma with one).
    restarts: when the hypotheses are reduced to one, each hypothesis is iterated to convergence
    and the best one is restarted with its heading trajectory turned by `restarts` offsets spread
    over the circle, each iterated to convergence; the lowest cost wins. The window's heading has
    several local minima (two basins 0.5-1 rad apart are common while the motion is short), and a
    real-time iteration started early can settle in the wrong one: the restarts cost a few ms once
    and find the better basin.
    """

    def __init__(self, package: Package, robot: str, hypotheses: int | None = None,
                 iterations: int | None = None, keep_until: int | None = None,
                 restarts: int = 8,
                 refine_iterations: int = 30, heading_prior_sigma: float | None = None,
                 odometry_sigma=None, measurement_sigma=None):
        prefix = f"{package.spec.name}_{robot}_mhe"
        self.problem = package.problems[prefix]
        self.package, self.robot = package, robot
        self.headings = self.problem.hypotheses(hypotheses)
        if keep_until is None:
            keep_until = package.spec.estimator.hypotheses_samples or self.problem.ne + 1
        self.keep_until = int(keep_until)
        self.solvers = [Mhe(package, prefix, iterations=iterations) for _ in self.headings]
        self.restarts = int(restarts)
        self.refine_iterations = int(refine_iterations)
        self._scratch = Mhe(package, prefix, iterations=iterations) if restarts else None
        self.refinements = 0
        self._usable = (package.status.OK, package.status.NOT_CONVERGED)
        if heading_prior_sigma is None and len(self.headings) > 1:
            heading_prior_sigma = FLAT_HEADING_SIGMA
        self.heading_prior_sigma = heading_prior_sigma
        self._noise = None
        if odometry_sigma is not None or measurement_sigma is not None:
            self.set_noise(odometry_sigma if odometry_sigma is not None
                           else self.problem.odometry_sigma,
                           measurement_sigma if measurement_sigma is not None
                           else self.problem.measurement_sigma)
        nx = self.problem.nx
        self.x, self.P = np.zeros(nx), np.eye(nx)
        self.last_time_s = 0.0
        self.last_feedback_s = self.last_preparation_s = 0.0
        self.status = 0
        self.samples = 0
        self.best = 0
        self.cost = 0.0

    def set_noise(self, odometry_sigma, measurement_sigma) -> None:
        self._noise = (np.asarray(odometry_sigma, float), np.asarray(measurement_sigma, float))
        for s in self.solvers:
            s.set_noise(*self._noise)

    def start(self, y) -> None:
        y = np.asarray(y, float)
        status, prep = 0, 0.0
        for solver, phi in zip(self.solvers, self.headings, strict=True):
            st = solver.start(y)
            solver.set_heading(phi)
            if self.heading_prior_sigma is not None:
                w = solver.window()
                P0 = w["P0"].copy()
                h = self.problem.heading
                P0[h, :] = P0[:, h] = 0.0
                P0[h, h] = self.heading_prior_sigma**2
                solver.set_prior(w["xbar"], P0)
            st = st or solver.preparation()
            prep += solver.preparation_time
            status = status or st
        self.samples = 1
        self.status = status  # on failure the estimate is eq. 14's guess (or zeros), flagged
        self.best = 0
        self._publish(prep, 0.0)

    def step(self, y, u_odo, xi_odo) -> None:
        y = np.asarray(y, float)
        fb = prep = 0.0
        statuses = []
        for solver in self.solvers:
            st = solver.feedback(y, u_odo, xi_odo)
            fb += solver.feedback_time
            statuses.append(st)
        self.samples += 1
        costs = [s.cost if st == 0 else np.inf for s, st in zip(self.solvers, statuses,
                                                                strict=True)]
        self.best = int(np.argmin(costs)) if np.isfinite(min(costs)) else 0
        self.status = statuses[self.best]
        self.cost = costs[self.best]
        if len(self.solvers) > 1 and self.samples >= self.keep_until:
            fb += self._refine(statuses)
        best = self.solvers[self.best]
        self.x, self.P = best.x, best.P
        if len(self.solvers) > 1:
            self.P = self._mixture_covariance(costs)
        for solver in self.solvers:
            st = solver.preparation()
            prep += solver.preparation_time
            if solver is best and st:
                self.status = self.status or st
        self._publish(prep, fb, keep_estimate=True)

    def _mixture_covariance(self, costs) -> np.ndarray:
        """Covariance of the hypotheses as a Gaussian sum around the reported (best) one: weights
        exp(-(J_h - J_min) / 2), spread of their estimates (heading wrapped) added to their own
        covariances. While the hypotheses disagree this keeps the covariance honest."""
        c = np.asarray(costs, float)
        w = np.where(np.isfinite(c), np.exp(-0.5 * (c - np.min(c))), 0.0)
        w /= w.sum()
        h = self.problem.heading
        P = np.zeros((self.x.size, self.x.size))
        for wi, solver in zip(w, self.solvers, strict=True):
            if wi < 1e-12:
                continue
            d = solver.x - self.x
            d[h] = wrap_angle(d[h])
            P += wi * (solver.P + np.outer(d, d))
        return 0.5 * (P + P.T)

    def _refine(self, statuses) -> float:
        """Iterate every hypothesis to convergence, restart the best one from turned headings,
        keep the lowest-cost solution as the only solver. Returns the C time spent."""
        spent = 0.0
        costs = []
        for solver, st in zip(self.solvers, statuses, strict=True):
            st = st or solver.iterate(self.refine_iterations, 1e-9)
            spent += solver.feedback_time
            costs.append(solver.cost if st in self._usable else np.inf)
        best = int(np.argmin(costs))
        keep, cost = self.solvers[best], costs[best]
        heading = self.headings[best]
        if self._scratch is not None and self.restarts > 1:
            scratch = self._scratch
            for delta in np.linspace(-np.pi, np.pi, self.restarts, endpoint=False):
                if abs(delta) < 1e-12:
                    continue
                scratch.copy_from(keep)
                scratch.rotate_heading(delta)
                st = scratch.iterate(self.refine_iterations, 1e-9)
                spent += scratch.feedback_time
                c = scratch.cost if st in self._usable else np.inf
                if c < cost - 1e-9:
                    cost = c
                    keep, scratch = scratch, keep
                    heading = heading + delta
            self._scratch = scratch
        self.solvers, self.headings, self.best = [keep], (heading,), 0
        self.status, self.cost = 0, cost
        self.refinements += 1
        return spent

    def _publish(self, prep: float, fb: float, keep_estimate: bool = False) -> None:
        if not keep_estimate:
            best = self.solvers[self.best]
            self.x, self.P = best.x, best.P
        self.last_preparation_s, self.last_feedback_s = prep, fb
        self.last_time_s = prep + fb
