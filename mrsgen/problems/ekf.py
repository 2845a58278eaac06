"""The EKF of one observed robot: discrete model, its Jacobians, the measurement and eq. 14."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca

from ..model import RobotModel
from ..spec import Spec
from .base import CFunction, RobotEstimator, robot_estimator_fields


@dataclass(frozen=True)
class EkfProblem(RobotEstimator):
    template: ClassVar[str] = "ekf"
    functions: tuple[CFunction, ...] = ()


def ekf_problem(spec: Spec, model: RobotModel) -> EkfProblem:
    """The EKF IR of one robot: its CasADi functions and the data its header needs."""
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
        **robot_estimator_fields(spec, model, prefix),
        functions=(
            CFunction("ekf_step", step, ("x", "u", "xi"), ("xn", "F", "G")),
            CFunction("ekf_measure", measure, ("x",), ("h", "H")),
            CFunction("ekf_initial_guess", guess, ("y",), ("x",)),
        ),
    )
