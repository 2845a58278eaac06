"""One workspace of a generated solver, owned by a Python object: the C struct stays opaque
(allocated by the size the library reports), numpy in, numpy out."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


class SolverError(RuntimeError):
    """A generated solver returned a failure status where the caller needs success."""

    def __init__(self, call: str, status: int, name: str = ""):
        super().__init__(f"{call} returned status {status}" + (f" ({name})" if name else ""))
        self.status = status


class CSolver:
    """One workspace struct of the package (its prefix names the C type and calls)."""

    def __init__(self, package, prefix: str, inside: tuple | None = None):
        """inside: (owner, pointer) of a workspace that lives in another one (a station's
        NMPC, say): this object is then a view and allocates nothing."""
        self.package, self.prefix = package, prefix
        self.problem = package.problems[prefix]
        self.status_codes = package.status
        self._ffi, self._lib = package.ffi, package.lib
        if inside is None:
            size = self._fn("sizeof")()
            self._memory = self._ffi.new("char[]", size)
            self._ws = self._ffi.cast(f"{prefix} *", self._memory)
        else:
            self._memory, self._ws = inside

    def _fn(self, name: str):
        return getattr(self._lib, f"{self.prefix}_{name}")

    def _call(self, name: str, *args) -> int:
        return int(self._fn(name)(self._ws, *args))

    def _checked(self, name: str, *args) -> None:
        status = self._call(name, *args)
        if status != self.status_codes.OK:
            raise SolverError(f"{self.prefix}_{name}", status, self.status_codes.name(status))

    def _vec(self, values, n: int):
        """A C view of a float64 copy of `values` (kept alive by the returned pair)."""
        arr = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
        if arr.size != n:
            raise ValueError(f"{self.prefix}: expected {n} values, got {arr.size}")
        return self._ffi.from_buffer("double[]", arr), arr

    def _optional(self, values, n: int):
        """A C view of `values`, or NULL for None."""
        return (self._ffi.NULL, None) if values is None else self._vec(values, n)

    def _out(self, n: int):
        arr = np.zeros(n)
        return self._ffi.from_buffer("double[]", arr), arr

    def copy_from(self, other: CSolver) -> None:
        """This workspace becomes a copy of other's (same solver; the structs hold no pointers)."""
        if other.prefix != self.prefix:
            raise ValueError(f"cannot copy {other.prefix} into {self.prefix}")
        self._ffi.memmove(self._ws, other._ws, self._fn("sizeof")())


class EstimatorCalls:
    """What the calls of every robot estimator (EKF, MHE, a robot's estimator) share: x and P
    (C `get(ws, x, P)` fills either), the noise it assumes, the start from a measurement.
    Needs nx, nu, nxi, ny."""

    def set_noise(self, odometry_sigma: ArrayLike, measurement_sigma: ArrayLike) -> int:
        """The noise it assumes from now on (odometry: the robot's speeds, then the observer's)."""
        odo, _a = self._vec(odometry_sigma, self.nu + self.nxi)
        meas, _b = self._vec(measurement_sigma, self.ny)
        return self._call("set_noise", odo, meas)

    def start(self, y: ArrayLike) -> int:
        """Starts the estimate from one measurement y (eq. 14: the heading is not measured)."""
        cy, _ = self._vec(y, self.ny)
        return self._call("start", cy)

    def _measurement(self, y):
        """A C view of y, or NULL for None (no measurement this sample)."""
        return (self._ffi.NULL, None) if y is None else self._vec(y, self.ny)

    @property
    def x(self) -> np.ndarray:
        """The estimate (nx)."""
        cx, x = self._out(self.nx)
        self._fn("get")(self._ws, cx, self._ffi.NULL)
        return x

    @property
    def P(self) -> np.ndarray:
        """Its covariance (nx, nx)."""
        cP, P = self._out(self.nx * self.nx)
        self._fn("get")(self._ws, self._ffi.NULL, cP)
        return P.reshape(self.nx, self.nx)


class DataCounts:
    """What the MHE and the EKF count since init: measurements refused by the gate, samples with
    held odometry, and calls that gave the estimate up and started again from the measurement."""

    @property
    def gated(self) -> int:
        """Since init: measurements the innovation gate refused."""
        return int(self._fn("gated")(self._ws))

    @property
    def held(self) -> int:
        """Since init: samples whose missing odometry was held."""
        return int(self._fn("held")(self._ws))

    @property
    def reacquired(self) -> int:
        """Since init: calls that gave the estimate up and started it again from y."""
        return int(self._fn("reacquired")(self._ws))


class RtiTiming:
    """C-measured seconds of the last preparation and feedback of an RTI solver."""

    @property
    def preparation_time(self) -> float:
        """Seconds of the last preparation (measured inside C)."""
        return float(self._fn("preparation_time")(self._ws))

    @property
    def feedback_time(self) -> float:
        """Seconds of the last feedback (measured inside C)."""
        return float(self._fn("feedback_time")(self._ws))
