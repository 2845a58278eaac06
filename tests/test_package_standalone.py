"""The generated package on its own (issue 10, items 1-2): generated/paper_experiment/ copied out of
the repository builds with cc alone (its Makefile) and with CMake, links into a consumer project
by add_subdirectory and, installed, by find_package; its main.c runs the whole closed loop in C,
and on the noise `simulate` drew its true states are the Python loop's (to 1e-9; with the
library's own flags, bit for bit: see test_runtime_station)."""

from __future__ import annotations

import re
import shutil
import subprocess

import numpy as np
import pytest
from conftest import EXAMPLES, ROOT

from mrsgen.loop import draw_noise, read_noise, simulate
from mrsgen.runtime import build
from mrsgen.spec import load_spec
from mrsgen.study.metrics import distances, results

NAME = "paper_experiment"
ENV = {"PATH": "/usr/bin:/bin"}   # no Python, no venv: only the system's tools
STRICT = "-std=c99 -Wall -Wextra -pedantic -Werror -O2"
AGREEMENT = 1e-9
TABLE_HEAD = ["times per sample, measured inside C (paper_experiment_seconds), ms:",
              "part                    median       p99       max"]
ROBOT_PROGRAM = r"""#include <stdio.h>
#include "paper_experiment_station.h"

int main(void)
{
    static paper_experiment_station station;   /* all the memory of the loop */
    const double x[PAPER_EXPERIMENT_STATION_M * PAPER_EXPERIMENT_STATION_NX] = {
        1.0, 1.5, 0.0, 1.2, -1.2, 0.0};
    double u[PAPER_EXPERIMENT_STATION_M * PAPER_EXPERIMENT_STATION_NU];
    int status;
    paper_experiment_station_init(&station);
    paper_experiment_station_set_modes(&station, PAPER_EXPERIMENT_ESTIMATE_EXTERNAL,
                                       PAPER_EXPERIMENT_CONTROL_NMPC);
    status = paper_experiment_station_step_with_states(&station, 0.0, x, NULL, u);
    printf("robot: %s, %d robots\n", paper_experiment_status_string(status),
           PAPER_EXPERIMENT_STATION_M);
    return status == PAPER_EXPERIMENT_OK ? 0 : 1;
}
"""
CONSUMER = """cmake_minimum_required(VERSION 3.10)
project(robot C)
{how}
add_executable(robot robot.c)
target_link_libraries(robot PRIVATE {target})
"""

pytestmark = pytest.mark.skipif(shutil.which("cc") is None or shutil.which("make") is None,
                                reason="needs cc and make")


def run(cmd, cwd=None, timeout=300):
    result = subprocess.run([str(c) for c in cmd], cwd=cwd, env=ENV, capture_output=True,
                            text=True, timeout=timeout)
    assert result.returncode == 0, f"{cmd}:\n{result.stdout[-2000:]}\n{result.stderr[-3000:]}"
    return result


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    """generated/paper_experiment copied out of the checkout and built by its Makefile alone."""
    out = tmp_path_factory.mktemp("standalone") / NAME
    shutil.copytree(ROOT / "generated" / NAME, out)
    assert ROOT not in out.parents
    run(["make", "-s", "-j2", f"CFLAGS={STRICT}"], cwd=out)   # warning-free main.c and library
    return out


@pytest.fixture(scope="module")
def python_runs(tmp_path_factory):
    """The Python closed loop (its station through cffi) and the noise it drew, per estimator."""
    spec = load_spec(EXAMPLES / f"{NAME}.yaml")
    pkg = build(spec)
    out = tmp_path_factory.mktemp("noise")
    runs = {}
    for kind, seed in (("mhe", 0), ("ekf", 3)):
        path = out / f"{kind}.noise"
        runs[kind] = (simulate(spec, pkg, estimator=kind, seed=seed, record_noise=path), path)
    return spec, runs


def closed_loop(exe, tmp_path, *args):
    log = tmp_path / f"log{len(list(tmp_path.glob('log*')))}.txt"
    result = subprocess.run([str(exe), *map(str, args), "--log", str(log)], env=ENV,
                            capture_output=True, text=True, timeout=120)
    rows = np.loadtxt(log) if log.exists() and log.stat().st_size else None
    return result, rows


def states(rows, M: int, nx: int):
    return (rows[:, 2:2 + M * nx].reshape(-1, M, nx),
            rows[:, 2 + M * nx:2 + 2 * M * nx].reshape(-1, M, nx))


