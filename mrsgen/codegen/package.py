"""Where a package's files come from and how they are written: the runtime copied with its
prefix renamed, the directory replaced atomically (complete new package or the old one untouched).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

RUNTIME_PREFIX = "mrs_"
RUNTIME_SUFFIXES = (".c", ".h", ".inc")
BOARD_DIR = "board"


def resource_dir(name: str) -> Path:
    """templates/ or c_runtime/: inside the installed package, or at the top of a checkout."""
    package = Path(__file__).resolve().parent.parent
    installed = package / name
    return installed if installed.is_dir() else package.parent / name


def runtime_files(prefix: str) -> dict[str, str]:
    """c_runtime/ with every `mrs_`/`MRS_` renamed to the package prefix, so two packages link."""
    out = {}
    for path in sorted(resource_dir("c_runtime").glob(f"{RUNTIME_PREFIX}*")):
        if path.suffix not in RUNTIME_SUFFIXES:
            continue
        text = path.read_text(encoding="utf-8")
        text = text.replace(RUNTIME_PREFIX, prefix).replace(
            RUNTIME_PREFIX.upper(), prefix.upper())
        out[prefix + path.name[len(RUNTIME_PREFIX):]] = text
    return out


def board_files() -> dict[str, str]:
    """c_runtime/board/ as board/: the bare-metal example's start-up, console and formatting
    (linked into the example program only, never into the library; copied as they are)."""
    return {f"{BOARD_DIR}/{p.name}": p.read_text(encoding="utf-8")
            for p in sorted((resource_dir("c_runtime") / BOARD_DIR).glob("*"))
            if p.suffix in (".c", ".h")}


def write_package(files: dict[str, str], out_dir: Path,
                  before: Callable[[Path], None] | None = None) -> list[Path]:
    """Replace out_dir by exactly these files; a failure leaves the old directory as it was.
    `before(staging_dir)` runs on the complete new package before it takes out_dir's place (a
    build: what it makes moves in with the package, and if it fails nothing moves)."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    try:
        for name, text in sorted(files.items()):
            (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / name).write_text(text, encoding="utf-8")
        if before is not None:
            before(tmp)
        if out_dir.exists():
            old = out_dir.with_name(f".{out_dir.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.replace(out_dir, old)
            os.replace(tmp, out_dir)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return [out_dir / n for n in sorted(files)]
