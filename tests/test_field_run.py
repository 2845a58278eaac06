"""`mrsgen field` end to end: a team of two robots (Problem E's geometry, shortened: the
references meet, so the robots must avoid each other) as processes talking over DDS at
--speed 5, clean, with loss and jitter, with a robot gone silent; and every process gone when it
returns, also when one of them is killed, on Ctrl-C and when the command itself is killed.

The machine has two shared cores: timing-dependent bounds are generous."""

import importlib.util
import itertools
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

pytest.importorskip("cyclonedds")

from mrsgen.cli import main  # noqa: E402
from mrsgen.field import FieldError, FieldOptions, run_team  # noqa: E402
from mrsgen.field import run as field_run  # noqa: E402
from mrsgen.spec import load_spec  # noqa: E402
from mrsgen.study.closed_loop import run_closed_loop  # noqa: E402

SPEED = 5.0
PAIR = {
    "name": "field_pair", "dt": 0.1, "duration": 15.0,
    "observer": {"kind": "ground", "holonomic": False, "speeds": {"vx": 0.0, "wz": 0.0}},
    "observed": [
        {"name": "R1", "kind": "ground", "holonomic": False,
         "initial": {"x": 1.0, "y": 1.5, "phi": 0.0},
         "reference": {"x": "2 + 1.2*sin(0.3*t)", "y": "1.2*cos(0.3*t)"},
         "limits": {"vx": [-0.25, 0.6], "wz": [-0.7, 0.7]}},
        {"name": "R2", "kind": "ground", "holonomic": False,
         "initial": {"x": 1.2, "y": -1.2, "phi": 0.0},
         "reference": {"x": "2 + 1.2*sin(0.4*t)", "y": "-0.9 + 1.2*cos(0.4*t)"},
         "limits": {"vx": [-0.25, 0.6], "wz": [-0.7, 0.7]}},
    ],
    "sensors": {"range_sigma": 0.0167, "bearing_sigma": 0.0175,
                "odometry_sigma": {"vx": 0.01, "wz": 0.0873},
                "observer_odometry_sigma": {"vx": 0.01, "wz": 0.0873}},
    "estimator": {"kind": "mhe", "horizon": 20},
    "controller": {"horizon": 20, "Q": [10, 10, 0.1], "R": [25, 25], "terminal_scale": 5,
                   "collision": {"robot_radius": 0.5, "observer_radius": 0.3, "mode": "hard"}},
}
#: a DDS domain per run, apart from other runs on this machine
_domains = itertools.count(100 + os.getpid() % 50)


def next_domain() -> int:
    return next(_domains) % 233


