"""Fuzzing as tests: each target (tests/fuzz/fuzz_<kind>.c) decodes bytes into a hostile call
sequence on one generated solver, asserts no usable status (OK, CAPPED, ...) with a non-finite or
absurd output and recovery on valid data afterwards, under ASan and UBSan. With gcc: a
deterministic random stream of inputs (tests/fuzz/fuzz_driver.c); with clang: libFuzzer for
FUZZ_SECONDS a target (MRSGEN_FUZZ_SECONDS overrides; CI installs clang).

A target is built with -DSOLVER=<prefix> -DSOLVER_UP=<PREFIX> -DRT_UP=<PACKAGE> -include
<prefix>.h (tests/fuzz/fuzz_target.h). A finding: rerun the target on the input (the driver's
FUZZ_DUMP file, libFuzzer's crash-* file) with FUZZ_TRACE=1 for its call sequence."""

from __future__ import annotations

import concurrent.futures
import functools
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import ROOT

FUZZ = ROOT / "tests" / "fuzz"
FUZZ_SECONDS = int(os.environ.get("MRSGEN_FUZZ_SECONDS", "60"))
FUZZ_RUNS = int(os.environ.get("MRSGEN_FUZZ_RUNS", "120"))
FUZZ_SEED = 1
DRIVER_INPUTS = 30
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g", "-O1"]
#: edge coverage without comparison tracing: the solvers' dense loops compare floats at every
#: step, and tracing those made each input about 10 times slower (the decoder needs no magic
#: values: every byte means something)
LIBFUZZER = ["-fsanitize=fuzzer", "-fno-sanitize-coverage=trace-cmp"]
#: (target kind, package, solver): the solver's prefix is <package>_<solver>; paper_experiment
#: is a ground team, paper_sim an aerial one, mixed_team robots each with their own speeds
TARGETS = [
    ("station", "paper_experiment", "station"),
    ("station", "paper_sim", "station"),
    ("mhe", "paper_sim", "R1_mhe"),
    ("ekf", "paper_sim", "R1_ekf"),
    ("nmpc", "paper_experiment", "nmpc"),
    ("nmpc", "mixed_team", "nmpc"),
]
IDS = [f"{kind}-{name}-{solver}" for kind, name, solver in TARGETS]
#: the gcc driver on the teams of one kind (the mixed team's NMPC: libFuzzer's, in the time of
#: the suite)
DRIVER_TARGETS = [t for t in TARGETS if t[1] != "mixed_team"]
DRIVER_IDS = [f"{kind}-{name}-{solver}" for kind, name, solver in DRIVER_TARGETS]


def _sources(package: Path) -> list[Path]:
    return sorted(p for p in package.glob("*.c") if p.name != "main.c")


