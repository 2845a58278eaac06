"""The package's footprint on each target: the code (text + rodata) and the RAM (data + bss) of
its library with one station's workspace, the memory a robot's computer must give it.

The library is built by the package's own Makefile (`make TARGET=... lib`, the flags a user
gets), the workspace is a tiny object holding one `<name>_station`, and the sections are read
with the target's `size -A`. Every object of the library counts (all a robot program may call);
libm and the compiler's runtime (the Cortex-M4F's software doubles) come on top. A target whose
tools are missing is reported as null, with what to install. A measurement is kept in the cache
(mrsgen.codegen.cache_root()) under the hash of the library's sources, the Makefile, the
compiler's version and the flags: the same code on the same compiler is measured once.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import tempfile
from pathlib import Path
from typing import Any, cast

from ..codegen import cache_root, generate, write_package
from ..codegen.compiler import CompileError, build_target
from ..codegen.targets import DEFAULT_CFLAGS, TARGETS, Target, compile_flags, missing_tools
from ..spec import Spec

CODE_SECTIONS = (".text", ".rodata")
RAM_SECTIONS = (".data", ".bss")
STATION_OBJECT = """#include "{name}_station.h"
{name}_station {name}_footprint_station;   /* one station's workspace, in .bss */
"""


def section_sizes(size_tool: str, *paths: Path) -> dict[str, int]:
    """Bytes per section name, summed over the objects (archives: every member)."""
    out = subprocess.run([size_tool, "-A", *map(str, paths)], capture_output=True, text=True,
                         check=True).stdout
    sizes: dict[str, int] = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            sizes[parts[0]] = sizes.get(parts[0], 0) + int(parts[1])
    return sizes


def _summed(sizes: dict[str, int], prefixes: tuple[str, ...]) -> int:
    return sum(v for k, v in sizes.items()
               if any(k == p or k.startswith(p + ".") for p in prefixes))


def measure(package_dir: Path, t: Target, name: str) -> dict[str, Any]:
    """{"code_bytes", "ram_bytes"} of the package in package_dir on target t; both None, with
    "missing" saying what to install, when its tools are not here."""
    missing = missing_tools(t)
    if missing:
        return {"code_bytes": None, "ram_bytes": None, "missing": missing}
    cached = cache_root() / "footprint" / f"{_key(package_dir, t)}.json"
    if cached.is_file():
        return cast(dict[str, Any], json.loads(cached.read_text(encoding="utf-8")))
    result = _measure(package_dir, t, name)
    cached.parent.mkdir(parents=True, exist_ok=True)
    cached.write_text(json.dumps(result), encoding="utf-8")
    return result


def _key(package_dir: Path, t: Target) -> str:
    """What the measurement depends on: the library's sources, the Makefile, the compiler."""
    version = subprocess.run([t.cc, "--version"], capture_output=True, text=True).stdout
    h = hashlib.sha256(" ".join((t.name, version.split("\n")[0], *DEFAULT_CFLAGS,
                                 *compile_flags(t))).encode())
    for path in sorted(package_dir.iterdir()):
        if path.suffix in (".c", ".h", ".inc") and path.name != "main.c" or path.name == "Makefile":
            h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:24]


def _measure(package_dir: Path, t: Target, name: str) -> dict[str, Any]:
    build_target(package_dir, t, "lib")
    prefix = "" if t.name == "host" else f"build/{t.name}/"
    station = package_dir / f"{prefix}{name}_footprint_station.o"
    (package_dir / "footprint_station.c").write_text(STATION_OBJECT.format(name=name))
    cmd = [t.cc, *DEFAULT_CFLAGS, *compile_flags(t), "-I", str(package_dir), "-c",
           str(package_dir / "footprint_station.c"), "-o", str(station)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise CompileError(f"{t.cc} failed on the station object:\n{result.stderr.strip()}")
    sizes = section_sizes(t.size_tool, package_dir / f"{prefix}lib{name}.a", station)
    return {"code_bytes": _summed(sizes, CODE_SECTIONS), "ram_bytes": _summed(sizes, RAM_SECTIONS)}


def footprint(spec: Spec, source: str | Path = "spec",
              targets: tuple[str, ...] = tuple(TARGETS)) -> dict[str, dict[str, Any]]:
    """{TARGET: {"code_bytes", "ram_bytes"}} of the spec's package, built in a scratch copy."""
    with tempfile.TemporaryDirectory(prefix="mrsgen-footprint-") as tmp:
        package_dir = Path(tmp) / spec.name
        write_package(generate(spec, str(source)), package_dir)
        return {name: measure(package_dir, TARGETS[name], spec.name) for name in targets}