def figures(stdout: str) -> dict:
    """The example's printed figures: per robot (tracking, heading, est. position, est. heading)
    and the closest distances."""
    rows = {m[0]: [float("nan") if v == "-" else float(v) for v in m[1:]] for m in
            (line.split() for line in stdout.splitlines()) if len(m) == 5 and m[0][0] == "R"}
    pair = re.search(r"min pair distance ([0-9.]+) m", stdout)
    observer = re.search(r"min observer distance ([0-9.]+) m", stdout)
    return {"robots": rows, "pair": float(pair[1]), "observer": float(observer[1])}


def assert_same_as_python(result, rows, log, where: str) -> None:
    assert result.returncode == 0, where + result.stdout + result.stderr
    M, nx = log.x_true.shape[1:]
    x_true, x_est = states(rows, M, nx)
    assert x_true.shape == log.x_true.shape
    np.testing.assert_allclose(x_true, log.x_true, rtol=0, atol=AGREEMENT, err_msg=where)
    np.testing.assert_allclose(x_est, log.x_est, rtol=0, atol=AGREEMENT, err_msg=where)
    np.testing.assert_allclose(rows[:-1, 2 + 2 * M * nx:].reshape(log.u.shape), log.u, rtol=0,
                               atol=AGREEMENT, err_msg=where)
    final = [float(v) for v in result.stdout.split("final true states:")[1].split("\n")[0].split()]
    np.testing.assert_allclose(final, log.x_true[-1].ravel(), rtol=0, atol=AGREEMENT)
    # the printed figures are simulate's (results.json), to their printed digits
    expected = results(log)
    got = figures(result.stdout)
    for name, m in expected["robots"].items():
        np.testing.assert_allclose(got["robots"][name], [
            m["tracking_error_steady_m"], m["heading_error_steady_rad"],
            m["estimation_rmse_position_m"], m["estimation_rmse_heading_rad"]], atol=2e-6)
    assert got["pair"] == pytest.approx(expected["min_pair_distance_m"], abs=2e-6)
    assert got["observer"] == pytest.approx(expected["min_observer_distance_m"], abs=2e-6)
    lines = result.stdout.splitlines()
    head = lines.index(TABLE_HEAD[0])
    assert lines[head + 1] == TABLE_HEAD[1]
    parts = [line.rsplit(None, 3)[0] for line in lines[head + 2:head + 7]]
    assert parts == ["estimator R1", "estimator R2", "NMPC feedback", "NMPC preparation",
                     "total sample"]
    for line in lines[head + 2:head + 7]:
        median, p99, worst = map(float, line.split()[-3:])
        assert 0 < median <= p99 <= worst
    assert "status: ok" in result.stdout


def test_the_noise_file_holds_what_simulate_drew(python_runs):
    spec, runs = python_runs
    log, path = runs["mhe"]
    again = draw_noise(spec, 0)   # the same draws without running the loop
    for a, b, c in zip((log.noise.y, log.noise.u, log.noise.xi), (again.y, again.u, again.xi),
                       (read_noise(path).y, read_noise(path).u, read_noise(path).xi),
                       strict=True):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)   # repr: an exact round trip
    assert log.noise.y.shape == (spec.steps + 1, 2, 2)
    assert np.all(log.noise.u[0] == 0) and np.all(log.noise.u[1:] != 0)
    first = path.read_text().splitlines()[0]
    assert first == f"mrsgen-noise {NAME} 2 2 2 2 {spec.steps + 1}"


@pytest.mark.parametrize("kind", ["mhe", "ekf"])
def test_main_c_runs_the_python_closed_loop_on_its_noise(package, python_runs, tmp_path, kind):
    _, runs = python_runs
    log, noise = runs[kind]
    result, rows = closed_loop(package / f"{NAME}_example", tmp_path, f"--{kind}", "--noise",
                               noise)
    assert_same_as_python(result, rows, log, f"Makefile build, {kind}")
    assert f"estimator {kind}, noise from" in result.stdout


