"""Open-loop runs for studies of the estimators: a robot drives its reference speeds from a given
start (the observer its speeds), and the sensors report it, seeded (as the paper's Sec. 4.1)."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..model import RobotModel, pad_rows
from ..problems.base import odometry_sigmas
from ..spec import Spec
from .plant import plant_step_function


@dataclass(frozen=True)
class Trajectory:
    """One robot's run: truth (steps+1, nx), measurements (steps+1, ny), and the odometry over
    each sample (steps, nu) and (steps, nxi): row k is applied from k to k+1."""

    x: np.ndarray
    y: np.ndarray
    u_odo: np.ndarray
    xi_odo: np.ndarray


def open_loop(spec: Spec, model: RobotModel, x0: np.ndarray, rng: np.random.Generator,
              measurement_sigma: tuple[float, ...], steps: int | None = None) -> Trajectory:
    """The truth with the reference speeds, then the odometry of every sample, then every
    measurement."""
    steps = spec.steps if steps is None else steps
    f = plant_step_function(model, "model")
    xs_ = ca.SX.sym("x", model.nx)
    h = ca.Function("h", [xs_], [model.measure(xs_)])
    odo_sig = np.array(odometry_sigmas(spec, model.speeds, model.observer_speeds))
    u_sig, xi_sig = odo_sig[:model.nu], odo_sig[model.nu:]
    m_sig = np.asarray(measurement_sigma, float)
    xs = np.zeros((steps + 1, model.nx))
    xs[0] = x0
    u_odo = np.zeros((steps, model.nu))
    xi_odo = np.zeros((steps, model.nxi))
    for k in range(steps):
        t = k * spec.dt
        u = np.asarray(model.reference(t)[1]).ravel()
        xi = np.asarray(model.observer_speed_function(t)).ravel()
        xs[k + 1] = np.asarray(f(xs[k], u, xi)).ravel()
        u_odo[k] = u + u_sig * rng.standard_normal(model.nu)
        xi_odo[k] = xi + xi_sig * rng.standard_normal(model.nxi)
    ys = np.zeros((steps + 1, model.ny))
    for k in range(steps + 1):
        ys[k] = np.asarray(h(xs[k])).ravel() + m_sig * rng.standard_normal(model.ny)
    return Trajectory(xs, ys, u_odo, xi_odo)


def team_inputs(trajectories: list[Trajectory], k: int) -> tuple[np.ndarray, ...]:
    """What a station gets at sample k from the robots' runs: y (M, ny), u_odometry (M, nu),
    xi_odometry (M, nxi) of the last sample (zeros at the first); each robot's own first in
    its row, zeros after (model.TeamLayout)."""
    ny = max(t.y.shape[1] for t in trajectories)
    nu = max(t.u_odo.shape[1] for t in trajectories)
    y = pad_rows([t.y[k] for t in trajectories], ny)
    if k == 0:
        return (y, np.zeros((len(trajectories), nu)),
                np.zeros((len(trajectories),) + trajectories[0].xi_odo.shape[1:]))
    return (y, pad_rows([t.u_odo[k - 1] for t in trajectories], nu),
            np.array([t.xi_odo[k - 1] for t in trajectories]))

