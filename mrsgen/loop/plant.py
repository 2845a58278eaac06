"""The robots as a simulation moves them: the spec's discrete model ("model": the paper's
simulations, solver and plant alike) or the kinematics integrated finely ("exact": RK4, 10
substeps per sample, so that the solvers' model is off by its discretisation error)."""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..model import RobotModel, team_layout

PLANT_SUBSTEPS = 10
PLANTS = ("model", "exact")


def plant_step_function(model: RobotModel, plant: str = "exact") -> ca.Function:
    """x(t + dt) from x(t) under constant speeds."""
    x, u, xi = model.symbols()
    if plant == "model":
        return ca.Function("plant", [x, u, xi], [model.discrete(x, u, xi)])
    h = model.dt / PLANT_SUBSTEPS
    xk = x
    for _ in range(PLANT_SUBSTEPS):
        k1 = model.rate(xk, u, xi)
        k2 = model.rate(xk + h / 2 * k1, u, xi)
        k3 = model.rate(xk + h / 2 * k2, u, xi)
        k4 = model.rate(xk + h * k3, u, xi)
        xk = xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("plant", [x, u, xi], [xk])


class TeamPlant:
    """Every robot's plant, stepped together: x (M, nx) in the team's state space, u (M, nu) each
    robot's own speeds first, xi (nxi)."""

    def __init__(self, models: list[RobotModel], plant: str = "model"):
        self._steps = [plant_step_function(m, plant) for m in models]
        self._models, self._layout = models, team_layout(models)

    def step(self, x: np.ndarray, u: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """The team state one sample later under speeds u (M, nu) and the observer's xi."""
        lay = self._layout
        return np.array([lay.lift(i, np.array(f(lay.own(i, x[i]), u[i][:m.nu], xi)).ravel())
                         for i, (f, m) in enumerate(zip(self._steps, self._models, strict=True))])
