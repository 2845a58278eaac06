"""The station node (`<name>_node`, node/node.c: the station on DDS with Debian's Cyclone DDS C
library) from outside: built by the package's CMake warning-free, its command line, its stops
(SIGTERM, its parent's death), and its topics read from Python (the `cyclonedds` wheel) on the
same domain: the estimates, plans, commands and diagnostics equal what the same station gives
through cffi on the same inputs; its record read back as the Python station's result."""

from __future__ import annotations

import itertools
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import write_spec
from test_runtime_station import two_ground_robots

pytest.importorskip("cyclonedds")

from mrsgen.field import topics  # noqa: E402
from mrsgen.field.node import NodeUnavailableError, build_node, read_record  # noqa: E402
from mrsgen.loop import simulate  # noqa: E402
from mrsgen.model import wrap_angle  # noqa: E402
from mrsgen.runtime import build  # noqa: E402
from mrsgen.spec import load_spec  # noqa: E402

STRICT = "-Wall -Wextra -pedantic -Werror"
_domains = itertools.count(160 + os.getpid() % 40)


@pytest.fixture(scope="module")
def node(tmp_path_factory):
    """test_runtime_station's two ground robots (the same package: built once)."""
    path = write_spec(tmp_path_factory.mktemp("node") / "duo.yaml", two_ground_robots())
    spec = load_spec(path)
    package = build(spec)
    try:
        binary = build_node(package.directory, spec.name)
    except NodeUnavailableError as err:
        pytest.skip(str(err))
    return spec, package, binary


def test_the_node_is_strict_c99_and_cmake_skips_it_without_cyclone_dds(node, tmp_path):
    """node.c and idlc's types compile with -std=c99 -Wall -Wextra -pedantic -Werror against
    the library the package's CMake built (not compiled again here)."""
    spec, package, binary = node
    build_dir = binary.parent
    exe = tmp_path / "duo_node"
    cmd = ["cc", "-std=c99", *STRICT.split(), "-O1", "-I", package.directory, "-I", build_dir,
           package.directory / "node" / "node.c", build_dir / "ros2_msgs.c",
           build_dir / "libduo.a", "-lddsc", "-lm", "-o", exe]
    result = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-3000:]
    assert exe.exists()
    # without Cyclone DDS: one line, the rest of the package builds
    quiet = subprocess.run(["cmake", "-S", str(package.directory), "-B", str(tmp_path / "none"),
                            "-DCMAKE_DISABLE_FIND_PACKAGE_CycloneDDS=ON"],
                           capture_output=True, text=True)
    assert quiet.returncode == 0, quiet.stderr
    lines = [ln for ln in quiet.stdout.splitlines() if "duo_node" in ln]
    assert lines == ["-- duo_node not built: no Eclipse Cyclone DDS C library and idlc "
                     "(apt-get install cyclonedds-dev cyclonedds-tools)"]


@pytest.mark.parametrize("args", [["--bogus"], ["--speed", "0"], ["--steps", "999999"],
                                  ["--window", "1"], ["--domain", "x"], ["--record"],
                                  ["--priority", "100"]])
def test_a_bad_command_line_is_one_line_and_exit_2(node, args):
    _, _, binary = node
    result = subprocess.run([str(binary), *args], capture_output=True, text=True, timeout=30)
    assert result.returncode == 2, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "usage" in result.stderr