def test_main_c_with_its_own_generator_and_true_states(package, python_runs, tmp_path):
    """Seeded by the command line: the same seed gives the same run, another seed another; the
    figures are of the same quality as Python's (not its draws: the generator is xoshiro256**)."""
    spec, runs = python_runs
    py = results(runs["mhe"][0])
    exe = package / f"{NAME}_example"
    (a, rows_a), (b, rows_b), (c, rows_c) = (closed_loop(exe, tmp_path, "--seed", s)
                                             for s in (7, 7, 8))
    for r in (a, b, c):
        assert r.returncode == 0, r.stdout + r.stderr
        assert "seed" in r.stdout and "status: ok" in r.stdout
    np.testing.assert_array_equal(rows_a, rows_b)
    assert not np.array_equal(rows_a, rows_c)
    got = figures(a.stdout)
    for name, m in py["robots"].items():
        tracking, _, est, _ = got["robots"][name]
        assert tracking < 3 * m["tracking_error_steady_m"]
        assert 0.5 * m["estimation_rmse_position_m"] < est < 2 * m["estimation_rmse_position_m"]
    rc = spec.controller.collision.robot_radius
    assert got["pair"] > 2 * rc - 0.02
    truth, rows = closed_loop(exe, tmp_path, "--truth")
    assert truth.returncode == 0, truth.stdout + truth.stderr
    M, nx = runs["mhe"][0].x_true.shape[1:]
    x_true, x_est = states(rows, M, nx)
    np.testing.assert_array_equal(x_true, x_est)
    assert "estimator none (true states)" in truth.stdout
    assert TABLE_HEAD[1] in truth.stdout and "estimator R1" not in truth.stdout
    pair, _ = distances(runs["mhe"][0])
    assert figures(truth.stdout)["pair"] > 2 * rc - 0.02 and pair.min() > 2 * rc - 0.02


def test_main_c_exits_non_zero_when_a_solver_fails_or_the_input_is_bad(package, python_runs,
                                                                      tmp_path):
    _, runs = python_runs
    exe = package / f"{NAME}_example"
    lines = runs["mhe"][1].read_text().splitlines()
    values = lines[100].split()
    values[1] = "1e6"   # robot R1's range noise at sample 99: a range beyond the sensor
                        # (a NaN there is a malformed file: tests/test_codegen_example.py)
    lines[100] = " ".join(values)
    broken = tmp_path / "broken.noise"
    broken.write_text("\n".join(lines) + "\n")
    result = subprocess.run([str(exe), "--noise", str(broken)], env=ENV, capture_output=True,
                            text=True, timeout=120)
    # a missing measurement to its estimator (its odometry still taken), not a failure
    assert result.returncode == 0, result.stdout + result.stderr
    assert "status: ok" in result.stdout and "estimator failures 0" in result.stdout
    short = tmp_path / "short.noise"
    short.write_text("\n".join(lines[:50]) + "\n")
    for args in (["--noise", short], ["--noise", tmp_path / "none"], ["--bogus"],
                 ["--seed", "x"]):
        bad = subprocess.run([str(exe), *map(str, args)], env=ENV, capture_output=True,
                             text=True, timeout=120)
        assert bad.returncode == 2, (args, bad.stdout, bad.stderr)
    other = tmp_path / "other.noise"
    other.write_text(lines[0].replace(NAME, "paper_sim") + "\n" + "\n".join(lines[1:]))
    assert subprocess.run([str(exe), "--noise", str(other)], env=ENV, capture_output=True,
                          timeout=120).returncode == 2


def test_main_c_silences_a_robot_and_its_station_reports_it_lost(package, python_runs,
                                                                  tmp_path):
    """--silent R2@20: from 20 s on R2 answers nothing and stands still; the station (its C
    policy) reports it lost 5 samples after it was last heard, R1 keeps 2 rc from it."""
    spec, _ = python_runs
    exe = package / f"{NAME}_example"
    result, rows = closed_loop(exe, tmp_path, "--steps", 300, "--silent", "R2@20")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "robot R2 lost 1 time(s), last heard 19.9 s, lost since 20.4 s" in result.stdout
    assert "robot R1 lost" not in result.stdout
    M, nu = 2, 2
    u = rows[:, 2 + 2 * M * 3:].reshape(-1, M, nu)
    assert not u[200:, 1].any() and u[199:, 0].any()
    assert figures(result.stdout)["pair"] >= 2 * spec.controller.collision.robot_radius
    for bad in ("R9@2", "R2", "R2@-1", "R2@x", "R2@.", "R2@1e3"):
        out = subprocess.run([str(exe), "--silent", bad], env=ENV, capture_output=True,
                             text=True, timeout=60)
        assert out.returncode == 2 and "usage" in out.stderr, bad