@functools.cache
def _package_library(cc: str, flags: tuple[str, ...], name: str, out: Path) -> tuple[Path, Path]:
    """generated/<name>/ copied (the tree may change under a run: every target of the session
    sees one version) and compiled once per compiler and flags, in parallel, into a static
    library (a target links only what it calls). Returns (the copy, the library)."""
    tag = hashlib.sha1(" ".join(flags).encode()).hexdigest()[:8]
    build = out / f"{name}-{Path(cc).name}-{tag}"
    package = build / name
    shutil.copytree(ROOT / "generated" / name, package, dirs_exist_ok=True)

    def compile_one(source: Path) -> Path:
        obj = build / f"{source.stem}.o"
        cmd = [cc, "-std=c99", *flags, f"-I{package}", "-c", str(source), "-o", str(obj)]
        result = subprocess.run(cmd, capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        return obj

    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        objects = list(pool.map(compile_one, _sources(package)))
    library = build / f"lib{name}.a"
    result = subprocess.run(["ar", "rcs", str(library), *map(str, objects)], capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr
    return package, library


def _build(cc: str, kind: str, name: str, solver: str, out: Path, flags: list[str],
           extra: list[str], shared: Path) -> Path:
    """The target fuzz_<kind>.c (and the extra sources) for the solver <name>_<solver>, linked
    with the package's library built once a session under shared."""
    package, library = _package_library(cc, tuple(flags), name, shared)
    prefix = f"{name}_{solver}"
    exe = out / f"fuzz_{prefix}"
    cmd = [cc, "-std=c99", *flags, f"-DSOLVER={prefix}", f"-DSOLVER_UP={prefix.upper()}",
           f"-DRT_UP={name.upper()}", "-include", f"{prefix}.h", f"-I{package}", f"-I{FUZZ}",
           str(FUZZ / f"fuzz_{kind}.c"), *extra, str(library), "-lm", "-o", str(exe)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return exe


@pytest.fixture(scope="session")
def shared_build(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz_packages")


@pytest.mark.parametrize(("kind", "name", "solver"), DRIVER_TARGETS, ids=DRIVER_IDS)
def test_random_call_sequences_under_the_sanitizers(tmp_path, shared_build, kind, name, solver):
    """gcc, a fixed seed: the same inputs every run, so a finding reproduces (the failing input
    is left in FUZZ_DUMP: rerun the target on it with FUZZ_TRACE=1 for its call sequence). The
    stream is shared out to a process per core."""
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        pytest.skip("no C compiler")
    exe = _build(cc, kind, name, solver, tmp_path, SANITIZE, [str(FUZZ / "fuzz_driver.c")],
                 shared_build)
    parts = max(1, min(os.cpu_count() or 1, 4))   # the one stream of inputs, shared out
    dumps = [tmp_path / f"input-{part}" for part in range(parts)]
    runs = [subprocess.Popen([str(exe), str(DRIVER_INPUTS), "1", f"{part}/{parts}"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env={**os.environ, "FUZZ_DUMP": str(dumps[part])})
            for part in range(parts)]
    outputs = [run.communicate(timeout=900) for run in runs]
    for run, dump, (_, stderr) in zip(runs, dumps, outputs, strict=True):
        if run.returncode != 0:
            trace = subprocess.run([str(exe), str(dump)], capture_output=True, text=True,
                                   timeout=300, env={**os.environ, "FUZZ_TRACE": "1"})
            pytest.fail(f"{stderr[-3000:]}\ninput {dump}; its calls:\n{trace.stderr[-6000:]}")
    done = sum(int(stdout.split()[0]) for stdout, _ in outputs)
    assert done == DRIVER_INPUTS


@pytest.mark.parametrize(("kind", "name", "solver"), TARGETS, ids=IDS)
def test_libfuzzer_finds_nothing(tmp_path, shared_build, kind, name, solver):
    clang = shutil.which("clang")
    if clang is None:
        pytest.skip("clang not installed (.ci/run installs it)")
    exe = _build(clang, kind, name, solver, tmp_path, [*SANITIZE, *LIBFUZZER], [], shared_build)
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    # -len_control=0: inputs of every length from the start (the decoder caps the calls; short
    # runs reach deep call sequences as the driver's do)
    # -seed, -runs: the same inputs on every machine (a finding reproduces; CI is not flaky);
    # MRSGEN_FUZZ_SECONDS > 0 with MRSGEN_FUZZ_RUNS=0 fuzzes for that long instead
    run = subprocess.run([str(exe), str(corpus), f"-max_total_time={FUZZ_SECONDS}",
                          f"-seed={FUZZ_SEED}", f"-runs={FUZZ_RUNS or -1}",
                          "-rss_limit_mb=1024", "-print_final_stats=1", "-len_control=0",
                          "-max_len=4096", f"-artifact_prefix={tmp_path}/"],
                         capture_output=True, text=True, timeout=FUZZ_SECONDS + 300)
    if run.returncode != 0:
        crashes = sorted(tmp_path.glob("crash-*")) + sorted(tmp_path.glob("timeout-*"))
        calls = ""
        if crashes:
            trace = subprocess.run([str(exe), str(crashes[0])], capture_output=True, text=True,
                                   timeout=300, env={**os.environ, "FUZZ_TRACE": "1"})
            calls = f"\ninput {crashes[0]}; its calls:\n{trace.stderr[-6000:]}"
        pytest.fail(f"{run.stderr[-3000:]}{calls}")
    assert "Done" in run.stderr
