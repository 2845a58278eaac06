"""A robot's estimator as the station runs it (its MHE with heading hypotheses, or its EKF),
from Python: a thin wrapper of `<spec>_<robot>_estimator`."""

from __future__ import annotations

from numpy.typing import ArrayLike

from .csolver import CSolver, DataCounts, EstimatorCalls, SolverPackage


class Estimator(EstimatorCalls, DataCounts, CSolver):
    """kind: "mhe" or "ekf" (None: the spec's). Noise sigmas given replace the spec's."""

    def __init__(self, package: SolverPackage, robot: str, kind: str | None = None,
                 odometry_sigma: ArrayLike | None = None,
                 measurement_sigma: ArrayLike | None = None) -> None:
        prefix = f"{package.spec.name}_{robot}_estimator"
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        self.robot = robot
        self.nx = self.problem.nx
        mhe = package.problems[self.problem.mhe_prefix]
        self.nu, self.nxi, self.ny = mhe.nu, mhe.nxi, mhe.ny
        if kind is not None:
            self._checked("set_kind", package.modes[f"ESTIMATE_{kind.upper()}"])
        if odometry_sigma is not None or measurement_sigma is not None:
            self.set_noise(mhe.odometry_sigma if odometry_sigma is None else odometry_sigma,
                           mhe.measurement_sigma if measurement_sigma is None
                           else measurement_sigma)

    def feedback(self, y: ArrayLike | None, u: ArrayLike, xi: ArrayLike) -> int:
        """y None: no measurement this sample."""
        cy, _a = self._measurement(y)
        cu, _b = self._vec(u, self.nu)
        cxi, _c = self._vec(xi, self.nxi)
        return self._call("feedback", cy, cu, cxi)

    def preparation(self) -> int:
        """Readies the next sample (off the latency); its status."""
        return self._call("preparation")

    @property
    def status(self) -> int:
        """The status of the last call."""
        return self._call("status")

    @property
    def hypotheses(self) -> int:
        """Heading hypotheses still solved (a restart in work is one)."""
        return self._call("hypotheses")

    @property
    def reductions(self) -> int:
        """Reductions of the hypotheses done."""
        return self._call("reductions")

    @property
    def reduction_iterations(self) -> int:
        """Their Gauss-Newton iterations, in all."""
        return self._call("reduction_iterations")

    @property
    def sample_iterations(self) -> int:
        """The robot's Gauss-Newton iterations beyond the real-time ones since init."""
        return self._call("sample_iterations")

    @property
    def cost(self) -> float:
        """The reported hypothesis' cost."""
        return float(self._fn("cost")(self._ws))

    @property
    def feedback_time(self) -> float:
        """Seconds of the last start or feedback (measured inside C)."""
        return float(self._fn("feedback_time")(self._ws))

    @property
    def preparation_time(self) -> float:
        """Seconds of the last preparation (measured inside C)."""
        return float(self._fn("preparation_time")(self._ws))
