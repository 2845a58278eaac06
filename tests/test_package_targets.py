"""The generated package on other machines (issue 20): generated/paper_experiment built by its own
Makefile for 64-bit Arm Linux and the two bare-metal Cortex-M boards with Debian's cross
compilers, run under QEMU. The aarch64 example prints what the host's prints, times aside; the
Cortex-M7 example runs the whole closed loop to its end on QEMU's mps2-an500 with the figures of
the host's run on the same noise (its own seeded generator) to 1e-6, collision-free, counted in
instructions per sample (-icount shift=0); the Cortex-M4F (doubles in software) the same over a
shorter run; a CMake toolchain file builds the board's program too. Skipped, saying what to
install, only where the cross tools are not here (CI installs them: .ci/run)."""

from __future__ import annotations

import math
import re
import shutil
import subprocess

import numpy as np
import pytest
from conftest import ROOT

from mrsgen.codegen.compiler import build_target
from mrsgen.codegen.targets import TARGETS, missing_tools
from mrsgen.spec import load_spec
from mrsgen.study.emulate import run_example

NAME = "paper_experiment"
AGREEMENT = 1e-6
STRICT = ("-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2")
M4F_STEPS = 100   # doubles in software: about 14x the Cortex-M7's instructions a sample


def needs(target: str):
    missing = missing_tools(TARGETS[target], run=True)
    return pytest.mark.skipif(missing is not None, reason=missing or "")


@pytest.fixture(scope="module")
def packages(tmp_path_factory):
    """target -> a copy of generated/paper_experiment built for it (`make TARGET=...`)."""
    built = {}

    def get(target: str):
        if target not in built:
            out = tmp_path_factory.mktemp(target) / NAME
            shutil.copytree(ROOT / "generated" / NAME, out)
            build_target(out, TARGETS[target], cflags=STRICT)   # warning-free for every target
            built[target] = out / TARGETS[target].example(NAME)
        return built[target]

    return get


@pytest.fixture(scope="module")
def host_runs(packages):
    """The host's example, with and without --steps."""
    exe = str(packages("host"))
    runs = {steps: run_example(TARGETS["host"], exe, ("--steps", str(steps)) if steps else ())
            for steps in (None, M4F_STEPS)}
    for run in runs.values():
        assert run.returncode == 0 and run.figures["status"] == "ok", run.output
    return runs


def assert_same_figures(run, host, where: str) -> None:
    got, want = run.figures, host.figures
    assert run.returncode == 0 and got["status"] == "ok", f"{where}:\n{run.output}"
    assert got["samples"] == want["samples"]
    assert set(got["robots"]) == set(want["robots"]) == {"R1", "R2"}
    for robot, values in want["robots"].items():
        np.testing.assert_allclose(got["robots"][robot], values, rtol=0, atol=AGREEMENT,
                                   err_msg=f"{where}: {robot}")
    for key in ("pair", "observer"):
        assert got[key] == pytest.approx(want[key], abs=AGREEMENT), (where, key)
    np.testing.assert_allclose(got["final"], want["final"], rtol=0, atol=AGREEMENT,
                               err_msg=where)
    assert set(got["times_ms"]) == set(want["times_ms"])   # the same table, other times
    spec = load_spec(ROOT / "examples" / f"{NAME}.yaml")
    col = spec.controller.collision
    assert got["pair"] > 2 * col.robot_radius, "collision between robots"
    assert got["observer"] > col.robot_radius + col.observer_radius, "collision with observer"


@needs("aarch64-linux")
def test_aarch64_example_prints_what_the_host_prints_times_aside(packages, host_runs):
    run = run_example(TARGETS["aarch64-linux"], str(packages("aarch64-linux")))
    assert run.returncode == 0, run.output
    assert run.without_times() == host_runs[None].without_times()
    assert "final true states:" in run.output and "status: ok" in run.output


@needs("cortex-m7")
def test_cortex_m7_example_runs_the_closed_loop_to_its_end(packages, host_runs):
    """On QEMU's mps2-an500, -icount shift=0: the whole 65-s loop (650 samples), the host's
    figures, the RAM it used, and its work in instructions per sample."""
    spec = load_spec(ROOT / "examples" / f"{NAME}.yaml")
    run = run_example(TARGETS["cortex-m7"], str(packages("cortex-m7")))
    assert run.command[:3] == ["qemu-system-arm", "-M", "mps2-an500"]
    assert "-icount" in run.command
    assert_same_figures(run, host_runs[None], "cortex-m7")
    assert run.figures["samples"] == spec.steps
    board = re.search(r"board: RAM (\d+) bytes static \(.*the station (\d+)\), stack (\d+) of "
                      r"(\d+) bytes used", run.output)
    assert board, run.output
    static, station, stack, stack_size = map(int, board.groups())
    assert station < static < station + 64 * 1024 and 0 < stack < stack_size, board[0]
    counts = run.instructions_per_sample()["total sample"]
    print(f"cortex-m7 (mps2-an500, -icount shift=0): instructions per sample median "
          f"{counts['median']:,}, p99 {counts['p99']:,}, max {counts['max']:,}; "
          f"{run.wall_s:.1f} s under QEMU")
    assert 10_000 < counts["median"] <= counts["p99"] <= counts["max"] < 50_000_000


@needs("cortex-m4f")
def test_cortex_m4f_example_agrees_with_the_host(packages, host_runs):
    """On QEMU's mps2-an386 (software doubles: slower), the first M4F_STEPS samples."""
    run = run_example(TARGETS["cortex-m4f"], str(packages("cortex-m4f")),
                      ("--steps", str(M4F_STEPS)), icount=False)
    assert run.command[:3] == ["qemu-system-arm", "-M", "mps2-an386"]
    assert_same_figures(run, host_runs[M4F_STEPS], "cortex-m4f")


@needs("cortex-m7")
def test_the_board_program_has_no_heap_and_refuses_host_options(packages):
    elf = packages("cortex-m7")
    symbols = subprocess.run(["arm-none-eabi-nm", str(elf)], capture_output=True, text=True,
                             check=True).stdout.split()
    for name in ("malloc", "_malloc_r", "_sbrk", "sbrk", "printf", "_vfprintf_r", "fopen"):
        assert name not in symbols, name
    assert "board_reset" in symbols and "main" in symbols
    bad = run_example(TARGETS["cortex-m7"], str(elf), ("--noise", "x.noise"), icount=False)
    assert bad.returncode == 2 and "no files on a board" in bad.output, bad.output
    short = run_example(TARGETS["cortex-m7"], str(elf), ("--steps", "3", "--ekf"), icount=False)
    assert short.returncode == 0 and short.figures["samples"] == 3, short.output
    assert "estimator ekf" in short.output
    assert all(math.isfinite(v) for v in short.figures["final"])


@needs("cortex-m7")
def test_cmake_toolchain_file_builds_the_board_program(tmp_path):
    source = tmp_path / NAME
    shutil.copytree(ROOT / "generated" / NAME, source)
    build = tmp_path / "build"
    for cmd in (["cmake", "-S", source, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                 f"-DCMAKE_TOOLCHAIN_FILE={source / 'cmake' / 'cortex-m7.cmake'}",
                 "-DCMAKE_C_FLAGS=-Wall -Wextra -pedantic -Werror"],
                ["cmake", "--build", build, "-j", "2"]):
        done = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    run = run_example(TARGETS["cortex-m7"], str(build / f"{NAME}_example.elf"),
                      ("--steps", "20"), icount=False)
    assert run.returncode == 0 and run.figures["samples"] == 20, run.output
