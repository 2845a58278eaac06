"""Faults a real link and real sensors have, injected into what the station is given, seeded:
per sample and robot at random (gross measurement errors, missing measurements, missing
odometry) and as one episode of a run (a gap in a robot's odometry, a gap in every robot's
measurements, a burst of biased ranges), the cases a station must survive without steering
robots into each other (issue 18).

The faults draw from streams of their own (the run's seed, then FAULT_STREAM; the episodes each
a sub-stream): with no fault a run is exactly the clean one, the same seed gives the same
faults, and adding one kind of fault does not move the others."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..model import RobotModel, team_models, wrap_angle
from ..spec import Spec

#: an outlier's range error (m) and angle error (rad): uniform in these, of random sign
OUTLIER_RANGE_M = (0.5, 3.0)
OUTLIER_ANGLE_RAD = (0.3, 1.5)
#: an outlier or a bias never makes a range shorter than this (a range sensor reports
#: positive ranges)
MIN_RANGE_M = 0.05
#: a bias burst's size (m): uniform in this (a multipath bias of a few metres), of random sign
BIAS_BURST_M = (2.0, 5.0)
FAULT_STREAM = 0xFA17
#: the sub-streams of the episodes (the two gaps share one: they start together)
GAP_STREAM, BURST_STREAM = 1, 2
#: the counted faults (per robot and sample) and the episodes (at most one of each a run)
COUNTED = ("outliers", "dropouts", "odometry_dropouts")
EPISODES = ("odometry_gap", "measurement_gap", "bias_burst")
#: the CLI's name of each fault
OPTIONS = {name: "--" + name.replace("_", "-") for name in COUNTED + EPISODES}


class FaultError(ValueError):
    """A fault that cannot be injected (a bad value, or one that does not fit the run); names
    the CLI option (`option`) and says what was expected (`message`)."""

    def __init__(self, name: str, message: str):
        self.option, self.message = OPTIONS[name], message
        super().__init__(f"{self.option}: {message}")


def fault_keys() -> tuple[str, ...]:
    """The faults counted per sample (summed over runs by a study)."""
    return COUNTED


@dataclass(frozen=True)
class Faults:
    """What is injected. Per robot and sample, probabilities in [0, 1]: `outliers` (one
    component of the measurement replaced by a gross error: the range 0.5-3 m or an angle
    0.3-1.5 rad off), `dropouts` (the measurement missing), `odometry_dropouts` (the robot's
    odometry missing).

    Episodes, each at most once a run, after the start-up (`startup_samples`: the MHE's window
    filled with its heading hypotheses, then a window more, so that a gap tests the running
    estimator, not its start), at a seeded sample k0 uniform among those where the episode
    ends before the run's last sample:
    - `odometry_gap` (s, >= 0; 0: none): one robot's odometry (`odometry_valid` 0) missing on
      ceil(S / dt) samples from k0; the robot uniform among the observed ones. One robot: each
      robot's odometry is its own (its encoders, its link), so it fails robot by robot (issue
      18, case 1: Problem S, R3's odometry missing).
    - `measurement_gap` (s, >= 0): every robot's measurement (`y_valid` 0) missing on ceil(S /
      dt) samples from k0. Every robot: the measurements all come from the observing robot's
      one sensor (case 3: no measurements at all, y NULL). Given with an odometry gap, both
      start at the same k0 (drawn to fit the longer): the odometry gap's robot then has no
      data at all, the mixed-team case.
    - `bias_burst` (readings, >= 0): N consecutive range readings of one robot off by the same
      amount, uniform in BIAS_BURST_M m, of random sign (a multipath bias, case 2: 20 ranges
      5 m too long); robot, amount, sign and k0 seeded (a stream of their own). A negative
      bias that would make the burst's first range shorter than the bias's size is made
      positive, and no reading falls below MIN_RANGE_M. The readings stay marked valid: the
      station is not told, its gate must notice.

    Their samples are counted in results.json "faults": `odometry_gap` {robot, start_s,
    samples}, `measurement_gap` {robots, start_s, samples}, `bias_burst` {robot, start_s,
    samples, bias_m} (null: not injected)."""

    outliers: float = 0.0
    dropouts: float = 0.0
    odometry_dropouts: float = 0.0
    odometry_gap: float = 0.0
    measurement_gap: float = 0.0
    bias_burst: int = 0

    def __post_init__(self) -> None:
        for name in COUNTED:
            p = getattr(self, name)
            if not (isinstance(p, (int, float)) and 0.0 <= p <= 1.0):   # NaN fails too
                raise FaultError(name, f"expected a probability in [0, 1], found {p!r}")
        for name in ("odometry_gap", "measurement_gap"):
            s = getattr(self, name)
            if not (isinstance(s, (int, float)) and math.isfinite(s) and s >= 0.0):
                raise FaultError(name, f"expected a finite number of seconds >= 0, found {s!r}")
        n = self.bias_burst
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise FaultError("bias_burst", f"expected a whole number of readings >= 0, found "
                             f"{n!r}")

    @property
    def random(self) -> bool:
        """Any fault drawn per robot and sample."""
        return any(getattr(self, name) for name in COUNTED)

    @property
    def any(self) -> bool:
        """Whether anything is injected at all."""
        return bool(self.random or self.odometry_gap or self.measurement_gap or self.bias_burst)

    def options(self) -> dict[str, Any]:
        """The faults by name, as a report lists them."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def startup_samples(spec: Spec) -> int:
    """The first sample an episode may start at: the MHE's window filled with its heading
    hypotheses (estimator.hypotheses_samples, default horizon + 1), then a window more (the same
    for either estimator, so that both see the same faults)."""
    e = spec.estimator
    return (e.hypotheses_samples or e.horizon + 1) + e.horizon


