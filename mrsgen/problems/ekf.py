"""The EKF of one observed robot: discrete model, its Jacobians, the measurement and eq. 14."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca

from ..model import RobotModel
from ..spec import Spec
from . import CFunction, measurement_sigmas, odometry_sigmas


@dataclass(frozen=True)
class EkfProblem:
    template: ClassVar[str] = "ekf"
    prefix: str
    robot: str
    states: tuple[str, ...]
    speeds: tuple[str, ...]
    observer_speeds: tuple[str, ...]
    measurements: tuple[str, ...]
    nx: int
    nu: int
    nxi: int
    ny: int
    angle_rows: tuple[int, ...]
    odometry_sigma: tuple[float, ...]
    measurement_sigma: tuple[float, ...]
    initial_sigma: tuple[float, ...]
    functions: tuple[CFunction, ...]

    @property
    def nw(self) -> int:
        return self.nu + self.nxi

    @property
    def angle_mask(self) -> tuple[int, ...]:
        return tuple(int(i in self.angle_rows) for i in range(self.ny))


def initial_sigmas(spec: Spec, model: RobotModel) -> tuple[float, ...]:
    init = spec.estimator.initial
    return tuple(init.heading_sigma if s == "phi" else init.position_sigma for s in model.states)


def ekf_problem(spec: Spec, model: RobotModel) -> EkfProblem:
    prefix = f"{spec.name}_{model.name}_ekf"
    x, u, xi = model.symbols()
    y = ca.SX.sym("y", model.ny)
    xn = model.discrete(x, u, xi)
    h = model.measure(x)
    step = ca.Function("step", [x, u, xi],
                       [xn, ca.jacobian(xn, x), ca.jacobian(xn, ca.vertcat(u, xi))])
    measure = ca.Function("measure", [x], [h, ca.jacobian(h, x)])
    guess = ca.Function("initial_guess", [y], [model.initial_guess(y)])
    return EkfProblem(
        prefix=prefix,
        robot=model.name,
        states=model.states, speeds=model.speeds,
        observer_speeds=model.observer_speeds, measurements=model.measurements,
        nx=model.nx, nu=model.nu, nxi=model.nxi, ny=model.ny,
        angle_rows=model.angle_measurements,
        odometry_sigma=odometry_sigmas(spec, model.speeds, model.observer_speeds),
        measurement_sigma=measurement_sigmas(spec.sensors, model.kind),
        initial_sigma=initial_sigmas(spec, model),
        functions=(
            CFunction(f"{prefix}_step", step, ("x", "u", "xi"), ("xn", "F", "G")),
            CFunction(f"{prefix}_measure", measure, ("x",), ("h", "H")),
            CFunction(f"{prefix}_initial_guess", guess, ("y",), ("x",)),
        ),
    )
