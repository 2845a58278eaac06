"""What every solver IR shares: CasADi functions to emit, a robot's estimator dimensions and
noise, the estimators' weight rules."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


@dataclass(frozen=True)
class CFunction:
    """A CasADi function that becomes one static C function of the solver's functions header."""

    c_name: str
    function: ca.Function
    args: tuple[str, ...]
    results: tuple[str, ...]


@dataclass(frozen=True)
class RobotEstimator:
    """What every estimator of one robot has: names, dimensions, which measurements are angles
    and the noise the spec gives (odometry: the robot's speeds, then the observer's)."""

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

    @property
    def nw(self) -> int:
        return self.nu + self.nxi

    @property
    def angle_mask(self) -> tuple[int, ...]:
        return tuple(int(i in self.angle_rows) for i in range(self.ny))


def robot_estimator_fields(spec, model, prefix: str) -> dict:
    """The RobotEstimator fields of one robot's model, for a solver's constructor."""
    init = spec.estimator.initial
    return dict(
        prefix=prefix, robot=model.name, states=model.states, speeds=model.speeds,
        observer_speeds=model.observer_speeds, measurements=model.measurements,
        nx=model.nx, nu=model.nu, nxi=model.nxi, ny=model.ny,
        angle_rows=model.angle_measurements,
        odometry_sigma=odometry_sigmas(spec, model.speeds, model.observer_speeds),
        measurement_sigma=measurement_sigmas(spec.sensors, model.kind),
        initial_sigma=tuple(init.heading_sigma if s == "phi" else init.position_sigma
                            for s in model.states),
    )


def estimator_weights(spec, sigmas: tuple[float, ...], explicit: list[float] | None) -> tuple:
    """LSQ weights from noise: inverse variance (statistically consistent), the paper's inverse
    sigma, or the explicit numbers of the spec."""
    rule = spec.estimator.weights
    if rule == "explicit":
        return tuple(float(w) for w in explicit)
    power = 2 if rule == "inverse_variance" else 1
    return tuple(1.0 / s**power for s in sigmas)


def measurement_sigmas(sensors, kind: str) -> tuple[float, ...]:
    """Range, bearing (and elevation) standard deviations of a sensor set or noise case."""
    sig = (sensors.range_sigma, sensors.bearing_sigma)
    return sig + ((sensors.elevation_sigma,) if kind == "aerial" else ())


def odometry_sigmas(spec, robot_speeds: tuple[str, ...],
                    observer_speeds: tuple[str, ...]) -> tuple[float, ...]:
    """Odometry standard deviations: the observed robot's speeds, then the observer's."""
    s = spec.sensors
    return (tuple(s.odometry_sigma[n] for n in robot_speeds)
            + tuple(s.observer_odometry_sigma[n] for n in observer_speeds))
