"""The generated EKF of one robot from Python."""

from __future__ import annotations

from numpy.typing import ArrayLike

from .csolver import CSolver, DataCounts, EstimatorCalls, SolverPackage


class Ekf(EstimatorCalls, DataCounts, CSolver):
    """The generated EKF of one robot (one workspace)."""

    def __init__(self, package: SolverPackage, prefix: str) -> None:
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        p = self.problem
        self.nx, self.nu, self.nxi, self.ny = p.nx, p.nu, p.nxi, p.ny

    def set_state(self, x: ArrayLike, P: ArrayLike) -> int:
        """The estimate x (nx) and its covariance P (nx, nx), checked against the boxes."""
        cx, _a = self._vec(x, self.nx)
        cP, _b = self._vec(P, self.nx * self.nx)
        return self._call("set_state", cx, cP)

    def predict(self, u: ArrayLike, xi: ArrayLike) -> int:
        """u or xi None: missing odometry (held, see the header)."""
        cu, _a = self._optional(u, self.nu)
        cxi, _b = self._optional(xi, self.nxi)
        return self._call("predict", cu, cxi)

    def update(self, y: ArrayLike | None) -> int:
        """y None: no measurement this sample."""
        cy, _ = self._measurement(y)
        return self._call("update", cy)

    @property
    def solve_time(self) -> float:
        """Seconds of the last predict or update past its argument checks (measured inside C)."""
        return float(self._fn("solve_time")(self._ws))
