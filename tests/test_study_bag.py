"""The rosbag2 recording of a run (mrsgen.study.bag), read back with `rosbags` (an implementation
of ROS 2's CDR independent of the DDS library's): the run's true states, estimates,
covariances, commands and plans to 1e-12, the measurement type's definition stored, the
metadata `ros2 bag info` reads, /tf of the observer frame, team-time stamps."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml
from conftest import SMALL_GROUND, write_spec

pytest.importorskip("rosbags")

from rosbags.rosbag2 import Reader  # noqa: E402

from mrsgen.loop import simulate  # noqa: E402
from mrsgen.loop.faults import Faults  # noqa: E402
from mrsgen.model import team_models  # noqa: E402
from mrsgen.runtime import build  # noqa: E402
from mrsgen.spec import load_spec  # noqa: E402
from mrsgen.study.bag import BagError, observer_poses, typestore, write_bag  # noqa: E402


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    data = copy.deepcopy(SMALL_GROUND)   # the package other tests build: built once
    path = write_spec(tmp_path_factory.mktemp("bag") / "tiny.yaml", data)
    spec = load_spec(path)
    log = simulate(spec, build(spec), estimator="mhe", seed=1, faults=Faults(dropouts=0.2))
    bag = write_bag(log, tmp_path_factory.mktemp("out") / "run")
    return spec, log, bag


def messages(bag):
    store = typestore()
    out: dict[str, list] = {}
    with Reader(bag) as reader:
        for conn, stamp, raw in reader.messages():
            out.setdefault(conn.topic, []).append(
                (stamp, store.deserialize_cdr(raw, conn.msgtype)))
        defs = {c.topic: (c.msgtype, c.msgdef) for c in reader.connections}
    return out, defs


def yaw(q) -> float:
    return 2.0 * np.arctan2(q.z, q.w)


def wrapped(a):
    return np.angle(np.exp(1j * np.asarray(a)))


def test_the_bag_holds_the_run(run):
    spec, log, bag = run
    got, defs = messages(bag)
    steps = spec.steps
    assert (bag / "metadata.yaml").exists() and list(bag.glob("*.mcap"))
    assert defs["/A/estimate"][0] == "nav_msgs/msg/Odometry"
    assert defs["/A/cmd_vel"][0] == "geometry_msgs/msg/Twist"
    assert defs["/A/plan"][0] == "nav_msgs/msg/Path"
    assert defs["/A/reference"][0] == "geometry_msgs/msg/PoseStamped"
    assert defs["/tf"][0] == "tf2_msgs/msg/TFMessage"
    assert defs["/A/range_bearing"][0] == "mrsgen_msgs/msg/RangeBearing"
    assert "float64 bearing" in defs["/A/range_bearing"][1].data
    truth = got["/A/ground_truth"]
    estimate = got["/A/estimate"]
    assert len(truth) == len(estimate) == steps + 1
    for k, ((stamp, t_msg), (_, e_msg)) in enumerate(zip(truth, estimate, strict=True)):
        assert stamp == round(k * spec.dt * 1e9)   # team time
        assert t_msg.header.stamp.sec + t_msg.header.stamp.nanosec * 1e-9 == pytest.approx(
            k * spec.dt, abs=1e-9)
        assert t_msg.header.frame_id == "observer" and t_msg.child_frame_id == "A/base_link"
        p = t_msg.pose.pose
        np.testing.assert_allclose([p.position.x, p.position.y], log.x_true[k, 0, :2],
                                   rtol=0, atol=1e-12)
        assert abs(wrapped(yaw(p.orientation) - log.x_true[k, 0, 2])) < 1e-12
        p = e_msg.pose.pose
        np.testing.assert_allclose([p.position.x, p.position.y], log.x_est[k, 0, :2],
                                   rtol=0, atol=1e-12)
        assert abs(wrapped(yaw(p.orientation) - log.x_est[k, 0, 2])) < 1e-12
        cov = e_msg.pose.covariance.reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]
        np.testing.assert_array_equal(cov, log.P_est[k, 0])
    commands = got["/A/cmd_vel"]
    assert len(commands) == steps
    u = np.array([[m.linear.x, m.angular.z] for _, m in commands])
    np.testing.assert_array_equal(u, log.u[:, 0])
    plans = got["/A/plan"]
    assert len(plans) == steps and len(plans[0][1].poses) == spec.controller.horizon + 1
    xy = np.array([[q.pose.position.x, q.pose.position.y] for q in plans[7][1].poses])
    np.testing.assert_array_equal(xy, log.plans[7, 0, :, :2])
    measured = got["/A/range_bearing"]
    assert len(measured) == int(log.inputs["y_valid"][:, 0].sum()) < steps + 1   # dropouts
    first = int(np.argmax(log.inputs["y_valid"][:, 0]))
    assert measured[0][1].range == log.inputs["y"][first, 0, 0]


def test_the_observer_frame_moves_in_the_world(run):
    spec, log, bag = run
    got, _ = messages(bag)
    tf = got["/tf"]
    assert len(tf) == spec.steps + 1
    last = tf[-1][1].transforms[0]
    assert last.header.frame_id == "world" and last.child_frame_id == "observer"
    # the observer drives vx 0.1, turns wz 0.05: an arc of radius 2
    t = log.t[-1]
    expected = [2.0 * np.sin(0.05 * t), 2.0 * (1 - np.cos(0.05 * t))]
    assert [last.transform.translation.x, last.transform.translation.y] == pytest.approx(
        expected, abs=1e-9)
    np.testing.assert_allclose(observer_poses(team_models(spec)[0], log.t)[-1, :2], expected,
                               atol=1e-9)


def test_the_metadata_is_what_ros2_bag_info_reads(run):
    spec, _, bag = run
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["storage_identifier"] == "mcap"
    assert info["starting_time"]["nanoseconds_since_epoch"] == 0
    assert info["duration"]["nanoseconds"] == round(spec.duration * 1e9)
    counts = {t["topic_metadata"]["name"]: t["message_count"]
              for t in info["topics_with_message_count"]}
    assert counts["/A/cmd_vel"] == spec.steps and counts["/tf"] == spec.steps + 1
    assert info["message_count"] == sum(counts.values())


def test_an_existing_directory_is_refused(run, tmp_path):
    _, log, _ = run
    (tmp_path / "there").mkdir()
    with pytest.raises(BagError, match="exists"):
        write_bag(log, tmp_path / "there")
