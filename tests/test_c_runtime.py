"""Unit tests of the C runtime as C programs: each tests/c/test_*.c instantiates one algorithm of
c_runtime/ with a hand-written toy model and checks it against an independent computation made
in the same program (see the comment at the top of each). Every program is built warning-free
(C99, -Wall -Wextra -pedantic -Werror, -O2) and run; it must exit with 0 after running checks.
When the compiler has AddressSanitizer and UBSan (a trivial probe builds and runs), each program
is built and run once more with them. The builds run in parallel, once per session."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
RUNTIME = ROOT / "c_runtime"
CTESTS = ROOT / "tests" / "c"
CC = shutil.which("cc") or shutil.which("gcc")
STRICT = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror"]
INCLUDES = ["-I", "c_runtime", "-I", "tests/c"]
BUILDS = {
    "plain": ["-O2"],
    "sanitized": ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g", "-O1"],
}
# Linked into every program (an object a program does not use costs nothing).
RUNTIME_SOURCES = ("mrs_status.c", "mrs_timer.c", "mrs_qp.c")
PROGRAMS = sorted(p.name for p in CTESTS.glob("test_*.c"))
RUN_ENV = {"ASAN_OPTIONS": "detect_leaks=0:abort_on_error=0",
           "UBSAN_OPTIONS": "print_stacktrace=1:halt_on_error=1"}
TIMEOUT = 120

pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler")


def _run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=TIMEOUT, **kw)


def _sanitizer_works(out: Path) -> bool:
    """A trivial program builds and runs with the sanitizer flags (runtime libraries present)."""
    src = out / "probe.c"
    src.write_text("#include <math.h>\n#include <stdio.h>\n"
                   "int main(void) { double a[2] = {2.0, 0.0}; a[1] = sqrt(a[0]);\n"
                   "  printf(\"%g\\n\", a[1]); return 0; }\n")
    exe = out / "probe"
    try:
        built = _run([CC, *STRICT, *BUILDS["sanitized"], str(src), "-o", str(exe), "-lm"])
        if built.returncode != 0:
            return False
        return _run([str(exe)], env={**os.environ, **RUN_ENV}).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


def _compile(cmd: list[str]) -> str | None:
    """None on success, else the command and the compiler's output."""
    done = _run(cmd)
    if done.returncode == 0:
        return None
    return f"$ {' '.join(cmd)}\n{done.stdout}{done.stderr}"


def _build_program(name: str, kind: str, objects: list[str], out: Path) -> tuple[Path, str | None]:
    exe = out / f"{Path(name).stem}_{kind}"
    cmd = [CC, *STRICT, *BUILDS[kind], *INCLUDES, f"tests/c/{name}", *objects,
           "-o", str(exe), "-lm"]
    return exe, _compile(cmd)


def _selected_programs(session) -> list[str]:
    """The programs of the collected test_c_program items (all when none is selected)."""
    chosen = {item.callspec.params["program"] for item in session.items
              if getattr(item, "originalname", "") == "test_c_program"
              and "program" in getattr(getattr(item, "callspec", None), "params", {})}
    return [name for name in PROGRAMS if name in chosen] or PROGRAMS


@pytest.fixture(scope="session")
def builds(request, tmp_path_factory) -> dict[tuple[str, str], Future]:
    """(program, build kind) -> future of (executable, compile error or None), for the programs
    selected in this session; the sanitized kind is absent when the sanitizers do not work here."""
    out = tmp_path_factory.mktemp("c_runtime_tests")
    programs = _selected_programs(request.session)
    kinds = ["plain"] + (["sanitized"] if _sanitizer_works(out) else [])
    pool = ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 1))
    # the runtime's sources once per kind, then every program against them
    objects: dict[str, list[str]] = {}
    errors: dict[str, str] = {}
    jobs = {}
    for kind in kinds:
        objects[kind] = []
        for src in RUNTIME_SOURCES:
            obj = out / f"{Path(src).stem}_{kind}.o"
            objects[kind].append(str(obj))
            cmd = [CC, *STRICT, *BUILDS[kind], *INCLUDES, "-c", f"c_runtime/{src}",
                   "-o", str(obj)]
            jobs[(kind, src)] = pool.submit(_compile, cmd)
    for (kind, _src), job in jobs.items():
        error = job.result()
        if error is not None:
            errors[kind] = errors.get(kind, "") + error
    result: dict[tuple[str, str], Future] = {}
    for kind in kinds:
        for name in programs:
            if kind in errors:
                failed: Future = Future()
                failed.set_result((None, errors[kind]))
                result[(name, kind)] = failed
            else:
                result[(name, kind)] = pool.submit(_build_program, name, kind, objects[kind], out)
    yield result
    pool.shutdown(wait=True)


def _check_run(exe: Path, kind: str) -> None:
    done = _run([str(exe)], env={**os.environ, **RUN_ENV})
    output = done.stdout + done.stderr
    assert done.returncode == 0, f"{exe.name} ({kind} build) exited {done.returncode}:\n{output}"
    ran = re.search(r"(\d+) checks, (\d+) failed", done.stdout)
    assert ran, f"{exe.name} ({kind} build) printed no tally:\n{output}"
    assert int(ran.group(1)) > 0 and int(ran.group(2)) == 0, output


def test_programs_found():
    assert {"test_linalg.c", "test_ekf.c", "test_mhe.c", "test_condense.c",
            "test_estimator.c", "test_example.c", "test_node.c"} <= set(PROGRAMS)


@pytest.mark.parametrize("program", PROGRAMS)
def test_c_program(program: str, builds):
    """Build warning-free and run; then the same with the sanitizers (when they work here)."""
    assert (program, "plain") in builds
    for kind in BUILDS:
        if (program, kind) not in builds:
            continue  # no sanitizer runtime here: only that build is skipped
        exe, error = builds[(program, kind)].result()
        assert error is None, f"{program} ({kind} build) does not compile:\n{error}"
        _check_run(exe, kind)
