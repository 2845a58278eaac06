"""Open-loop runs of a team for studies of the estimators: every robot drives its reference
speeds from a given start (the observer its speeds), and the sensors report it, seeded."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import RobotModel
from ..spec import Spec
from .plant import TeamPlant
from .sensors import TeamSensors


@dataclass(frozen=True)
class TeamTrajectory:
    """Truth x (steps+1, M, nx), measurements y (steps+1, M, ny), and the odometry over each
    sample, row k applied from k to k+1: u_odo (steps, M, nu), xi_odo (steps, nxi)."""

    x: np.ndarray
    y: np.ndarray
    u_odo: np.ndarray
    xi_odo: np.ndarray

    def robot(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Robot i's x, y, u_odo and the observer's xi_odo."""
        return self.x[:, i], self.y[:, i], self.u_odo[:, i], self.xi_odo


def open_loop(spec: Spec, models: list[RobotModel], x0: np.ndarray, rng: np.random.Generator,
              measurement_sigma: tuple[float, ...] | None = None,
              steps: int | None = None) -> TeamTrajectory:
    steps = spec.steps if steps is None else steps
    plant = TeamPlant(models, "model")
    sensors = TeamSensors(spec, models, rng, measurement_sigma)
    M = len(models)
    xs = np.zeros((steps + 1, M, models[0].nx))
    xs[0] = x0
    u_odo = np.zeros((steps, M, models[0].nu))
    xi_odo = np.zeros((steps, models[0].nxi))
    for k in range(steps):
        t = k * spec.dt
        u = np.array([np.asarray(m.reference(t)[1]).ravel() for m in models])
        xi = np.asarray(models[0].observer_speed_function(t)).ravel()
        xs[k + 1] = plant.step(xs[k], u, xi)
        u_odo[k], xi_odo[k] = sensors.odometry(u, xi)
    ys = np.array([sensors.measure(xs[k]) for k in range(steps + 1)])
    return TeamTrajectory(xs, ys, u_odo, xi_odo)
