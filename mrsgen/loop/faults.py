"""Faults a real link and real sensors have, injected into what the station is given: gross
measurement errors (outliers), missing measurements and missing odometry, seeded.

The faults draw from a stream of their own (the run's seed, then "faults"): with every
probability 0 a run is exactly the clean one, and the same seed gives the same faults."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..model import RobotModel, wrap_angle

#: an outlier's range error (m) and angle error (rad): uniform in these, of random sign
OUTLIER_RANGE_M = (0.5, 3.0)
OUTLIER_ANGLE_RAD = (0.3, 1.5)
#: an outlier never makes a range shorter than this (a range sensor reports positive ranges)
MIN_RANGE_M = 0.05
FAULT_STREAM = 0xFA17


def fault_keys() -> tuple[str, ...]:
    return tuple(f.name for f in fields(Faults))


@dataclass(frozen=True)
class Faults:
    """Per robot and sample: the probability of an outlier, of a missing measurement and of
    missing odometry."""

    outliers: float = 0.0
    dropouts: float = 0.0
    odometry_dropouts: float = 0.0

    @property
    def any(self) -> bool:
        return bool(self.outliers or self.dropouts or self.odometry_dropouts)


class FaultInjector:
    """apply(y (M, ny)) -> (y with outliers, y_valid (M,), odometry_valid (M,)); counts what it
    did in `counts`."""

    def __init__(self, faults: Faults, models: list[RobotModel], seed: int | tuple[int, ...]):
        self.faults, self.models = faults, models
        seeds = (seed,) if isinstance(seed, int) else tuple(seed)
        self.rng = np.random.default_rng([*seeds, FAULT_STREAM])
        self.counts = dict.fromkeys(fault_keys(), 0)

    def apply(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        M = len(self.models)
        y = np.array(y, dtype=float)
        if not self.faults.any:
            return y, np.ones(M, dtype=bool), np.ones(M, dtype=bool)
        f = self.faults
        outlier = self.rng.random(M) < f.outliers
        y_valid = self.rng.random(M) >= f.dropouts
        odometry_valid = self.rng.random(M) >= f.odometry_dropouts
        for i in np.flatnonzero(outlier):
            y[i] = self._gross_error(self.models[i], y[i])
        self.counts["outliers"] += int(np.sum(outlier & y_valid))
        self.counts["dropouts"] += int(np.sum(~y_valid))
        self.counts["odometry_dropouts"] += int(np.sum(~odometry_valid))
        return y, y_valid, odometry_valid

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
