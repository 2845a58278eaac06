"""The generated EKF of one robot from Python."""

from __future__ import annotations

from .csolver import CSolver, EstimatorCalls


class Ekf(EstimatorCalls, CSolver):
    """The generated EKF of one robot (one workspace)."""

    def __init__(self, package, prefix: str):
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        p = self.problem
        self.nx, self.nu, self.nxi, self.ny = p.nx, p.nu, p.nxi, p.ny

    def set_state(self, x, P) -> None:
        cx, _a = self._vec(x, self.nx)
        cP, _b = self._vec(P, self.nx * self.nx)
        self._fn("set_state")(self._ws, cx, cP)

    def predict(self, u, xi) -> int:
        cu, _a = self._vec(u, self.nu)
        cxi, _b = self._vec(xi, self.nxi)
        return self._call("predict", cu, cxi)

    def update(self, y) -> int:
        cy, _ = self._vec(y, self.ny)
        return self._call("update", cy)

    @property
    def solve_time(self) -> float:
        return float(self._fn("solve_time")(self._ws))