def test_a_robot_program_links_it_with_cc_alone(package, tmp_path):
    (tmp_path / "robot.c").write_text(ROBOT_PROGRAM)
    run(["cc", *STRICT.split(), "-I", package, tmp_path / "robot.c", package / f"lib{NAME}.a",
         "-lm", "-o", tmp_path / "robot"])
    assert run([tmp_path / "robot"]).stdout == "robot: ok, 2 robots\n"


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_cmake_build_install_and_consumers(package, python_runs, tmp_path):
    """The package's CMake build runs the same loop; a consumer links the target `paper_experiment`
    by add_subdirectory and, after cmake --install, by find_package."""
    source = tmp_path / NAME
    shutil.copytree(ROOT / "generated" / NAME, source)   # a clean copy: no Makefile objects
    build_dir, prefix = tmp_path / "build", tmp_path / "prefix"
    run(["cmake", "-S", source, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
         f"-DCMAKE_INSTALL_PREFIX={prefix}", "-DCMAKE_C_FLAGS=-Wall -Wextra -pedantic -Werror"])
    run(["cmake", "--build", build_dir, "-j", "2"])
    _, runs = python_runs
    log, noise = runs["mhe"]
    result, rows = closed_loop(build_dir / f"{NAME}_example", tmp_path, "--noise", noise)
    assert_same_as_python(result, rows, log, "CMake build")
    run(["cmake", "--install", build_dir])
    config = prefix / "lib" / "cmake" / NAME
    assert {p.name for p in config.iterdir()} >= {f"{NAME}Config.cmake",
                                                   f"{NAME}ConfigVersion.cmake",
                                                   f"{NAME}Targets.cmake"}
    assert (prefix / "lib" / f"lib{NAME}.a").exists()
    installed = {p.name for p in (prefix / "include" / NAME).iterdir()}
    assert {f"{NAME}_station.h", f"{NAME}_station_workspace.inc", f"{NAME}_status.h"} <= installed
    # a consumer that builds the package inside its own tree
    sub = tmp_path / "consumer_sub"
    sub.mkdir()
    (sub / "robot.c").write_text(ROBOT_PROGRAM)
    (sub / "CMakeLists.txt").write_text(CONSUMER.format(
        how=f"add_subdirectory({source.as_posix()} {NAME})", target=NAME))
    run(["cmake", "-S", sub, "-B", sub / "build"])
    run(["cmake", "--build", sub / "build", "-j", "2"])
    assert run([sub / "build" / "robot"]).stdout == "robot: ok, 2 robots\n"
    assert not (sub / "build" / NAME / f"{NAME}_example").exists()   # not a consumer's business
    # a consumer of the installed package (both target names)
    for target in (NAME, f"{NAME}::{NAME}"):
        found = tmp_path / f"consumer_{target.replace(':', '_')}"
        found.mkdir()
        (found / "robot.c").write_text(ROBOT_PROGRAM)
        (found / "CMakeLists.txt").write_text(CONSUMER.format(
            how=f"find_package({NAME} REQUIRED)", target=target))
        run(["cmake", "-S", found, "-B", found / "build", f"-DCMAKE_PREFIX_PATH={prefix}"])
        built = run(["cmake", "--build", found / "build", "--verbose"])
        assert str(prefix / "include" / NAME) in built.stdout   # the installed headers
        assert str(source) not in built.stdout
        assert run([found / "build" / "robot"]).stdout == "robot: ok, 2 robots\n"


def test_main_c_runs_a_mixed_team_as_the_python_loop(tmp_path):
    """generated/mixed_team (robots with their own states, speeds and measurements) on the noise
    simulate drew: the same true and estimated states and commands from C alone."""
    name = "mixed_team"
    out = tmp_path / name
    shutil.copytree(ROOT / "generated" / name, out)
    run(["make", "-s", "-j2", f"CFLAGS={STRICT}"], cwd=out)
    spec = load_spec(EXAMPLES / f"{name}.yaml")
    noise = tmp_path / "mixed.noise"
    log = simulate(spec, build(spec), estimator="mhe", seed=2, record_noise=noise)
    result, rows = closed_loop(out / f"{name}_example", tmp_path, "--mhe", "--noise", noise)
    assert result.returncode == 0, result.stdout + result.stderr
    M, nx = log.x_true.shape[1:]
    x_true, x_est = states(rows, M, nx)
    np.testing.assert_allclose(x_true, log.x_true, rtol=0, atol=AGREEMENT)
    np.testing.assert_allclose(x_est, log.x_est, rtol=0, atol=AGREEMENT)
    u = rows[:-1, 2 + 2 * M * nx:].reshape(log.u.shape)
    np.testing.assert_allclose(u, log.u, rtol=0, atol=AGREEMENT)
