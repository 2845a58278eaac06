"""What the generated station reports of a run, sample by sample and at the end: read the same
way by the simulated loop (loop.simulate) and the field's station process (field.station), so
the two records cannot drift apart.

Sample k: after its step (or, at the last sample, its estimate) the commands, the plan, the
estimates and the estimators' statuses; after its prepare the statuses again (the prepare may
change them), the NMPC's status and the C-measured times of the sample.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..runtime.station import Station

#: the station's counters since init, as Log fields (simulate and the field station record them)
COUNTS = ("controller_failures", "estimator_failures", "controller_relaxations",
          "controller_replans", "turn_restarts", "capped_samples", "longest_capped_run",
          "degraded_samples")
#: per robot, what its estimator made of its data (Station.data_counts' order)
DATA_COUNTS = ("gated", "held", "reacquired")


def station_counts(station: Station) -> dict[str, int]:
    """The station's counters since init, by Log field name."""
    return {"controller_failures": station.control_failures,
            "estimator_failures": station.estimator_failures,
            "controller_relaxations": station.nmpc.relaxations,
            "controller_replans": station.replans,
            "turn_restarts": station.turn_restarts,
            "capped_samples": station.capped_samples,
            "longest_capped_run": station.longest_capped_run,
            "degraded_samples": station.degraded_samples}


def still_samples(station: Station, names: list[str]) -> dict[str, int]:
    """Per robot, the samples the station held it still (degraded), since init."""
    return {name: station.still_samples(i) for i, name in enumerate(names)}


def data_counts(station: Station, names: list[str]) -> dict[str, dict[str, int]]:
    """{"gated", "held", "reacquired"}: per robot, its estimator's counts since init."""
    counts = [station.data_counts(i) for i in range(len(names))]
    return {key: {name: c[j] for name, c in zip(names, counts, strict=True)}
            for j, key in enumerate(DATA_COUNTS)}


def plans_by_robot(plans: np.ndarray, robots: int) -> np.ndarray:
    """The NMPC's plans as the station gives them, (steps, N + 1, M nx), per robot: (steps, M,
    N + 1, nx) (the Log's, a recording's nav_msgs/Path)."""
    plans = np.asarray(plans, dtype=float)
    return np.swapaxes(plans.reshape(plans.shape[0], plans.shape[1], robots, -1), 1, 2)


class StationRecord:
    """A run's per-sample record of one station: steps + 1 samples of M robots (team state nx,
    stride nu), the NMPC's horizon N. Arrays indexed [k, robot, ...]."""

    def __init__(self, steps: int, M: int, nx: int, nu: int, horizon: int):
        self.steps, self.M = steps, M
        self.x_est = np.zeros((steps + 1, M, nx))
        self.P_est = np.zeros((steps + 1, M, nx, nx))
        self.u = np.zeros((steps, M, nu))
        self.plans = np.zeros((steps, horizon + 1, M * nx))
        self.estimator_status = np.zeros((steps + 1, M), dtype=int)
        self.controller_status = np.zeros(steps, dtype=int)
        self.timing_s = {name: np.zeros(steps) for name in ("feedback", "preparation", "total")}
        self.timing_s["estimator"] = np.zeros((steps, M))

    def stepped(self, k: int, station: Station, u: np.ndarray | None,
                x_true: np.ndarray | None = None) -> None:
        """After sample k's step (u: its commands; None at the last sample, only estimated).
        x_true: the states the station was given (it estimated nothing)."""
        if u is not None:
            self.u[k] = u
            self.plans[k] = station.nmpc.states
        if x_true is None:
            self.x_est[k], self.P_est[k] = station.estimates()
        else:
            self.x_est[k] = x_true
        self._estimators(k, station)

    def prepare(self, k: int, station: Station, estimated: bool = True) -> None:
        """Sample k's prepare, then what it reports (estimated False: no estimator ran, their
        times are 0)."""
        station.prepare()
        self._estimators(k, station)
        self.controller_status[k] = station.control_status
        self.timing_s["feedback"][k] = station.control_time
        self.timing_s["preparation"][k] = station.nmpc_preparation_time
        self.timing_s["total"][k] = station.step_time + station.prepare_time
        self.timing_s["estimator"][k] = [station.estimator_time(i) if estimated else 0.0
                                         for i in range(self.M)]

    def _estimators(self, k: int, station: Station) -> None:
        self.estimator_status[k] = [station.estimator_status(i) for i in range(self.M)]
