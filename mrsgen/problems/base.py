"""What every solver IR shares: CasADi functions to emit, a robot's estimator dimensions and
noise, the estimators' weight rules, the physical boxes the estimators check their inputs against
and the innovation gate's threshold."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import casadi as ca

if TYPE_CHECKING:
    from ..model import RobotModel
    from ..spec import NoiseCase, Sensors, Spec

# A measured robot speed beyond this multiple of the robot's own limit magnitude (per speed,
# max(|lower|, |upper|)) is not odometry but a glitch: the estimators refuse it.
ODOMETRY_SPEED_FACTOR = 10.0
# The observer has no limits in the spec; its odometry is refused beyond what makes consecutive
# measurements unrelated: a linear speed crossing the sensor's range in one sample
# (max_range / dt), an angular speed of more than half a turn a sample (pi / dt).
# The state box: relative positions within this multiple of max_range (the sensor sees no
# farther), the heading (integrated, never wrapped) within HEADING_BOX rad: far beyond any run's
# accumulated turn, it only catches a blown-up estimate.
POSITION_BOX_FACTOR = 2.0
HEADING_BOX = 1e6
# Missing odometry (NULL) is held at the last sample's values (a robot's: the speeds the station
# last commanded it, set_hold) with the sigmas multiplied by this, and a robot's speed at least
# HOLD_LIMIT_SHARE of its limit: what it does without its odometry is not measured, only
# commanded, and a robot tracks its commands within a share of its range.
HOLD_SIGMA_FACTOR = 3.0
HOLD_LIMIT_SHARE = 0.1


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
    min_range: float                       # a range outside [min_range, max_range] is refused
    max_range: float
    speed_box: tuple[float, ...]           # |odometry| above these (robot's, observer's) refused
    state_box: tuple[float, ...]           # |state| above these: refused or diverged
    gate_threshold: float                  # chi2 quantile of the gate (0: no gate)
    hold_sigma_factor: float               # missing odometry: held, sigmas times this
    hold_sigma: tuple[float, ...]          # ... and at least these (robot's speeds; observer 0)

    @property
    def nw(self) -> int:
        """The MHE's process-noise variables: the robot's speeds, then the observer's."""
        return self.nu + self.nxi

    @property
    def angle_mask(self) -> tuple[int, ...]:
        """1 for each measurement that is an angle (its residual is wrapped)."""
        return tuple(int(i in self.angle_rows) for i in range(self.ny))


def robot_estimator_fields(spec: Spec, model: RobotModel, prefix: str) -> dict[str, Any]:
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
        min_range=spec.sensors.min_range,
        max_range=spec.sensors.max_range,
        speed_box=speed_box(spec, model),
        state_box=tuple(HEADING_BOX if s == "phi" else POSITION_BOX_FACTOR * spec.sensors.max_range
                        for s in model.states),
        gate_threshold=gate_threshold(spec.estimator.gate_probability, model.ny),
        hold_sigma_factor=HOLD_SIGMA_FACTOR,
        hold_sigma=hold_sigmas(spec, model),
    )


def hold_sigmas(spec: Spec, model: RobotModel) -> tuple[float, ...]:
    """The least sigma of a held (missing) speed: HOLD_LIMIT_SHARE of the robot's limit
    magnitude; none (0) for the observer's, which has no limits in the spec."""
    robot = next(r for r in spec.observed if r.name == model.name)
    return (tuple(HOLD_LIMIT_SHARE * max(abs(lo), abs(hi))
                  for lo, hi in (robot.limits[n] for n in model.speeds))
            + (0.0,) * model.nxi)


def speed_box(spec: Spec, model: RobotModel) -> tuple[float, ...]:
    """The largest odometry magnitude the estimators accept: the robot's speeds, then the
    observer's (see ODOMETRY_SPEED_FACTOR)."""
    robot = next(r for r in spec.observed if r.name == model.name)
    box = [ODOMETRY_SPEED_FACTOR * max(abs(lo), abs(hi)) for lo, hi in
           (robot.limits[n] for n in model.speeds)]
    for name in model.observer_speeds:
        box.append(math.pi / spec.dt if name.startswith("w") else spec.sensors.max_range / spec.dt)
    return tuple(box)


def gate_threshold(probability: float | None, dof: int) -> float:
    """The innovation gate's threshold on nu' S^-1 nu: the chi-square quantile; 0: no gate."""
    return 0.0 if probability is None else chi2_quantile(probability, dof)


def chi2_cdf(x: float, dof: int) -> float:
    """P(chi2_dof <= x): the regularised lower incomplete gamma P(dof/2, x/2) by its series."""
    if x <= 0.0:
        return 0.0
    a, z = 0.5 * dof, 0.5 * x
    term = total = 1.0 / a
    n = 0
    while abs(term) > 1e-17 * abs(total) and n < 100000:
        n += 1
        term *= z / (a + n)
        total += term
    return min(1.0, math.exp(a * math.log(z) - z - math.lgamma(a)) * total)


def chi2_quantile(probability: float, dof: int) -> float:
    """x with chi2_cdf(x, dof) = probability, by bisection (the cdf is increasing)."""
    lo, hi = 0.0, 1.0
    while chi2_cdf(hi, dof) < probability:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if chi2_cdf(mid, dof) < probability else (lo, mid)
    return 0.5 * (lo + hi)


def estimator_weights(spec: Spec, sigmas: tuple[float, ...],
                      explicit: list[float] | None) -> tuple[float, ...]:
    """LSQ weights from noise: inverse variance (statistically consistent), the paper's inverse
    sigma, or the explicit numbers of the spec."""
    rule = spec.estimator.weights
    if rule == "explicit":
        assert explicit is not None   # the spec refuses explicit weights without the lists
        return tuple(float(w) for w in explicit)
    power = 2 if rule == "inverse_variance" else 1
    return tuple(1.0 / s**power for s in sigmas)


def measurement_sigmas(sensors: Sensors | NoiseCase, kind: str) -> tuple[float, ...]:
    """Range, bearing (and elevation) standard deviations of a sensor set or noise case."""
    sig = (sensors.range_sigma, sensors.bearing_sigma)
    if kind != "aerial":
        return sig
    assert sensors.elevation_sigma is not None   # the spec requires it of aerial teams
    return sig + (sensors.elevation_sigma,)


def odometry_sigmas(spec: Spec, robot_speeds: tuple[str, ...],
                    observer_speeds: tuple[str, ...]) -> tuple[float, ...]:
    """Odometry standard deviations: the observed robot's speeds, then the observer's."""
    s = spec.sensors
    return (tuple(s.odometry_sigma[n] for n in robot_speeds)
            + tuple(s.observer_odometry_sigma[n] for n in observer_speeds))
