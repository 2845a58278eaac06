"""What the observing robot's sensors report: range/bearing(/elevation) of each robot and the
odometry of the robots and of itself, with Gaussian noise of the spec's sigmas, seeded.

Each robot's estimator gets the observer's odometry with a noise draw of its own (as if each
robot's measurements came on their own clock), the model of the paper's simulations here.

The noise of a sample is drawn robot by robot: its measurement's (ny), then, from the second
sample on, its speeds' (nu) and the observer's speeds' (nxi). `draw` gives a sample's noise on
its own, `apply` what the sensors report with it: the generated example program (main.c) does
the same arithmetic, so that with the noise recorded (`mrsgen.loop.noise`) it runs this loop.
"""

from __future__ import annotations

import math
from typing import cast, overload

import casadi as ca
import numpy as np

from ..model import RobotModel, pad_rows, team_layout
from ..problems.base import measurement_sigmas, odometry_sigmas
from ..spec import Spec

#: one sample's team arrays: measurements (M, ny), speeds (M, nu), the observer's (M, nxi)
Drawn = tuple[np.ndarray, np.ndarray, np.ndarray]

#: as mrs_linalg.h's MRS_WRAP_TURNS_MAX: up to this many turns a wrap subtracts whole turns
WRAP_TURNS_MAX = 8


def wrap_turns(angle: float) -> float:
    """An angle into (-pi, pi] by whole turns: the C runtime's mrs_wrap_turns (mrs_linalg.h,
    which the example program's sensors call) operation for operation, so that the two agree to
    the bit; numpy's arctan2(sin, cos) is not glibc's."""
    a = float(angle)
    if not math.isfinite(a):
        return a
    if abs(a) > WRAP_TURNS_MAX * 2.0 * math.pi:   # mrs_wrap_angle
        a = math.fmod(a + math.pi, 2.0 * math.pi)
        return (a + 2.0 * math.pi if a <= 0.0 else a) - math.pi
    while a > math.pi:
        a -= 2.0 * math.pi
    while a <= -math.pi:
        a += 2.0 * math.pi
    return a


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

    def measurement_noise(self) -> np.ndarray:
        """One measurement's noise (the robot's sigmas)."""
        return self.rng.normal(0.0, self.measurement_sigma)

    def odometry_noise(self) -> tuple[np.ndarray, np.ndarray]:
        """One sample's odometry noise: the robot's speeds', the observer's."""
        return self.rng.normal(0.0, self.speed_sigma), self.rng.normal(0.0, self.observer_sigma)

    def measure(self, x: np.ndarray, noise: np.ndarray | None = None) -> np.ndarray:
        """h(x) plus the noise (drawn now when not given), angles wrapped by whole turns."""
        noise = self.measurement_noise() if noise is None else noise
        y = cast(np.ndarray, np.array(self._h(x)).ravel() + noise)
        for i in self.model.angle_measurements:
            y[i] = wrap_turns(y[i])
        return y

    def odometry(self, u: np.ndarray, xi: np.ndarray,
                 noise: tuple[np.ndarray, np.ndarray] | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
        """The speeds u and xi as the odometry reports them (noise drawn now when not given)."""
        n_u, n_xi = self.odometry_noise() if noise is None else noise
        return u + n_u, xi + n_xi


class TeamSensors:
    """sample(x (M, nx), u (M, nu), xi) -> y (M, ny), u_odo (M, nu), xi_odo (M, nxi), drawn robot
    by robot (its measurement, then its odometry); without u, xi (the first sample) only y.
    Team arrays as model.TeamLayout: states in the team's space, a robot's own speeds and
    measurements first in its row. The noise of the last sample is kept in `last_noise` (y, u,
    xi; zero odometry noise at the first sample)."""

    def __init__(self, spec: Spec, models: list[RobotModel], rng: np.random.Generator,
                 measurement_sigma: tuple[float, ...] | None = None):
        self.robots = [RobotSensors(spec, m, rng, measurement_sigma) for m in models]
        self.layout = team_layout(models)
        self.last_noise: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def draw(self, odometry: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One sample's noise in the order sample() draws it: (M, ny), (M, nu), (M, nxi); the
        odometry's zero (and not drawn) when `odometry` is False (the first sample)."""
        ny, nu, nxi = [], [], []
        for robot in self.robots:
            ny.append(robot.measurement_noise())
            if odometry:
                a, b = robot.odometry_noise()
            else:
                a, b = np.zeros(robot.model.nu), np.zeros(robot.model.nxi)
            nu.append(a)
            nxi.append(b)
        lay = self.layout
        return pad_rows(ny, lay.ny_max), pad_rows(nu, lay.nu_max), np.array(nxi)

    @overload
    def apply(self, noise: Drawn, x: np.ndarray, u: None = None,
              xi: np.ndarray | None = None) -> tuple[np.ndarray, None, None]: ...
    @overload
    def apply(self, noise: Drawn, x: np.ndarray, u: np.ndarray,
              xi: np.ndarray | None = None) -> Drawn: ...
    def apply(self, noise: Drawn, x: np.ndarray, u: np.ndarray | None = None,
              xi: np.ndarray | None = None) -> Drawn | tuple[np.ndarray, None, None]:
        """What the sensors report of the team x (and of the speeds u, xi applied over the last
        sample) with a sample's noise."""
        ny, nu, nxi = noise
        lay = self.layout
        y = pad_rows([r.measure(lay.own(i, x[i]), ny[i][:r.model.ny])
                     for i, r in enumerate(self.robots)], lay.ny_max)
        if u is None:
            return y, None, None
        assert xi is not None   # speeds applied: the observer's too
        odo = [r.odometry(u[i][:r.model.nu], xi, (nu[i][:r.model.nu], nxi[i]))
               for i, r in enumerate(self.robots)]
        return y, pad_rows([o[0] for o in odo], lay.nu_max), np.array([o[1] for o in odo])

    @overload
    def sample(self, x: np.ndarray, u: None = None,
               xi: np.ndarray | None = None) -> tuple[np.ndarray, None, None]: ...
    @overload
    def sample(self, x: np.ndarray, u: np.ndarray, xi: np.ndarray | None = None) -> Drawn: ...
    def sample(self, x: np.ndarray, u: np.ndarray | None = None,
               xi: np.ndarray | None = None) -> Drawn | tuple[np.ndarray, None, None]:
        """One sample's readings (and the speeds' odometry once u is given), its noise kept."""
        self.last_noise = self.draw(odometry=u is not None)
        return self.apply(self.last_noise, x, u, xi)
