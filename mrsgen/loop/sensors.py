"""What the observing robot's sensors report: range/bearing(/elevation) of each robot and the
odometry of the robots and of itself, with Gaussian noise of the spec's sigmas, seeded.

Each robot's estimator gets the observer's odometry with a noise draw of its own (as if each
robot's measurements came on their own clock), the model of the paper's simulations here."""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..model import RobotModel, wrap_angle
from ..problems.base import measurement_sigmas, odometry_sigmas
from ..spec import Spec


class RobotSensors:
    """One robot's measurement and odometry (its speeds, the observer's as its estimator gets
    them)."""

    def __init__(self, spec: Spec, model: RobotModel, rng: np.random.Generator,
                 measurement_sigma: tuple[float, ...] | None = None):
        x = ca.SX.sym("x", model.nx)
        self._h = ca.Function("h", [x], [model.measure(x)])
        self.measurement_sigma = np.array(measurement_sigma
                                          or measurement_sigmas(spec.sensors, model.kind))
        odo = np.array(odometry_sigmas(spec, model.speeds, model.observer_speeds))
        self.speed_sigma, self.observer_sigma = odo[:model.nu], odo[model.nu:]
        self.model, self.rng = model, rng

    def measure(self, x: np.ndarray) -> np.ndarray:
        y = np.array(self._h(x)).ravel() + self.rng.normal(0.0, self.measurement_sigma)
        for i in self.model.angle_measurements:
            y[i] = wrap_angle(y[i])
        return y

    def odometry(self, u: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (u + self.rng.normal(0.0, self.speed_sigma),
                xi + self.rng.normal(0.0, self.observer_sigma))


class TeamSensors:
    """sample(x (M, nx), u (M, nu), xi) -> y (M, ny), u_odo (M, nu), xi_odo (M, nxi), drawn robot
    by robot (its measurement, then its odometry); without u, xi (the first sample) only y."""

    def __init__(self, spec: Spec, models: list[RobotModel], rng: np.random.Generator,
                 measurement_sigma: tuple[float, ...] | None = None):
        self.robots = [RobotSensors(spec, m, rng, measurement_sigma) for m in models]

    def sample(self, x: np.ndarray, u: np.ndarray | None = None, xi: np.ndarray | None = None):
        ys, us, xis = [], [], []
        for i, robot in enumerate(self.robots):
            ys.append(robot.measure(x[i]))
            if u is not None:
                ui, xii = robot.odometry(u[i], xi)
                us.append(ui)
                xis.append(xii)
        if u is None:
            return np.array(ys), None, None
        return np.array(ys), np.array(us), np.array(xis)
