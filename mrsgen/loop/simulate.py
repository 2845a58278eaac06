"""Algorithm 1 in simulation: the plant and the sensors in Python, everything a robot would run
(the estimators, the margins, the NMPC and its policy) in the generated station, through cffi.

Each sample k: the sensors measure the true team (and the odometry of the last sample), the
station's step gives the commands, its preparation readies the next sample, the plant moves the
robots. With estimator "truth" the station is given the true states (no covariance margins).
Everything is seeded.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..model import initial_team_state, team_layout, team_models
from ..spec import Spec
from .faults import FaultInjector, Faults
from .noise import Noise, write_noise
from .plant import TeamPlant
from .sensors import TeamSensors
from .station_record import (
    StationRecord,
    data_counts,
    plans_by_robot,
    station_counts,
    still_samples,
)

if TYPE_CHECKING:
    from ..runtime.package import Package

ESTIMATORS = ("truth", "ekf", "mhe")
CONTROLLERS = ("nmpc", "reference")


@dataclass
class Log:
    """Everything a run produced, per step k = 0..steps (arrays indexed [k, robot, ...])."""

    spec: Spec
    estimator: str
    controller: str
    plant: str
    t: np.ndarray
    x_true: np.ndarray
    x_est: np.ndarray
    P_est: np.ndarray
    x_ref: np.ndarray
    u: np.ndarray
    timing_s: dict[str, np.ndarray] = field(default_factory=dict)
    estimator_status: np.ndarray | None = None
    controller_status: np.ndarray | None = None
    controller_failures: int = 0
    controller_relaxations: int = 0
    #: failed estimator calls (a robot waiting for its first measurement has not failed)
    estimator_failures: int = 0
    controller_replans: int = 0
    #: robots' plans replaced by a turn in place (facing away from their path)
    turn_restarts: int = 0
    #: samples whose NMPC feedback the budget's cap ended, and the longest run of them
    capped_samples: int = 0
    longest_capped_run: int = 0
    #: samples with some robot held still (degraded: the data could not locate it), and per robot
    degraded_samples: int = 0
    still_samples: dict[str, Any] = field(default_factory=dict)
    #: what the station was given per sample: y (steps+1, M, ny), u_odometry (steps+1, M, nu),
    #: xi_odometry (steps+1, M, nxi); zero odometry at the first sample (the estimators start);
    #: y_valid, odometry_valid (steps+1, M)
    inputs: dict[str, np.ndarray] = field(default_factory=dict)
    #: the faults injected (the counts outliers, dropouts, odometry_dropouts; the episodes
    #: odometry_gap, measurement_gap, bias_burst or None: loop.faults.Faults) and, per robot,
    #: what the estimators gated, held and reacquired (started again from a measurement)
    faults: dict[str, Any] = field(default_factory=dict)
    #: the sensors' noise of every sample (None with the true states): what
    #: simulate(record_noise=...) writes for the example program's --noise
    noise: Noise | None = None
    #: the NMPC's plan of every sample after its feedback: (steps, M, N + 1, nx), stage j at
    #: t_k + j dt (a recording's nav_msgs/Path)
    plans: np.ndarray | None = None


def simulate(spec: Spec, package: Package, *, estimator: str = "mhe", controller: str = "nmpc",
             seed: int = 0, x0: np.ndarray | None = None,
             measurement_sigma: tuple[float, ...] | None = None, plant: str = "model",
             faults: Faults | None = None, progress: bool = False,
             record_noise: str | Path | None = None) -> Log:
    """Run Algorithm 1 for spec.steps samples with the package's station (with `faults`
    injected into its inputs); `record_noise`: write the sensors' noise there (mrsgen.loop.noise's
    file: `./<name>_example --noise FILE` runs this loop in C on it, with plant "model" and
    without faults: the example program has neither the exact plant nor fault injection)."""
    from tqdm import tqdm

    models = team_models(spec)
    layout = team_layout(models)
    M, nx, nu, ny = len(models), layout.nx, layout.nu_max, layout.ny_max
    rng = np.random.default_rng(seed)
    sensors = TeamSensors(spec, models, rng, measurement_sigma)
    injector = FaultInjector(faults or Faults(), models, seed, spec)
    team = TeamPlant(models, plant)
    xi_fn = models[0].observer_speed_function
    truth = estimator == "truth"
    if record_noise is not None and truth:
        raise ValueError("record_noise: with the true states the sensors draw no noise")
    if truth and faults is not None and faults.any:
        raise ValueError("faults: with the true states there are no sensors to fault")
    station = package.station(estimate="external" if truth else estimator, control=controller)
    steps, dt = spec.steps, spec.dt
    x = initial_team_state(spec) if x0 is None else np.array(x0, dtype=float)
    t = np.arange(steps + 1) * dt
    record = StationRecord(steps, M, nx, nu, spec.controller.horizon)
    x_true, x_ref = np.zeros((steps + 1, M, nx)), np.zeros((steps + 1, M, nx))
    u_odo, xi_odo = np.zeros((M, nu)), np.zeros((M, models[0].nxi))
    u: np.ndarray | None
    xi_prev: np.ndarray | None
    u, xi_prev = np.zeros((M, nu)), None
    inputs = {"y": np.zeros((steps + 1, M, ny)),
              "u_odometry": np.zeros((steps + 1, M, nu)),
              "xi_odometry": np.zeros((steps + 1, M, models[0].nxi)),
              "y_valid": np.ones((steps + 1, M), dtype=bool),
              "odometry_valid": np.ones((steps + 1, M), dtype=bool)}
    drawn: list[Any] = []   # each sample's noise (not drawn with true states)
    for k in tqdm(range(steps + 1), disable=not progress, desc=spec.name, unit="step"):
        xi = np.array(xi_fn(t[k])).ravel()
        if not truth:
            if k == 0:
                y, _, _ = sensors.sample(x)
            else:
                assert u is not None   # the last sample's commands (only the last has none)
                y, u_odo, xi_odo = sensors.sample(x, u, xi_prev)
            drawn.append(sensors.last_noise)
            y, y_valid, odo_valid = injector.apply(y)
            inputs["y"][k], inputs["u_odometry"][k], inputs["xi_odometry"][k] = y, u_odo, xi_odo
            inputs["y_valid"][k], inputs["odometry_valid"][k] = y_valid, odo_valid
        if truth:
            u = station.step_with_states(t[k], x) if k < steps else None
        elif k < steps:
            u = station.step(t[k], y, y_valid, u_odo, xi_odo, odometry_valid=odo_valid)
        else:  # the last sample is only estimated
            u = None
            station.estimate(y, y_valid, u_odo, xi_odo, odometry_valid=odo_valid)
        record.stepped(k, station, u, x if truth else None)
        x_true[k] = x
        x_ref[k] = np.array([layout.lift(i, np.array(m.reference(t[k])[0]).ravel())
                             for i, m in enumerate(models)])
        if k == steps:
            break
        record.prepare(k, station, estimated=not truth)
        assert u is not None
        x = team.step(x, u, xi)
        xi_prev = xi
    log = Log(spec, estimator, controller, plant, t, x_true=x_true, x_est=record.x_est,
              P_est=record.P_est, x_ref=x_ref, u=record.u, timing_s=record.timing_s,
              estimator_status=record.estimator_status,
              controller_status=record.controller_status, inputs=inputs,
              plans=plans_by_robot(record.plans, M))
    for key, value in station_counts(station).items():
        setattr(log, key, value)
    names = [m.name for m in models]
    log.still_samples = still_samples(station, names)
    log.faults = {**injector.counts, **injector.records()}
    if drawn:
        log.noise = Noise(*(np.array([d[j] for d in drawn]) for j in range(3)))
        if record_noise is not None:
            write_noise(record_noise, spec, log.noise)
    if not truth:
        log.faults.update(data_counts(station, names))
    return log
