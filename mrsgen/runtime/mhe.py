"""The generated MHE of one robot from Python: one C workspace, its real-time iteration and its
window. The heading hypotheses a robot's estimator runs are C (runtime.estimator)."""

from __future__ import annotations

from typing import Any

from numpy.typing import ArrayLike

from .csolver import CSolver, DataCounts, EstimatorCalls, RtiTiming, SolverPackage


class Mhe(EstimatorCalls, DataCounts, RtiTiming, CSolver):
    """The generated MHE of one robot (one workspace)."""

    def __init__(self, package: SolverPackage, prefix: str,
                 iterations: int | None = None) -> None:
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        p = self.problem
        self.nx, self.nu, self.nxi, self.ny, self.ne = p.nx, p.nu, p.nxi, p.ny, p.ne
        self.nw = p.nw
        if iterations is not None:
            self.set_iterations(iterations)

    # configuration (each returns the C status)
    def set_weights(self, odometry_weight: ArrayLike, measurement_weight: ArrayLike) -> int:
        """The W and V diagonals (robot's speeds then observer's; range, angles)."""
        odo, _a = self._vec(odometry_weight, self.nw)
        meas, _b = self._vec(measurement_weight, self.ny)
        return self._call("set_weights", odo, meas)

    def set_iterations(self, iterations: int) -> int:
        """Gauss-Newton iterations per feedback (1: real-time iteration)."""
        return self._call("set_iterations", int(iterations))

    def set_heading(self, phi: float) -> int:
        """The heading of the whole window and of the prior mean at phi (a hypothesis)."""
        return self._call("set_heading", float(phi))

    def rotate_heading(self, delta: float) -> int:
        """The window's headings turned by delta (another basin), for iterate() to follow."""
        return self._call("rotate_heading", float(delta))

    def set_prior(self, xbar: ArrayLike, P0: ArrayLike) -> int:
        """The arrival cost's prior: mean xbar (nx), covariance P0 (nx, nx)."""
        cx, _a = self._vec(xbar, self.nx)
        cP, _b = self._vec(P0, self.nx * self.nx)
        return self._call("set_prior", cx, cP)

    # the RTI cycle
    def preparation(self) -> int:
        """Readies the next sample (off the latency); its status."""
        return self._call("preparation")

    def feedback(self, y: ArrayLike | None, u: ArrayLike, xi: ArrayLike) -> int:
        """y None: no measurement this sample; u or xi None: missing odometry (held)."""
        cy, _a = self._measurement(y)
        cu, _b = self._optional(u, self.nu)
        cxi, _c = self._optional(xi, self.nxi)
        return self._call("feedback", cy, cu, cxi)

    def iterate(self, max_iter: int = 50, tol: float = 1e-10) -> int:
        """Gauss-Newton on the current window until a step below tol, at most max_iter."""
        return self._call("iterate", int(max_iter), float(tol))

    # results
    def window(self) -> dict[str, Any]:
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
        """The objective at the current iterate."""
        return float(self._fn("cost")(self._ws))

    @property
    def model_cost(self) -> float:
        """The Gauss-Newton model's cost at the last step."""
        return float(self._fn("model_cost")(self._ws))

    @property
    def n(self) -> int:
        """Samples in the window."""
        return int(self._fn("window")(self._ws))

    @property
    def active_bounds(self) -> int:
        """Bounds active in the last solve."""
        return int(self._fn("active_bounds")(self._ws))

    @property
    def last_iterations(self) -> int:
        """Gauss-Newton iterations of the last call."""
        return int(self._fn("last_iterations")(self._ws))
