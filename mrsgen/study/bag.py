"""rosbag2 recordings of a run (`mrsgen simulate SPEC --bag DIR`, `mrsgen field SPEC --bag DIR`):
MCAP storage, ROS 2's standard types, serialised by `rosbags` (`pip install 'mrsgen[bag]'`), so
that `ros2 bag info/play`, Foxglove and Rerun open a run as they open a robot's recording.

Every message of sample k is stamped t_k = k dt in the team's time (seconds since the run's start,
as a ROS 2 graph with use_sim_time), in its header and as its record's time. Topics, per robot R:
/R/ground_truth and /R/estimate (nav_msgs/msg/Odometry in the frame `observer`: the true and the
estimated pose, the estimate with its covariance; the twist the commanded speeds), /R/cmd_vel
(geometry_msgs/msg/Twist), /R/plan (nav_msgs/msg/Path: the NMPC's plan, stage j at t_k + j dt),
/R/range_bearing (mrsgen_msgs/msg/RangeBearing, its definition stored in the bag; only the
measurements the station got) and /R/reference (geometry_msgs/msg/PoseStamped); /tf
(tf2_msgs/msg/TFMessage): the frame `observer` in the frame `world`, the observing robot's pose
integrated from its speeds (the spec's), so a viewer can show the team in the world."""

from __future__ import annotations

import math
import shutil
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..model import rk4_time_steps, team_layout, team_models
from ..problems.node import OBSERVER, POSE_SLOT, RANGE_BEARING, RANGE_BEARING_MSG, TWIST_SLOT

if TYPE_CHECKING:
    from rosbags.typesys.store import Typestore

    from ..loop import Log
    from ..model import RobotModel

#: a message of the typestore (its classes are made at run time)
Message = Any

EXTRA = "pip install 'mrsgen[bag]'"
WORLD = "world"
RK4_SUBSTEPS = 10


class BagError(RuntimeError):
    """The recording cannot be written (the directory exists, or rosbags is missing)."""


def typestore() -> Typestore:
    """ROS 2 Humble's types and mrsgen_msgs/msg/RangeBearing."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    store.register(get_types_from_msg(RANGE_BEARING_MSG, RANGE_BEARING))
    return store


def check_bag_dir(path: Path) -> None:
    """Refuses a directory that exists (as `ros2 bag record` does) or rosbags missing."""
    try:
        import rosbags  # noqa: F401
    except ImportError:
        raise BagError(f"--bag needs the rosbags library: {EXTRA}") from None
    if Path(path).exists():
        raise BagError(f"--bag {path}: exists (a recording is written into a new directory)")


def observer_poses(model: RobotModel, t: np.ndarray) -> np.ndarray:
    """The observing robot's world pose (x, y, z, yaw) at the instants t, from rest at the
    origin, its speeds of t integrated by RK4 (10 substeps a sample)."""
    f = model.observer_speed_function
    names = model.observer_speeds

    def rate(p: np.ndarray, tau: float) -> np.ndarray:
        s = dict(zip(names, np.array(f(tau)).ravel(), strict=True))
        c, sn = math.cos(p[3]), math.sin(p[3])
        vx, vy = s.get("vx", 0.0), s.get("vy", 0.0)
        return np.array([vx * c - vy * sn, vx * sn + vy * c, s.get("vz", 0.0), s["wz"]])

    out = np.zeros((t.size, 4))
    p = np.zeros(4)
    for k in range(1, t.size):
        p = rk4_time_steps(rate, p, t[k - 1], t[k] - t[k - 1], RK4_SUBSTEPS)
        out[k] = p
    return out


class _Messages:
    """Builders of the typestore's message objects."""

    def __init__(self, store: Typestore, states: tuple[str, ...]) -> None:
        self.t = store.types
        self.states = states

    def header(self, t: float, frame: str) -> Message:
        sec = math.floor(t)
        ns = min(int(round((t - sec) * 1e9)), 999_999_999)
        return self.t["std_msgs/msg/Header"](
            stamp=self.t["builtin_interfaces/msg/Time"](sec=int(sec), nanosec=ns), frame_id=frame)

    def pose(self, x: Iterable[float]) -> Message:
        p = [0.0] * 6
        for name, v in zip(self.states, x, strict=True):
            p[POSE_SLOT[name]] = float(v)
        return self.t["geometry_msgs/msg/Pose"](
            position=self.t["geometry_msgs/msg/Point"](x=p[0], y=p[1], z=p[2]),
            orientation=self.t["geometry_msgs/msg/Quaternion"](
                x=0.0, y=0.0, z=math.sin(p[5] / 2), w=math.cos(p[5] / 2)))

    def twist(self, speeds: tuple[str, ...], u: Iterable[float]) -> Message:
        v = [0.0] * 6
        for name, value in zip(speeds, u, strict=True):
            v[TWIST_SLOT[name]] = float(value)
        vec = self.t["geometry_msgs/msg/Vector3"]
        return self.t["geometry_msgs/msg/Twist"](linear=vec(x=v[0], y=v[1], z=v[2]),
                                                  angular=vec(x=v[3], y=v[4], z=v[5]))

    def odometry(self, t: float, child: str, x: Iterable[float], P: np.ndarray | None,
                 speeds: tuple[str, ...], u: Iterable[float]) -> Message:
        cov = np.zeros(36)
        if P is not None:
            for a, sa in enumerate(self.states):
                for b, sb in enumerate(self.states):
                    cov[6 * POSE_SLOT[sa] + POSE_SLOT[sb]] = P[a, b]
        return self.t["nav_msgs/msg/Odometry"](
            header=self.header(t, OBSERVER), child_frame_id=child,
            pose=self.t["geometry_msgs/msg/PoseWithCovariance"](pose=self.pose(x),
                                                                 covariance=cov),
            twist=self.t["geometry_msgs/msg/TwistWithCovariance"](twist=self.twist(speeds, u),
                                                                   covariance=np.zeros(36)))

    def pose_stamped(self, t: float, x: Iterable[float]) -> Message:
        return self.t["geometry_msgs/msg/PoseStamped"](header=self.header(t, OBSERVER),
                                                       pose=self.pose(x))

    def path(self, t: float, dt: float, plan: np.ndarray) -> Message:
        return self.t["nav_msgs/msg/Path"](
            header=self.header(t, OBSERVER),
            poses=[self.pose_stamped(t + j * dt, x) for j, x in enumerate(plan)])

    def range_bearing(self, t: float, y: Iterable[float]) -> Message:
        y = list(map(float, y)) + [0.0] * 3
        return self.t[RANGE_BEARING](header=self.header(t, OBSERVER), range=y[0], bearing=y[1],
                                     elevation=y[2])

    def tf(self, t: float, pose: Iterable[float]) -> Message:
        x, y, z, yaw = map(float, pose)
        tr = self.t["geometry_msgs/msg/Transform"](
            translation=self.t["geometry_msgs/msg/Vector3"](x=x, y=y, z=z),
            rotation=self.t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2),
                                                            w=math.cos(yaw / 2)))
        return self.t["tf2_msgs/msg/TFMessage"](transforms=[
            self.t["geometry_msgs/msg/TransformStamped"](header=self.header(t, WORLD),
                                                         child_frame_id=OBSERVER,
                                                         transform=tr)])


