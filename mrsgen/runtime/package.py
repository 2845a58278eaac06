"""A compiled package of one spec, loaded into this process with cffi (ABI mode).

The bindings read only the declarations each header marks between `cffi-begin` and `cffi-end`:
the calls, with every struct opaque, and the enums (status codes, modes) with their values.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import ItemsView
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import cffi

from ..codegen import build_shared, cache_root, generate, write_package
from ..codegen.compiler import FAST_FLAGS
from ..problems import package_problems
from ..spec import Spec, load_spec
from .ekf import Ekf
from .estimator import Estimator
from .mhe import Mhe
from .nmpc import Nmpc
from .station import Station

CDEF_BLOCK = re.compile(r"/\* cffi-begin \*/(.*?)/\* cffi-end \*/", re.S)
ENUMERATOR = re.compile(r"^\s*([A-Z][A-Z0-9_]*)\s*=", re.M)


class Codes:
    """The enumerators of one runtime header (status codes, modes) by name without the package
    prefix, with their values from the library: `codes.NOT_CONVERGED`, `codes["OK"]`."""

    def __init__(self, lib: Any, header_block: str, prefix: str) -> None:
        self._codes = {name[len(prefix):]: int(getattr(lib, name))
                       for name in ENUMERATOR.findall(header_block)}
        for key, value in self._codes.items():
            setattr(self, key, value)

    if TYPE_CHECKING:
        def __getattr__(self, name: str) -> int: ...   # the enumerators set in __init__

    def __getitem__(self, key: str) -> int:
        return self._codes[key]

    def __contains__(self, key: str) -> bool:
        return key in self._codes

    def items(self) -> ItemsView[str, int]:
        """(name, value) pairs of the enumerators."""
        return self._codes.items()


class Statuses(Codes):
    """The package's status codes (<name>_status.h), with their names."""

    def __init__(self, ffi: cffi.FFI, lib: Any, header_block: str, name: str) -> None:
        super().__init__(lib, header_block, f"{name.upper()}_")
        self._string, self._ffi = getattr(lib, f"{name}_status_string"), ffi
        self._succeeded = getattr(lib, f"{name}_status_succeeded")

    def name(self, code: int) -> str:
        """The library's short English description of a status code."""
        return cast(bytes, self._ffi.string(self._string(int(code)))).decode()

    def succeeded(self, code: int) -> bool:
        """Whether the answer of a call may be used (OK, and the safe CAPPED and DEGRADED): the
        C macro <NAME>_SUCCEEDED, from the library, so Python and C cannot disagree."""
        return bool(self._succeeded(int(code)))


class Package:
    """A compiled package of one spec, loaded into this process."""

    def __init__(self, spec: Spec, directory: Path, library: Path) -> None:
        self.spec, self.directory, self.library = spec, Path(directory), Path(library)
        # the IR of each workspace by prefix (its kind follows from the prefix)
        self.problems: dict[str, Any] = {p.prefix: p for p in package_problems(spec)}
        self.ffi = cffi.FFI()
        blocks = {h.name: CDEF_BLOCK.findall(h.read_text(encoding="utf-8"))
                  for h in sorted(self.directory.glob("*.h"))}
        self.ffi.cdef("\n".join(b for found in blocks.values() for b in found))
        self.lib = self.ffi.dlopen(str(self.library))
        name = spec.name
        self.status = Statuses(self.ffi, self.lib, blocks[f"{name}_status.h"][0], name)
        self.modes = Codes(self.lib, blocks[f"{name}_modes.h"][0], f"{name.upper()}_")

    def ekf(self, robot: str) -> Ekf:
        """Robot's EKF, a workspace of its own."""
        return Ekf(self, f"{self.spec.name}_{robot}_ekf")

    def mhe(self, robot: str, **options: Any) -> Mhe:
        """Robot's MHE, a workspace of its own (options: runtime.mhe.Mhe's)."""
        return Mhe(self, f"{self.spec.name}_{robot}_mhe", **options)

    def estimator(self, robot: str, **options: Any) -> Estimator:
        """Robot's estimator as the station runs it (MHE with hypotheses, or EKF)."""
        return Estimator(self, robot, **options)

    def nmpc(self, **options: Any) -> Nmpc:
        """The team's NMPC, a workspace of its own (options: runtime.nmpc.Nmpc's)."""
        return Nmpc(self, f"{self.spec.name}_nmpc", **options)

    def station(self, **options: Any) -> Station:
        """The team station: every estimator and the NMPC (options: Station's)."""
        return Station(self, **options)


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
        try:
            write_package(files, out_dir)
        except OSError:   # another process wrote the same package in the meantime
            if not _same_files(out_dir, files):
                raise
    return Package(spec, out_dir, build_shared(out_dir, spec.name, flags))


def _same_files(directory: Path, files: dict[str, str]) -> bool:
    if not directory.is_dir():
        return False
    return all((directory / n).is_file() and (directory / n).read_text(encoding="utf-8") == t
               for n, t in files.items())   # names may hold a folder (board/, cmake/)