def gap_samples(seconds: float, dt: float) -> int:
    """A gap's samples: ceil(S / dt), at least S seconds (0 for none)."""
    return math.ceil(seconds / dt - 1e-9) if seconds > 0 else 0


def check_faults(faults: Faults, spec: Spec) -> None:
    """Raise FaultError where an episode does not fit the spec's run after its start-up, or a
    bias burst finds a robot without a range measurement."""
    first, steps, dt = startup_samples(spec), spec.steps, spec.dt
    room = steps - first   # samples an episode may take (it ends before the last sample)
    for name in ("odometry_gap", "measurement_gap"):
        n = gap_samples(getattr(faults, name), dt)
        if n and n > room:
            raise FaultError(name, f"expected at most {max(room, 0) * dt:g} s (a gap starts "
                             f"after the start-up, {first * dt:g} s, and ends before the run's "
                             f"end, {steps * dt:g} s), found {getattr(faults, name):g}")
    if faults.bias_burst and faults.bias_burst > room:
        raise FaultError("bias_burst", f"expected at most {max(room, 0)} readings (a burst "
                         f"starts after the start-up, sample {first}, and ends before the "
                         f"run's last sample, {steps}), found {faults.bias_burst}")
    if faults.bias_burst:
        without = [m.name for m in team_models(spec) if "r" not in m.measurements]
        if without:
            raise FaultError("bias_burst", "expected every robot to measure a range, found "
                             f"none for {', '.join(without)}")


@dataclass(frozen=True)
class Episode:
    """One episode of a run: samples start .. start + samples - 1; robot None: every robot;
    bias_m: a burst's drawn bias (m)."""

    name: str
    start: int
    samples: int
    robot: int | None = None
    bias_m: float = 0.0

    def covers(self, k: int) -> bool:
        """Whether sample k is in the episode."""
        return self.start <= k < self.start + self.samples


