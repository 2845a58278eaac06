"""The team station (Algorithm 1 per sample, in C) from Python: a thin wrapper of
`<spec>_station`. Team arrays are robot-major: y (M, ny), u (M, nu), x (M, nx), P (M, nx, nx)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Generic, TypeVar, cast, overload

import numpy as np
from numpy.typing import ArrayLike

from .csolver import CSolver, SolverPackage
from .nmpc import Nmpc

ESTIMATES = ("mhe", "ekf", "external")
CONTROLS = ("nmpc", "reference")
_T = TypeVar("_T")


class _Getter(Generic[_T]):
    """A read-only attribute of the station: its C getter `<prefix>_<attribute name>(ws)`."""

    def __init__(self, kind: Callable[[Any], _T], doc: str):
        self.kind, self.__doc__ = kind, doc

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    @overload
    def __get__(self, station: None, owner: type | None = None) -> _Getter[_T]: ...
    @overload
    def __get__(self, station: Station, owner: type | None = None) -> _T: ...
    def __get__(self, station: Station | None,
                owner: type | None = None) -> _Getter[_T] | _T:
        return self if station is None else self.kind(station._fn(self.name)(station._ws))


class Station(CSolver):
    """estimate: "mhe", "ekf" or "external" (states given to step_with_states); None: the spec's.
    control: "nmpc" or "reference" (the reference speeds, no feedback)."""

    def __init__(self, package: SolverPackage, estimate: str | None = None,
                 control: str = "nmpc") -> None:
        super().__init__(package, f"{package.spec.name}_station")
        self._fn("init")(self._ws)
        p = self.problem
        self.M, self.nx, self.nu, self.ny, self.nxi = p.M, p.nx, p.nu, p.ny, p.nxi
        self.estimate_kind = estimate or package.spec.estimator.kind
        self.control_kind = control
        if self.estimate_kind not in ESTIMATES or control not in CONTROLS:
            raise ValueError(f"estimate one of {ESTIMATES}, control one of {CONTROLS}")
        modes = package.modes
        self._checked("set_modes", modes[f"ESTIMATE_{self.estimate_kind.upper()}"],
                      modes[f"CONTROL_{control.upper()}"])
        # buffers reused every call
        self._y, self._cy = self._buffer(self.M * self.ny)
        self._valid = self._ffi.new("int[]", self.M)
        self._odo_valid = self._ffi.new("int[]", self.M)
        self._uo, self._cuo = self._buffer(self.M * self.nu)
        self._xo, self._cxo = self._buffer(self.M * self.nxi)
        self._u, self._cu = self._buffer(self.M * self.nu)
        self._x, self._cx = self._buffer(self.M * self.nx)
        self._P, self._cP = self._buffer(self.M * self.nx * self.nx)
        self.nmpc = Nmpc(package, p.nmpc_prefix, inside=(self, self._fn("nmpc")(self._ws)))

    def _buffer(self, n: int) -> tuple[np.ndarray, Any]:
        arr = np.zeros(n)
        return arr, self._ffi.from_buffer("double[]", arr)

    def set_noise(self, robot: int, odometry_sigma: ArrayLike,
                  measurement_sigma: ArrayLike) -> None:
        """Robot's estimators assume this noise (odometry: its speeds, then the observer's)."""
        odo, _a = self._vec(odometry_sigma, self.nu + self.nxi)
        meas, _b = self._vec(measurement_sigma, self.ny)
        self._checked("set_noise", int(robot), odo, meas)

    # --- the lost-robot policy (c_runtime/mrs_station_lost.inc)
    def heard(self, robot: int, t: float) -> None:
        """A message of robot stamped t came (late ones too)."""
        self._checked("heard", int(robot), float(t))

    def observer_odometry(self, t: float, xi: ArrayLike) -> None:
        """The observer's odometry stamped t came: the newest stands in for a missing one
        (step with xi_odometry None)."""
        v, _keep = self._vec(xi, self.nxi)
        self._checked("observer_odometry", float(t), v)

    def set_lost_after(self, samples: int) -> None:
        """A robot unheard for this many samples is lost (0: never)."""
        self._checked("set_lost_after", int(samples))

    def lost(self, robot: int) -> dict[str, Any]:
        """Robot as of the last step: {"lost", "last_heard_s" (None: nothing yet),
        "changed_at_s" (last lost or found), "episodes"}."""
        flag, episodes = self._ffi.new("int *"), self._ffi.new("int *")
        heard, changed = self._ffi.new("double *"), self._ffi.new("double *")
        self._checked("lost", int(robot), flag, heard, changed, episodes)
        return {"lost": bool(flag[0]),
                "last_heard_s": None if np.isnan(heard[0]) else float(heard[0]),
                "changed_at_s": float(changed[0]), "episodes": int(episodes[0])}

    @staticmethod
    def _flags(flags: ArrayLike | None, out: Any, M: int) -> None:
        valid = np.ones(M, dtype=bool) if flags is None else np.asarray(flags, bool)
        for i in range(M):
            out[i] = int(valid[i])

    def _inputs(self, y: ArrayLike, y_valid: ArrayLike | None, u_odometry: ArrayLike,
                xi_odometry: ArrayLike | None, odometry_valid: ArrayLike | None) -> None:
        self._y[:] = np.asarray(y, dtype=float).reshape(-1)
        self._flags(y_valid, self._valid, self.M)
        self._flags(odometry_valid, self._odo_valid, self.M)
        self._uo[:] = np.asarray(u_odometry, dtype=float).reshape(-1)
        if xi_odometry is None:   # the newest given to observer_odometry stands in
            self._xo_arg = self._ffi.NULL
            return
        xi = np.asarray(xi_odometry, dtype=float)
        self._xo[:] = (np.tile(xi, self.M) if xi.size == self.nxi else xi).reshape(-1)
        self._xo_arg = self._cxo

    # --- one sample
    def step(self, t: float, y: ArrayLike, y_valid: ArrayLike | None, u_odometry: ArrayLike,
             xi_odometry: ArrayLike | None, odometry_valid: ArrayLike | None = None
             ) -> np.ndarray:
        """Commands (M, nu) for the measurements y (M, ny; y_valid (M,) or None: all valid) and
        the odometry of the last sample (robots' (M, nu); the observer's (M, nxi) as each
        robot's estimator uses it, or (nxi,) for all; odometry_valid (M,) or None: all valid);
        the status is in `last_status`."""
        self._inputs(y, y_valid, u_odometry, xi_odometry, odometry_valid)
        self.last_status = int(self._fn("step")(self._ws, float(t), self._cy, self._valid,
                                                self._cuo, self._xo_arg, self._odo_valid,
                                                self._cu))
        return cast(np.ndarray, self._u.reshape(self.M, self.nu).copy())

    def step_with_states(self, t: float, x: ArrayLike, P: ArrayLike | None = None) -> np.ndarray:
        """Commands for given states (M, nx) and covariances (M, nx, nx) or None (no margins)."""
        self._x[:] = np.asarray(x, dtype=float).reshape(-1)
        cP = self._ffi.NULL
        if P is not None:
            self._P[:] = np.asarray(P, dtype=float).reshape(-1)
            cP = self._cP
        self.last_status = int(self._fn("step_with_states")(self._ws, float(t), self._cx, cP,
                                                            self._cu))
        return cast(np.ndarray, self._u.reshape(self.M, self.nu).copy())

    def estimate(self, y: ArrayLike, y_valid: ArrayLike | None, u_odometry: ArrayLike,
                 xi_odometry: ArrayLike | None, odometry_valid: ArrayLike | None = None) -> int:
        """Only the estimators' part of a step."""
        self._inputs(y, y_valid, u_odometry, xi_odometry, odometry_valid)
        self.last_status = int(self._fn("estimate")(self._ws, self._cy, self._valid, self._cuo,
                                                    self._xo_arg, self._odo_valid))
        return self.last_status

    def prepare(self) -> int:
        """Readies the next sample (off the latency); its status (OK or the first failing
        part's)."""
        return self._call("prepare")

    # --- results
    def estimates(self) -> tuple[np.ndarray, np.ndarray]:
        """The team's estimate (M, nx) and covariances (M, nx, nx)."""
        self._fn("get_estimate")(self._ws, self._cx, self._cP)
        return (self._x.reshape(self.M, self.nx).copy(),
                self._P.reshape(self.M, self.nx, self.nx).copy())

    @property
    def row_distances(self) -> np.ndarray:
        """The distances the collision rows keep now, margins included."""
        n = len(self.problem.row_a)
        cd, d = self._out(max(n, 1))
        self._fn("get_row_distances")(self._ws, cd)
        return d[:n]

    def estimator_status(self, robot: int) -> int:
        """The status of robot's estimator in the last step (and prepare)."""
        return int(self._fn("estimator_status")(self._ws, int(robot)))

    def reduction_iterations(self, robot: int) -> int:
        """Since init: robot's Gauss-Newton iterations reducing its heading hypotheses."""
        return int(self._fn("reduction_iterations")(self._ws, int(robot)))

    def sample_iterations(self, robot: int) -> int:
        """The robot's Gauss-Newton iterations beyond the real-time ones since init."""
        return int(self._fn("sample_iterations")(self._ws, int(robot)))

    def data_counts(self, robot: int) -> tuple[int, int, int]:
        """(gated, held, reacquired) of robot's estimator since init: refused measurements,
        samples of held odometry, feedbacks that started the estimate again from y."""
        counts = self._ffi.new("int[3]")
        self._checked("data_counts", int(robot), counts, counts + 1, counts + 2)
        return int(counts[0]), int(counts[1]), int(counts[2])

    def estimator_time(self, robot: int) -> float:
        """Seconds of robot's estimator in the last step and prepare (measured inside C)."""
        return float(self._fn("estimator_time")(self._ws, int(robot)))

    control_status = _Getter(int, "The NMPC's status in the last step (CAPPED: a safe answer).")
    prepare_status = _Getter(int, "The last prepare's status.")
    replans = _Getter(int, "Since init: plans restarted on a heading jump.")
    turn_restarts = _Getter(int, "Since init: robots' plans replaced by a turn in place.")
    control_failures = _Getter(int, "Since init: failed NMPC feedbacks (a capped one is not one).")
    estimator_failures = _Getter(int, "Since init: failed estimator calls.")
    capped_samples = _Getter(int, "Since init: samples whose NMPC feedback the budget's cap ended.")
    degraded_samples = _Getter(int, "Since init: samples with some robot held still.")

    def still_samples(self, robot: int) -> int:
        """Samples robot was held still (degraded: its margin beyond max_margin), since init."""
        return int(self._fn("still_samples")(self._ws, int(robot)))

    def held_still(self, robot: int) -> bool:
        """Robot is held still now (degraded)."""
        return bool(self._fn("held_still")(self._ws, int(robot)))

    longest_capped_run = _Getter(int, "Since init: the longest run of capped samples.")
    step_time = _Getter(float, "Seconds of the last step (measured inside C).")
    prepare_time = _Getter(float, "Seconds of the last prepare.")
    control_time = _Getter(float, "Seconds of the NMPC's part of the last step (with a replan).")
    nmpc_preparation_time = _Getter(float, "Seconds of the NMPC's part of the last prepare.")
