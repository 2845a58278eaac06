"""One workspace of a generated solver, owned by a Python object: the C struct stays opaque
(allocated by the size the library reports), numpy in, numpy out."""

from __future__ import annotations

from collections.abc import ItemsView
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    import cffi

    from ..spec import Spec

#: a C view of an array and the array that keeps it alive (cffi's CData is Any to the checker)
CView = tuple[Any, "np.ndarray | None"]


class StatusCodes(Protocol):
    """What a workspace needs of the package's status codes (runtime.package.Statuses)."""

    def __getattr__(self, name: str) -> int: ...   # OK and the other codes

    def name(self, code: int) -> str: ...

    def succeeded(self, code: int) -> bool: ...


class ModeCodes(Protocol):
    """The package's modes by name (runtime.package.Codes)."""

    def __getitem__(self, key: str) -> int: ...

    def items(self) -> ItemsView[str, int]: ...


class SolverPackage(Protocol):
    """What a workspace needs of its package: runtime.package.Package, named structurally here
    because that module imports this one."""

    @property
    def spec(self) -> Spec: ...
    @property
    def problems(self) -> dict[str, Any]: ...
    @property
    def ffi(self) -> cffi.FFI: ...
    @property
    def lib(self) -> Any: ...
    @property
    def status(self) -> StatusCodes: ...
    @property
    def modes(self) -> ModeCodes: ...


class SolverError(RuntimeError):
    """A generated solver returned a failure status where the caller needs success."""

    def __init__(self, call: str, status: int, name: str = ""):
        super().__init__(f"{call} returned status {status}" + (f" ({name})" if name else ""))
        self.status = status


class CSolver:
    """One workspace struct of the package (its prefix names the C type and calls)."""

    def __init__(self, package: SolverPackage, prefix: str,
                 inside: tuple[Any, Any] | None = None) -> None:
        """inside: (owner, pointer) of a workspace that lives in another one (a station's
        NMPC, say): this object is then a view and allocates nothing."""
        self.package, self.prefix = package, prefix
        # this workspace's IR (problems.*Problem); the subclass knows which kind
        self.problem: Any = package.problems[prefix]
        self.status_codes = package.status
        self._ffi: Any = package.ffi
        self._lib: Any = package.lib
        self._memory: Any
        self._ws: Any
        if inside is None:
            size = self._fn("sizeof")()
            self._memory = self._ffi.new("char[]", size)
            self._ws = self._ffi.cast(f"{prefix} *", self._memory)
        else:
            self._memory, self._ws = inside

    def _fn(self, name: str) -> Any:
        return getattr(self._lib, f"{self.prefix}_{name}")

    def _call(self, name: str, *args: Any) -> int:
        return int(self._fn(name)(self._ws, *args))

    def _checked(self, name: str, *args: Any) -> None:
        status = self._call(name, *args)
        if status != self.status_codes.OK:
            raise SolverError(f"{self.prefix}_{name}", status, self.status_codes.name(status))

    def _vec(self, values: ArrayLike, n: int) -> CView:
        """A C view of a float64 copy of `values` (kept alive by the returned pair)."""
        arr = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
        if arr.size != n:
            raise ValueError(f"{self.prefix}: expected {n} values, got {arr.size}")
        return self._ffi.from_buffer("double[]", arr), arr

    def _optional(self, values: ArrayLike | None, n: int) -> CView:
        """A C view of `values`, or NULL for None."""
        return (self._ffi.NULL, None) if values is None else self._vec(values, n)

    def _out(self, n: int) -> tuple[Any, np.ndarray]:
        arr = np.zeros(n)
        return self._ffi.from_buffer("double[]", arr), arr

    def copy_from(self, other: CSolver) -> None:
        """This workspace becomes a copy of other's (same solver; the structs hold no pointers)."""
        if other.prefix != self.prefix:
            raise ValueError(f"cannot copy {other.prefix} into {self.prefix}")
        self._ffi.memmove(self._ws, other._ws, self._fn("sizeof")())


if TYPE_CHECKING:
    _Workspace = CSolver   # the mixins below are only ever mixed into a CSolver
else:
    _Workspace = object


class EstimatorCalls(_Workspace):
    """What the calls of every robot estimator (EKF, MHE, a robot's estimator) share: x and P
    (C `get(ws, x, P)` fills either), the noise it assumes, the start from a measurement.
    Needs nx, nu, nxi, ny."""

    nx: int
    nu: int
    nxi: int
    ny: int

    def set_noise(self, odometry_sigma: ArrayLike, measurement_sigma: ArrayLike) -> int:
        """The noise it assumes from now on (odometry: the robot's speeds, then the observer's)."""
        odo, _a = self._vec(odometry_sigma, self.nu + self.nxi)
        meas, _b = self._vec(measurement_sigma, self.ny)
        return self._call("set_noise", odo, meas)

    def start(self, y: ArrayLike) -> int:
        """Starts the estimate from one measurement y (eq. 14: the heading is not measured)."""
        cy, _ = self._vec(y, self.ny)
        return self._call("start", cy)

    def _measurement(self, y: ArrayLike | None) -> CView:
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


class DataCounts(_Workspace):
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


class RtiTiming(_Workspace):
    """C-measured seconds of the last preparation and feedback of an RTI solver."""

    @property
    def preparation_time(self) -> float:
        """Seconds of the last preparation (measured inside C)."""
        return float(self._fn("preparation_time")(self._ws))

    @property
    def feedback_time(self) -> float:
        """Seconds of the last feedback (measured inside C)."""
        return float(self._fn("feedback_time")(self._ws))