class FaultInjector:
    """apply(y (M, ny)) at samples k = 0, 1, ... in turn -> (y with outliers and biases,
    y_valid (M,), odometry_valid (M,)); counts what it did (`counts`, `records()`). Episodes
    need the spec (their start-up and the run's length)."""

    def __init__(self, faults: Faults, models: list[RobotModel], seed: int | tuple[int, ...],
                 spec: Spec | None = None):
        self.faults, self.models = faults, models
        seeds = (seed,) if isinstance(seed, int) else tuple(seed)
        self.rng = np.random.default_rng([*seeds, FAULT_STREAM])
        self.counts = dict.fromkeys(COUNTED, 0)
        self.episodes: dict[str, Episode] = {}
        self.applied = dict.fromkeys(EPISODES, 0)
        self._k = 0
        if faults.odometry_gap or faults.measurement_gap or faults.bias_burst:
            if spec is None:
                raise ValueError("FaultInjector: episodes (gaps, bursts) need the spec")
            check_faults(faults, spec)
            self.dt = spec.dt
            self._draw_episodes(faults, spec, seeds)

    def _draw_episodes(self, faults: Faults, spec: Spec, seeds: tuple[int, ...]) -> None:
        M, first, steps = len(self.models), startup_samples(spec), spec.steps
        gaps = {name: gap_samples(getattr(faults, name), spec.dt)
                for name in ("odometry_gap", "measurement_gap")}
        if any(gaps.values()):
            rng = np.random.default_rng([*seeds, FAULT_STREAM, GAP_STREAM])
            k0 = int(rng.integers(first, steps - max(gaps.values()) + 1))
            robot = int(rng.integers(M))
            if gaps["odometry_gap"]:
                self.episodes["odometry_gap"] = Episode("odometry_gap", k0,
                                                        gaps["odometry_gap"], robot)
            if gaps["measurement_gap"]:
                self.episodes["measurement_gap"] = Episode("measurement_gap", k0,
                                                           gaps["measurement_gap"])
        n = int(faults.bias_burst)
        if n:
            rng = np.random.default_rng([*seeds, FAULT_STREAM, BURST_STREAM])
            k0 = int(rng.integers(first, steps - n + 1))
            robot = int(rng.integers(M))
            size = float(rng.uniform(*BIAS_BURST_M))
            sign = 1.0 if rng.random() < 0.5 else -1.0
            self.episodes["bias_burst"] = Episode("bias_burst", k0, n, robot, sign * size)
            self._bias = sign * size

    def apply(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The next sample's measurements y (M, ny) with its faults: (y, y_valid (M,),
        odometry_valid (M,))."""
        k = self._k
        self._k += 1
        M = len(self.models)
        y = np.array(y, dtype=float)
        if not self.faults.any:
            return y, np.ones(M, dtype=bool), np.ones(M, dtype=bool)
        y_valid, odometry_valid = np.ones(M, dtype=bool), np.ones(M, dtype=bool)
        if self.faults.random:
            y, y_valid, odometry_valid = self._random(y)
        for name, e in self.episodes.items():
            if not e.covers(k):
                continue
            self.applied[name] += 1
            if name == "odometry_gap":
                odometry_valid[e.robot] = False
            elif name == "measurement_gap":
                y_valid[:] = False
            else:
                assert e.robot is not None   # a bias burst is drawn with its robot
                y[e.robot] = self._biased(self.models[e.robot], y[e.robot], k == e.start)
        return y, y_valid, odometry_valid

    def _random(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        M, f = len(self.models), self.faults
        outlier = self.rng.random(M) < f.outliers
        y_valid = self.rng.random(M) >= f.dropouts
        odometry_valid = self.rng.random(M) >= f.odometry_dropouts
        for i in np.flatnonzero(outlier):
            y[i] = self._gross_error(self.models[i], y[i])
        self.counts["outliers"] += int(np.sum(outlier & y_valid))
        self.counts["dropouts"] += int(np.sum(~y_valid))
        self.counts["odometry_dropouts"] += int(np.sum(~odometry_valid))
        return y, y_valid, odometry_valid

    def _biased(self, model: RobotModel, y: np.ndarray, first: bool) -> np.ndarray:
        """The range of y off by the burst's bias (made positive at its first reading when a
        negative one would take the range under the bias's size)."""
        j = model.measurements.index("r")
        if first and self._bias < 0 and y[j] + self._bias < -self._bias:
            self._bias = -self._bias
        y = y.copy()
        y[j] = max(y[j] + self._bias, MIN_RANGE_M)
        return y

    def records(self) -> dict[str, Any]:
        """results.json's entries of the episodes: per name {robot (or robots), start_s,
        samples (those applied), bias_m}; None where none was injected."""
        out: dict[str, Any] = dict.fromkeys(EPISODES)
        for name, e in self.episodes.items():
            if not self.applied[name]:
                continue
            where = ({"robots": [m.name for m in self.models]} if e.robot is None
                     else {"robot": self.models[e.robot].name})
            out[name] = {**where, "start_s": round(e.start * self.dt, 9),
                         "samples": self.applied[name]}
            if name == "bias_burst":
                out[name]["bias_m"] = self._bias
        return out

    def _gross_error(self, model: RobotModel, y: np.ndarray) -> np.ndarray:
        """One component of y off by a gross error: the range by 0.5-3 m or an angle by
        0.3-1.5 rad."""
        j = int(self.rng.integers(model.ny))
        sign = 1.0 if self.rng.random() < 0.5 else -1.0
        y = y.copy()
        if j in model.angle_measurements:
            y[j] = wrap_angle(y[j] + sign * self.rng.uniform(*OUTLIER_ANGLE_RAD))
        else:
            error = self.rng.uniform(*OUTLIER_RANGE_M)
            y[j] = y[j] + error if sign > 0 or y[j] - error < MIN_RANGE_M else y[j] - error
        return y