def test_it_stops_on_sigterm_and_with_its_parent(node, tmp_path):
    _, _, binary = node
    domain = str(next(_domains))
    proc = subprocess.Popen([str(binary), "--domain", domain, "--record", str(tmp_path / "r")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=10) == 0
    end = (tmp_path / "r").read_text().splitlines()[-1]
    assert '"end":true' in end and '"stopped":true' in end
    # a parent killed with SIGKILL: its node goes too (the parent-death signal)
    parent = subprocess.Popen([sys.executable, "-c",
                               "import subprocess, sys, time; p = subprocess.Popen(sys.argv[1:]); "
                               "print(p.pid, flush=True); time.sleep(60)",
                               str(binary), "--domain", domain], stdout=subprocess.PIPE,
                              text=True)
    child = int(parent.stdout.readline())
    time.sleep(0.5)
    parent.kill()
    parent.wait()
    deadline = time.monotonic() + 10
    while Path(f"/proc/{child}").exists() and time.monotonic() < deadline:
        stat = Path(f"/proc/{child}/stat").read_text(errors="replace")
        if stat.rsplit(")", 1)[1].split()[0] in ("Z", "X"):
            break
        time.sleep(0.1)
    alive = Path(f"/proc/{child}/stat").exists() and Path(
        f"/proc/{child}/stat").read_text().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    assert not alive


class Peer:
    """The robots' and the sensor's side on the wheel: writers of the node's inputs, readers of
    everything it publishes."""

    def __init__(self, domain: int, names: list[str]):
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic

        self.dp = DomainParticipant(domain)
        q = topics.qos(64)

        def writer(name, kind):
            return DataWriter(self.dp, Topic(self.dp, name, kind), qos=q)

        def reader(name, kind):
            return DataReader(self.dp, Topic(self.dp, name, kind), qos=q)

        self.odom = [writer(topics.odom(n), topics.Odometry) for n in names]
        self.meas = [writer(topics.range_bearing(n), topics.RangeBearing) for n in names]
        self.observer = writer(topics.odom(topics.OBSERVER), topics.Odometry)
        self.cmd = [reader(topics.cmd_vel(n), topics.Twist) for n in names]
        self.estimate = [reader(topics.estimate(n), topics.Odometry) for n in names]
        self.plan = [reader(topics.plan(n), topics.Path) for n in names]
        self.diagnostics = reader(topics.DIAGNOSTICS, topics.StationDiagnostics)
        self.got: dict[str, list] = {}

    def collect(self) -> None:
        for key, kind, readers in (("cmd", topics.Twist, self.cmd),
                                   ("estimate", topics.Odometry, self.estimate),
                                   ("plan", topics.Path, self.plan),
                                   ("diagnostics", topics.StationDiagnostics, [self.diagnostics])):
            for i, r in enumerate(readers):
                for msg in r.take(N=64):
                    if isinstance(msg, kind):   # not an invalid sample (a writer gone)
                        self.got.setdefault(f"{key}{i}", []).append(msg)


def test_python_reads_what_the_node_publishes_and_it_is_the_stations(node, tmp_path):
    """The node on inputs a Python peer publishes sample by sample (simulate's, 30 samples):
    its estimates (with covariances), plans, commands and diagnostics over DDS equal the cffi
    station's on the same inputs; its record is the same run."""
    spec, package, binary = node
    models_n = 2
    steps, dt = 30, spec.dt
    inputs = simulate(spec, package, estimator="ekf", seed=4).inputs
    domain = next(_domains)
    peer = Peer(domain, ["A", "B"])
    record = tmp_path / "record.jsonl"
    proc = subprocess.Popen([str(binary), "--ekf", "--handshake", "--domain", str(domain),
                             "--steps", str(steps), "--speed", "1", "--record", str(record)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(0.3)   # the peer's readers matched too
        t0 = time.monotonic() + 0.2
        proc.stdin.write(f"start {t0!r}\n")
        proc.stdin.flush()
        for k in range(steps + 1):
            t = k * dt
            while time.monotonic() < t0 + t - 0.03:
                peer.collect()
                time.sleep(0.005)
            for i, n in enumerate(["A", "B"]):
                peer.meas[i].write(topics.RangeBearing(
                    header=topics.header(t, "observer"), range=float(inputs["y"][k, i, 0]),
                    bearing=float(inputs["y"][k, i, 1])))
                peer.odom[i].write(topics.odometry(t, f"{n}/odom", f"{n}/base_link",
                                                   ("vx", "wz"), inputs["u_odometry"][k, i]))
            peer.observer.write(topics.odometry(t, "observer/odom", "observer/base_link",
                                                ("vx", "wz"), inputs["xi_odometry"][k, 0]))
        deadline = time.monotonic() + 2.0
        while time.monotonic() < deadline:
            peer.collect()
            time.sleep(0.01)
        assert proc.wait(timeout=20) == 0, proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    # the same station through cffi, on what the node got (best effort: a message may be lost,
    # or late on this loaded machine; its record says which, and which observer odometry stood in)
    used = [json.loads(ln) for ln in record.read_text().splitlines() if '"k"' in ln]
    assert len(used) == steps + 1
    station = package.station(estimate="ekf")
    x_ref, P_ref, plans, u_ref = [], [], [], []
    for k in range(steps + 1):
        j = max(0, int(round(used[k]["observer_stamp"] / dt)))   # -1: none yet (k = 0)
        assert k - 3 <= j <= k
        args = (inputs["y"][k], used[k]["y_valid"], inputs["u_odometry"][k],
                inputs["xi_odometry"][j, 0])
        valid = used[k]["odometry_valid"]
        if k < steps:
            u_ref.append(station.step(k * dt, *args, odometry_valid=valid))
            plans.append(station.nmpc.states.reshape(-1, models_n, 3))
        else:
            station.estimate(*args, odometry_valid=valid)
        x, P = station.estimates()
        x_ref.append(x)
        P_ref.append(P)
        if k < steps:
            station.prepare()
    for i in range(models_n):
        estimates = peer.got[f"estimate{i}"]
        assert len(estimates) >= 0.9 * (steps + 1)   # best effort on loopback
        for msg in estimates:
            k = int(round(topics.seconds(msg.header.stamp) / dt))
            assert msg.header.frame_id == "observer" and msg.child_frame_id.endswith("base_link")
            pose = topics.pose_of(msg, ("x", "y", "phi"))
            np.testing.assert_allclose(pose[:2], x_ref[k][i][:2], atol=1e-9)
            assert abs(wrap_angle(pose[2] - x_ref[k][i][2])) < 1e-9   # a quaternion's heading
            cov = np.array(msg.pose.covariance).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
            np.testing.assert_allclose(cov, P_ref[k][i], atol=1e-12)
        paths = peer.got[f"plan{i}"]
        assert len(paths) >= 0.9 * steps
        for msg in paths:
            k = int(round(topics.seconds(msg.header.stamp) / dt))
            assert len(msg.poses) == spec.controller.horizon + 1
            got = np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses])
            np.testing.assert_allclose(got, plans[k][:, i, :2], atol=1e-9)
            assert topics.seconds(msg.poses[3].header.stamp) == pytest.approx((k + 3) * dt)
        commands = peer.got[f"cmd{i}"]
        assert len(commands) >= 0.9 * steps
        sent = {tuple(np.round(u_ref[k][i], 9)) for k in range(steps)}
        assert all(tuple(np.round(topics.speeds(("vx", "wz"), c), 9)) in sent for c in commands)
    diagnostics = peer.got["diagnostics0"]
    assert diagnostics and all(list(d.lost) == [False, False] for d in diagnostics)
    assert all(d.control_failures == 0 and d.estimator_failures == 0 for d in diagnostics)
    assert max(d.sample for d in diagnostics) == steps and all(d.work_ms > 0 for d in diagnostics)
    # the record: the same estimates, as the field run reads it
    recorded = read_record_steps(record, spec, steps)
    np.testing.assert_allclose(recorded["x_est"], np.array(x_ref), atol=1e-9)
    assert recorded["deadline_misses"] == 0 and recorded["lost_events"] == []


def read_record_steps(path, spec, steps):
    """read_record on a run of `steps` samples (the spec's duration shortened)."""
    return read_record(path, spec.model_copy(update={"duration": steps * spec.dt}))


@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs cmake")
def test_without_cyclone_dds_the_node_is_one_line(node, tmp_path, monkeypatch):
    spec, package, _ = node
    copy_dir = tmp_path / "pkg"
    shutil.copytree(package.directory, copy_dir, ignore=shutil.ignore_patterns("build-*"))
    cmake_lists = copy_dir / "CMakeLists.txt"
    cmake_lists.write_text(cmake_lists.read_text().replace(
        "find_package(CycloneDDS QUIET)", "set(CycloneDDS_FOUND OFF)"))
    with pytest.raises(NodeUnavailableError, match="apt-get install cyclonedds-dev"):
        build_node(copy_dir, spec.name)