def alive(pid: int) -> bool:
    """The process exists and is not a zombie."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return False
    return stat.rsplit(")", 1)[1].split()[0] not in ("Z", "X")


def field_children(pid: int) -> dict[int, str]:
    """The field processes whose parent is pid: {pid: command line}."""
    out = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue
        field = "mrsgen.field" in cmd or "_node --" in cmd   # the Python processes, the C node
        if int(stat.rsplit(")", 1)[1].split()[1]) == pid and field:
            out[int(entry.name)] = cmd
    return out


pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")


@pytest.fixture(scope="module")
def spec_path(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("field") / "field_pair.yaml"
    path.write_text(yaml.safe_dump(PAIR, sort_keys=False))
    return path


def run(spec_path, **options):
    """A field run; returns its results, its Log and the pids of the processes it started."""
    pids: list[int] = []
    start = field_run.Processes.start

    def recorded(self, label, argv, **kwargs):
        proc = start(self, label, argv, **kwargs)
        pids.append(proc.pid)
        return proc

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(field_run.Processes, "start", recorded)
        result, log = run_team(spec_path, FieldOptions(speed=SPEED, domain=next_domain(),
                                                       **options))
    return result, log, pids


def assert_collision_free(result, spec):
    col = spec.controller.collision
    assert result["solver_failures"] == 0 and result["estimator_failures"] == 0
    assert result["min_pair_distance_m"] >= 2 * col.robot_radius - 1e-3
    assert result["min_observer_distance_m"] >= col.robot_radius + col.observer_radius - 1e-3


@pytest.fixture(scope="module")
def clean(spec_path):
    return run(spec_path)


def test_a_clean_run_tracks_as_simulate_does(clean, spec_path, tmp_path):
    result, log, pids = clean
    assert len(pids) == 4 and not any(alive(p) for p in pids)
    spec = load_spec(spec_path)
    assert_collision_free(result, spec)
    sim, _ = run_closed_loop(spec, spec.estimator.kind, "nmpc")
    assert set(sim) <= set(result) and result["plant"] == "field"
    for name, m in result["robots"].items():
        assert m["tracking_error_steady_m"] <= 1.5 * sim["robots"][name]["tracking_error_steady_m"]
    f = result["field"]
    assert set(f["links"]) == {"R1/cmd_vel", "R1/odom", "R1/range_bearing", "R2/cmd_vel",
                               "R2/odom", "R2/range_bearing", "observer/odom"}
    for name, link in f["links"].items():
        assert link["sent"] >= spec.steps and link["dropped"] == 0, name
        assert link["lost"] <= 0.01 * link["sent"], name  # best effort on loopback
    assert result["lost_robots"] == {}
    assert f["station"]["samples"] == spec.steps + 1 and f["station"]["kind"] == "c"
    assert f["station"]["deadline_misses"] <= 0.05 * spec.steps
    assert f["station"]["command_wall_ms"]["median"] <= f["station"]["work_wall_ms"]["median"]
    assert log.x_true.shape == log.x_est.shape == (spec.steps + 1, 2, 3)
    if importlib.util.find_spec("rosbags") is not None:   # field --bag: the run's rosbag2
        from rosbags.rosbag2 import Reader

        from mrsgen.study.bag import write_bag

        with Reader(write_bag(log, tmp_path / "bag")) as reader:
            counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts["/R1/plan"] == counts["/R2/cmd_vel"] == spec.steps
        assert counts["/R2/range_bearing"] == int(log.inputs["y_valid"][:, 1].sum())


def test_loss_and_jitter_stay_collision_free_and_near_the_clean_tracking(clean, spec_path):
    result, _, pids = run(spec_path, loss=0.1, jitter_ms=50.0, seed=1)
    assert not any(alive(p) for p in pids)
    spec = load_spec(spec_path)
    assert_collision_free(result, spec)
    for name, m in result["robots"].items():
        clean_m = clean[0]["robots"][name]
        assert m["tracking_error_steady_m"] <= 2.0 * clean_m["tracking_error_steady_m"], name
    links = result["field"]["links"].values()
    sent = sum(lk["sent"] for lk in links)
    assert 0.06 * sent < sum(lk["dropped"] for lk in links) < 0.14 * sent
    assert sum(lk["late"] for lk in links) > 0
    assert all(lk["lost"] >= lk["dropped"] for lk in links)
    assert sum(result["faults"]["missing_measurements"].values()) > 0
    assert result["lost_robots"] == {}


@pytest.mark.parametrize("station", ["c", "python"])
def test_a_silent_robot_is_reported_lost_and_the_other_keeps_clear(spec_path, station):
    """The decision is the C station's with either station process (the C node, or the Python
    process through cffi)."""
    result, log, pids = run(spec_path, silent={"R2": 5.0}, station=station)
    assert result["field"]["station"]["kind"] == station
    assert not any(alive(p) for p in pids)
    spec = load_spec(spec_path)
    rc = spec.controller.collision.robot_radius
    assert result["solver_failures"] == 0
    assert list(result["lost_robots"]) == ["R2"]
    (episode,) = result["lost_robots"]["R2"]
    timeout = result["field"]["timeout_s"]
    assert 5.0 <= episode["lost_at_s"] <= 5.0 + timeout + 3 * spec.dt   # within 1 s
    assert episode["found_at_s"] is None
    assert episode["others_min_distance_to_last_known_m"] >= 2 * rc - 1e-3
    assert episode["others_min_distance_m"] >= 2 * rc - 1e-3
    assert result["min_pair_distance_m"] >= 2 * rc - 1e-3
    # R1's path came by: keeping clear took something
    assert episode["others_min_distance_to_last_known_m"] <= 2 * rc + 0.6
    links = result["field"]["links"]
    assert links["R2/cmd_vel"]["ignored_silent"] > 0
    assert links["R2/odom"]["sent"] == pytest.approx(5.0 / spec.dt + 1, abs=1)
    assert result["field"]["watchdog_stops"]["R2"] == 1


def test_bad_options_are_usage_errors(spec_path, tmp_path):
    for args in (["--silent", "R9@3"], ["--silent", "R2"], ["--silent", "R2@x"],
                 ["--speed", "0"], ["--loss", "2"]):
        r = CliRunner().invoke(main, ["field", str(spec_path), "--out", str(tmp_path / "o"),
                                      *args])
        assert r.exit_code == 2, (args, r.output)
    assert not (tmp_path / "o").exists()


def command(spec_path, out: Path, speed: float = 2.0) -> subprocess.Popen:
    argv = [sys.executable, "-c", "from mrsgen.cli import main; main()", "field",
            str(spec_path), "--speed", str(speed), "--domain", str(next_domain()),
            "--out", str(out)]
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def wait_for_children(proc: subprocess.Popen, n: int, timeout: float = 90.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        kids = field_children(proc.pid)
        if len(kids) >= n:
            return kids
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.1)
    proc.kill()
    raise AssertionError("the field processes did not start")


def test_a_robot_killed_mid_run_stops_the_run_and_nothing_is_left(spec_path):
    pids: dict[str, int] = {}
    running = threading.Event()
    start, start_clocks = field_run.Processes.start, field_run.Processes.start_clocks
    failure: list[BaseException] = []

    def recorded(self, label, argv, **kwargs):
        proc = start(self, label, argv, **kwargs)
        pids[label] = proc.pid
        return proc

    def clocks(self, t0):
        start_clocks(self, t0)
        running.set()

    def field():
        try:
            run_team(spec_path, FieldOptions(speed=2.0, domain=next_domain()))
        except BaseException as err:  # noqa: BLE001 (what the run raised is the result)
            failure.append(err)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(field_run.Processes, "start", recorded)
        mp.setattr(field_run.Processes, "start_clocks", clocks)
        thread = threading.Thread(target=field)
        thread.start()
        assert running.wait(120)
        time.sleep(1.5)  # mid-run: 7.5 s of wall-clock time at --speed 2
        os.kill(pids["robot R1"], signal.SIGKILL)
        thread.join(60)
    assert not thread.is_alive()
    assert len(failure) == 1 and isinstance(failure[0], FieldError), failure
    assert "robot R1" in str(failure[0]) and "stopped" in str(failure[0])
    assert len(pids) == 4 and not [p for p in pids.values() if alive(p)]


@pytest.mark.parametrize("how", ["ctrl-c", "the command is killed"])
def test_no_process_is_left(spec_path, tmp_path, how):
    proc = command(spec_path, tmp_path / "out")
    try:
        kids = wait_for_children(proc, 4)
        time.sleep(4.0)  # the processes load and start their clocks
        if how == "ctrl-c":
            proc.send_signal(signal.SIGINT)
        else:
            proc.kill()
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    if how == "ctrl-c":
        assert proc.returncode == 130, err
    deadline = time.monotonic() + 10.0
    while any(alive(p) for p in kids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [p for p in kids if alive(p)]
    for cmd in kids.values():  # a killed command could not remove its work directory
        config = Path(next(a for a in cmd.split() if a.endswith(("config.json",
                                                                  "station.record"))))
        shutil.rmtree(config.parent, ignore_errors=True)


def test_a_mixed_team_runs_over_the_network(tmp_path):
    """Our own trio (ground nonholonomic, ground holonomic, aerial): each robot process moves
    its own states and speeds, the station maps them into the team's arrays."""
    from conftest import small_mixed

    path = tmp_path / "trio.yaml"
    path.write_text(yaml.safe_dump(small_mixed(), sort_keys=False))
    result, log, _ = run(path)
    assert_collision_free(result, load_spec(path))
    assert log.x_true.shape[1:] == (3, 4) and np.all(log.x_true[:, :2, 2] == 0.0)
    assert result["robots"]["C"]["estimation_rmse_position_m"] < 0.15
