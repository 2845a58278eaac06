"""cffi bindings of a generated package: numpy in, numpy out.

The C structs stay opaque to Python (allocated by the size the library reports), so the bindings
depend only on the function declarations each header marks between `cffi-begin` and `cffi-end`.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import cffi
import numpy as np

from .codegen import generate, write_package
from .compiler import FAST_FLAGS, build_shared, cache_root
from .problems import package_problems
from .spec import Spec, load_spec

CDEF_BLOCK = re.compile(r"/\* cffi-begin \*/(.*?)/\* cffi-end \*/", re.S)


class SolverError(RuntimeError):
    """A generated solver returned a failure status."""

    def __init__(self, call: str, status: int):
        super().__init__(f"{call} returned status {status}")
        self.status = status


class Statuses:
    """The package's status codes, read from <name>_status.h: `status.NOT_CONVERGED`, ..."""

    def __init__(self, ffi, lib, name: str):
        prefix = f"{name.upper()}_"
        self._codes = {k[len(prefix):]: int(getattr(lib, k)) for k in dir(lib)
                       if k.startswith(prefix) and isinstance(getattr(lib, k), int)}
        self._string = getattr(lib, f"{name}_status_string")
        self._ffi = ffi
        for key, value in self._codes.items():
            setattr(self, key, value)

    def name(self, code: int) -> str:
        return self._ffi.string(self._string(int(code))).decode()

    def __contains__(self, key: str) -> bool:
        return key in self._codes


class Package:
    """A compiled package of one spec, loaded into this process."""

    def __init__(self, spec: Spec, directory: Path, library: Path):
        self.spec, self.directory, self.library = spec, Path(directory), Path(library)
        self.problems = {p.prefix: p for p in package_problems(spec)}
        self.ffi = cffi.FFI()
        decls = []
        for header in sorted(self.directory.glob("*.h")):
            decls += CDEF_BLOCK.findall(header.read_text(encoding="utf-8"))
        self.ffi.cdef("\n".join(decls))
        self.lib = self.ffi.dlopen(str(self.library))
        self.status = Statuses(self.ffi, self.lib, spec.name)

    def ekf(self, robot: str) -> Ekf:
        return Ekf(self, f"{self.spec.name}_{robot}_ekf")

    def mhe(self, robot: str, **options):
        from .runtime_mhe import Mhe

        return Mhe(self, f"{self.spec.name}_{robot}_mhe", **options)

    def nmpc(self, **options):
        from .runtime_nmpc import Nmpc

        return Nmpc(self, f"{self.spec.name}_nmpc", **options)


def build(spec: Spec | str | Path, out_dir: Path | None = None,
          flags: tuple[str, ...] = FAST_FLAGS) -> Package:
    """Generate, compile and load the package of a spec (path or Spec); cached by content."""
    source = "spec"
    if not isinstance(spec, Spec):
        source = str(spec)
        spec = load_spec(spec)
    files = generate(spec, source)
    if out_dir is None:
        digest = hashlib.sha256(repr(sorted(files.items())).encode()).hexdigest()[:24]
        out_dir = cache_root() / "packages" / f"{spec.name}-{digest}"
    out_dir = Path(out_dir)
    if not _same_files(out_dir, files):
        write_package(files, out_dir)
    return Package(spec, out_dir, build_shared(out_dir, spec.name, flags))


def _same_files(directory: Path, files: dict[str, str]) -> bool:
    if not directory.is_dir():
        return False
    present = {p.name for p in directory.iterdir() if p.is_file()}
    if not set(files) <= present:
        return False
    return all((directory / n).read_text(encoding="utf-8") == t for n, t in files.items())


class CSolver:
    """One workspace struct of the package, owned by this object."""

    def __init__(self, package: Package, prefix: str):
        self.package, self.prefix = package, prefix
        self.problem = package.problems[prefix]
        self._ffi, self._lib = package.ffi, package.lib
        size = self._fn("sizeof")()
        self._memory = self._ffi.new("char[]", size)
        self._ws = self._ffi.cast(f"{prefix} *", self._memory)

    def _fn(self, name: str):
        return getattr(self._lib, f"{self.prefix}_{name}")

    def _call(self, name: str, *args) -> int:
        return int(self._fn(name)(self._ws, *args))

    def _checked(self, name: str, *args) -> None:
        status = self._call(name, *args)
        if status != self.package.status.OK:
            raise SolverError(f"{self.prefix}_{name}", status)

    def _vec(self, values, n: int):
        """A C view of a float64 copy of `values` (kept alive by the returned pair)."""
        arr = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
        if arr.size != n:
            raise ValueError(f"{self.prefix}: expected {n} values, got {arr.size}")
        return self._ffi.from_buffer("double[]", arr), arr

    def _out(self, n: int):
        arr = np.zeros(n)
        return self._ffi.from_buffer("double[]", arr), arr


class EstimateAccess:
    """x and P of an estimator whose C `get(ws, x, P)` fills either."""

    @property
    def x(self) -> np.ndarray:
        cx, x = self._out(self.nx)
        self._fn("get")(self._ws, cx, self._ffi.NULL)
        return x

    @property
    def P(self) -> np.ndarray:
        cP, P = self._out(self.nx * self.nx)
        self._fn("get")(self._ws, self._ffi.NULL, cP)
        return P.reshape(self.nx, self.nx)


class RtiTiming:
    """C-measured seconds of the last preparation and feedback of an RTI solver."""

    @property
    def preparation_time(self) -> float:
        return float(self._fn("preparation_time")(self._ws))

    @property
    def feedback_time(self) -> float:
        return float(self._fn("feedback_time")(self._ws))


class Ekf(EstimateAccess, CSolver):
    """The generated EKF of one robot."""

    def __init__(self, package: Package, prefix: str):
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        p = self.problem
        self.nx, self.nu, self.nxi, self.ny = p.nx, p.nu, p.nxi, p.ny

    def set_noise(self, odometry_sigma, measurement_sigma) -> None:
        odo, _a = self._vec(odometry_sigma, self.nu + self.nxi)
        meas, _b = self._vec(measurement_sigma, self.ny)
        self._fn("set_noise")(self._ws, odo, meas)

    def start(self, y) -> None:
        cy, _ = self._vec(y, self.ny)
        self._checked("start", cy)

    def set_state(self, x, P) -> None:
        cx, _a = self._vec(x, self.nx)
        cP, _b = self._vec(P, self.nx * self.nx)
        self._fn("set_state")(self._ws, cx, cP)

    def predict(self, u, xi) -> int:
        cu, _a = self._vec(u, self.nu)
        cxi, _b = self._vec(xi, self.nxi)
        return self._call("predict", cu, cxi)

    def update(self, y) -> int:
        cy, _ = self._vec(y, self.ny)
        return self._call("update", cy)

    @property
    def solve_time(self) -> float:
        return float(self._fn("solve_time")(self._ws))
