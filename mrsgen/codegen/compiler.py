"""The C compilers: a generated package -> the shared library Python loads (the system cc, cached by
a content hash), or its library and example program for a target (its Makefile, cross compilers)."""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from .targets import Target

STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror")
FAST_FLAGS = ("-O3", "-march=native")


class CompileError(RuntimeError):
    """The C compiler refused the generated code (a bug in mrsgen, never in the spec)."""


def compiler() -> str:
    """The C compiler ($CC or cc); a missing one is a CompileError, not a traceback."""
    cc = os.environ.get("CC", "cc")
    if shutil.which(cc) is None:
        raise CompileError(f"no C compiler: '{cc}' is not on PATH (set CC)")
    return cc


def cache_root() -> Path:
    """Where built packages are cached ($MRSGEN_CACHE or ~/.cache/mrsgen)."""
    root = os.environ.get("MRSGEN_CACHE") or Path.home() / ".cache" / "mrsgen"
    return Path(root)


def library_sources(package_dir: Path) -> list[Path]:
    """The package's library sources: every .c but the example program."""
    return sorted(p for p in Path(package_dir).glob("*.c") if p.name != "main.c")


def content_hash(package_dir: Path, flags: tuple[str, ...]) -> str:
    """The cache key of a build: the compiler, the flags and the package's C sources."""
    h = hashlib.sha256()
    h.update(" ".join((compiler(),) + flags).encode())
    for path in sorted(Path(package_dir).iterdir()):
        if path.suffix not in (".c", ".h", ".inc"):
            continue
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:24]


def build_shared(package_dir: Path, name: str, flags: tuple[str, ...] = FAST_FLAGS) -> Path:
    """lib<name>.so of the package, rebuilt only when a source or the flags changed."""
    all_flags = STRICT_FLAGS + flags + ("-fPIC", "-shared")
    target = cache_root() / content_hash(package_dir, all_flags) / f"lib{name}.so"
    if target.exists():
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(suffix=".so", dir=target.parent)
    os.close(fd)
    cmd = [compiler(), *all_flags, "-I", str(package_dir),
           *map(str, library_sources(package_dir)), "-lm", "-o", tmp]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        os.unlink(tmp)
        raise CompileError(f"cc failed on {package_dir}:\n{result.stderr.strip()}")
    os.replace(tmp, target)
    return target


def compile_object(source: Path, out: Path, flags: tuple[str, ...] = ("-O2",)) -> None:
    """One source file with the strict flags, as a user's build would (used by the tests)."""
    cmd = [compiler(), *STRICT_FLAGS, *flags, "-I", str(source.parent), "-c", str(source),
           "-o", str(out)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise CompileError(f"cc failed on {source}:\n{result.stderr.strip()}")


def build_target(package_dir: Path, t: Target, what: str = "all", jobs: int = 2,
                 cflags: tuple[str, ...] | None = None) -> None:
    """`make TARGET=<t> what` in the package: its own Makefile, as a user without Python builds
    (all: the library and the example program; lib: the library alone), with its CFLAGS or
    these (the target's machine flags are added either way)."""
    cmd = ["make", "-s", f"-j{jobs}", f"TARGET={t.name}", what]
    if cflags is not None:
        cmd.append(f"CFLAGS={' '.join(cflags)}")
    result = subprocess.run(cmd, cwd=package_dir, capture_output=True, text=True)
    if result.returncode != 0:
        lines = result.stderr.strip().splitlines() or ["(no message)"]
        first = next((line for line in lines if "error" in line), lines[0])
        raise CompileError(f"make TARGET={t.name} failed: {first}\n{result.stderr.strip()}")
