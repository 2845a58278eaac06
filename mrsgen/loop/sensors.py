"""What the observing robot's sensors report: range/bearing(/elevation) of each robot and the
odometry of the robots and of itself, with Gaussian noise of the spec's sigmas, seeded."""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..model import RobotModel, wrap_angle
from ..problems.base import measurement_sigmas, odometry_sigmas
from ..spec import Spec


class TeamSensors:
    """measure(x (M, nx)) -> y (M, ny); odometry(u (M, nu), xi) -> (M, nu), (nxi,). One observer
    has one odometry: its speeds are measured once per sample, for every robot's estimator."""

    def __init__(self, spec: Spec, models: list[RobotModel], rng: np.random.Generator,
                 measurement_sigma: tuple[float, ...] | None = None):
        self.models, self.rng = models, rng
        self._h = []
        for m in models:
            x = ca.SX.sym("x", m.nx)
            self._h.append(ca.Function("h", [x], [m.measure(x)]))
        m0 = models[0]
        self.measurement_sigma = np.array(measurement_sigma
                                          or measurement_sigmas(spec.sensors, m0.kind))
        self.speed_sigma = [np.array(odometry_sigmas(spec, m.speeds, m.observer_speeds))[:m.nu]
                            for m in models]
        self.observer_sigma = np.array(
            odometry_sigmas(spec, m0.speeds, m0.observer_speeds))[m0.nu:]
        self._angles = [m.angle_measurements for m in models]

    def measure(self, x: np.ndarray) -> np.ndarray:
        ys = []
        for i, h in enumerate(self._h):
            y = np.array(h(x[i])).ravel() + self.rng.normal(0.0, self.measurement_sigma)
            for a in self._angles[i]:
                y[a] = wrap_angle(y[a])
            ys.append(y)
        return np.array(ys)

    def odometry(self, u: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u_odo = np.array([u[i] + self.rng.normal(0.0, s) for i, s in enumerate(self.speed_sigma)])
        return u_odo, xi + self.rng.normal(0.0, self.observer_sigma)