def write_bag(log: Log, path: Path) -> Path:
    """Writes the run's rosbag2 (MCAP) into the new directory path; returns it. A failure
    leaves nothing behind."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    path = Path(path)
    check_bag_dir(path)
    spec = log.spec
    models = team_models(spec)
    layout = team_layout(models)
    store = typestore()
    msg = _Messages(store, layout.states)
    steps, dt = log.u.shape[0], float(spec.dt)
    y_valid = log.inputs.get("y_valid")
    y = log.inputs.get("y")
    world = observer_poses(models[0], log.t)
    try:
        with Writer(path, version=8, storage_plugin=StoragePlugin.MCAP) as writer:
            conns: dict[str, Any] = {}

            def write(topic: str, message: Message, t: float) -> None:
                if topic not in conns:
                    conns[topic] = writer.add_connection(topic, message.__msgtype__,
                                                         typestore=store)
                writer.write(conns[topic], int(round(t * 1e9)),
                             store.serialize_cdr(message, message.__msgtype__))

            for k, t in enumerate(log.t):
                t = float(t)
                write("/tf", msg.tf(t, world[k]), t)
                for i, m in enumerate(models):
                    u = log.u[k, i, :m.nu] if k < steps else np.zeros(m.nu)
                    child = f"{m.name}/base_link"
                    write(f"/{m.name}/ground_truth",
                          msg.odometry(t, child, log.x_true[k, i], None, m.speeds, u), t)
                    write(f"/{m.name}/estimate",
                          msg.odometry(t, child, log.x_est[k, i], log.P_est[k, i], m.speeds, u),
                          t)
                    write(f"/{m.name}/reference", msg.pose_stamped(t, log.x_ref[k, i]), t)
                    if y is not None and (y_valid is None or y_valid[k, i]):
                        write(f"/{m.name}/range_bearing", msg.range_bearing(t, y[k, i, :m.ny]), t)
                    if k < steps:
                        write(f"/{m.name}/cmd_vel", msg.twist(m.speeds, u), t)
                        if log.plans is not None:
                            write(f"/{m.name}/plan", msg.path(t, dt, log.plans[k, i]), t)
    except BaseException:
        shutil.rmtree(path, ignore_errors=True)
        raise
    return path
