"""What the field processes say to each other over DDS: ROS 2-compatible topic names and
message types, the quality of service, and the conversions between the team's speed and state
vectors and the messages.

ROS 2 maps a topic `/R1/cmd_vel` to the DDS topic `rt/R1/cmd_vel` and a message type
`geometry_msgs/msg/Twist` to the DDS type `geometry_msgs::msg::dds_::Twist_`, serialised as
XCDR1 (plain CDR, as rmw_cyclonedds_cpp does); the types here have the same names, member order
and member types, so a ROS 2 graph on the same DDS domain sees the topics (`ros2 topic echo
/R1/cmd_vel geometry_msgs/msg/Twist`). The measurement has a type of its own,
`mrsgen_msgs/msg/RangeBearing` (its .msg text is `RANGE_BEARING_MSG`).

Stamps (`header.stamp`) are the team's clock (seconds since the run started, as a ROS graph
with use_sim_time): with `--speed X` team time runs X times faster than the wall clock.
"""


import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import cyclonedds.idl.annotations as annotate
from cyclonedds.core import Policy, Qos
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float64, int32, sequence, uint32

from ..problems import node

#: the namespace of the observing robot's topics (its odometry)
OBSERVER = node.OBSERVER
#: the .msg texts of the types of `mrsgen_msgs` (the C node's ros2_msgs.idl has them for DDS)
RANGE_BEARING_MSG = node.RANGE_BEARING_MSG
STATION_DIAGNOSTICS_MSG = node.STATION_DIAGNOSTICS_MSG
#: the station node's diagnostics topic
DIAGNOSTICS = node.DIAGNOSTICS_TOPIC


def _z36() -> list[float]:
    return [0.0] * 36


@dataclass
@annotate.final
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
@annotate.final
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
@annotate.final
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
@annotate.final
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@dataclass
@annotate.final
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
@annotate.final
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@dataclass
@annotate.final
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@dataclass
@annotate.final
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose = field(default_factory=Pose)
    covariance: array[float64, 36] = field(default_factory=_z36)  # type: ignore[type-arg, valid-type, assignment]


@dataclass
@annotate.final
class TwistWithCovariance(IdlStruct,
                          typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist = field(default_factory=Twist)
    covariance: array[float64, 36] = field(default_factory=_z36)  # type: ignore[type-arg, valid-type, assignment]


@dataclass
@annotate.final
class Odometry(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    """nav_msgs/msg/Odometry, the whole layout."""

    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = field(default_factory=TwistWithCovariance)


@dataclass
@annotate.final
class RangeBearing(IdlStruct, typename="mrsgen_msgs::msg::dds_::RangeBearing_"):
    """mrsgen_msgs/msg/RangeBearing (RANGE_BEARING_MSG)."""

    header: Header = field(default_factory=Header)
    range: float64 = 0.0
    bearing: float64 = 0.0
    elevation: float64 = 0.0


@dataclass
@annotate.final
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)


@dataclass
@annotate.final
class Path(IdlStruct, typename="nav_msgs::msg::dds_::Path_"):
    """nav_msgs/msg/Path: the station node's plans (rt/<robot>/plan)."""

    header: Header = field(default_factory=Header)
    poses: sequence[PoseStamped] = field(default_factory=list)  # type: ignore[type-arg, assignment]


@dataclass
@annotate.final
class StationDiagnostics(IdlStruct, typename="mrsgen_msgs::msg::dds_::StationDiagnostics_"):
    """mrsgen_msgs/msg/StationDiagnostics (STATION_DIAGNOSTICS_MSG)."""

    header: Header = field(default_factory=Header)
    sample: uint32 = 0
    control_status: int32 = 0
    prepare_status: int32 = 0
    estimator_status: sequence[int32] = field(default_factory=list)  # type: ignore[type-arg, assignment]
    lost: sequence[bool] = field(default_factory=list)  # type: ignore[type-arg, assignment]
    replans: uint32 = 0
    control_failures: uint32 = 0
    estimator_failures: uint32 = 0
    capped_samples: uint32 = 0
    deadline_misses: uint32 = 0
    step_ms: float64 = 0.0
    prepare_ms: float64 = 0.0
    work_ms: float64 = 0.0
    latency_ms: float64 = 0.0
    wait_ms: float64 = 0.0


# --- names
def cmd_vel(robot: str) -> str:
    """The station's speed commands to robot (geometry_msgs/msg/Twist)."""
    return f"rt/{robot}/cmd_vel"


def odom(robot: str) -> str:
    """Robot's odometry (nav_msgs/msg/Odometry): its speeds measured over the last sample."""
    return f"rt/{robot}/odom"


def range_bearing(robot: str) -> str:
    """The observing robot's measurement of robot (mrsgen_msgs/msg/RangeBearing)."""
    return f"rt/{robot}/range_bearing"


def estimate(robot: str) -> str:
    """The station node's estimate of robot (nav_msgs/msg/Odometry, with its covariance)."""
    return f"rt/{robot}/estimate"


def plan(robot: str) -> str:
    """The station node's plan of robot (nav_msgs/msg/Path)."""
    return f"rt/{robot}/plan"


def ground_truth(robot: str) -> str:
    """Simulation only (as a simulator's ground-truth plugin or a motion capture): robot's
    true pose in the observing robot's frame (nav_msgs/msg/Odometry), what the sensor measures.
    No faults: it stands for the physics."""
    return f"rt/{robot}/ground_truth"


def topic_table(robots: list[str]) -> list[tuple[str, str, str, str]]:
    """(topic, type, from, to) of every topic of a team."""
    rows = []
    for r in robots:
        rows += [(cmd_vel(r), "geometry_msgs/msg/Twist", "station", r),
                 (odom(r), "nav_msgs/msg/Odometry", r, "station"),
                 (range_bearing(r), "mrsgen_msgs/msg/RangeBearing", "sensor", "station"),
                 (ground_truth(r), "nav_msgs/msg/Odometry", r, "sensor")]
    rows.append((odom(OBSERVER), "nav_msgs/msg/Odometry", "sensor", "station"))
    return rows


# --- quality of service: best effort (unacknowledged), as the paper's link
def qos(depth: int = 16) -> Qos:
    """Every topic's QoS: best effort, keep last, volatile, plain CDR (as rmw_cyclonedds)."""
    return Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(depth),
               Policy.Durability.Volatile,
               Policy.DataRepresentation(use_cdrv0_representation=True))


# --- stamps
def stamp(t: float) -> Time:
    """A ROS Time of team seconds t (nanoseconds rounded, never a full second)."""
    sec = math.floor(t)
    nanosec = min(int(round((t - sec) * 1e9)), 999_999_999)
    return Time(sec=int(sec), nanosec=nanosec)


def seconds(time: Time) -> float:
    """Team seconds of a ROS Time."""
    return time.sec + time.nanosec * 1e-9


def header(t: float, frame_id: str) -> Header:
    """A stamped header in frame_id."""
    return Header(stamp=stamp(t), frame_id=frame_id)


# --- speeds <-> Twist: vx, vy, vz -> linear.x, .y, .z; wz -> angular.z
LINEAR = {"vx": "x", "vy": "y", "vz": "z"}


def twist(names: tuple[str, ...], values: Iterable[float]) -> Twist:
    """A Twist of the speeds `values` named `names`."""
    msg = Twist()
    for n, v in zip(names, values, strict=True):
        if n == "wz":
            msg.angular.z = float(v)
        else:
            setattr(msg.linear, LINEAR[n], float(v))
    return msg


def speeds(names: tuple[str, ...], msg: Twist) -> list[float]:
    """The speeds `names` of a Twist, in that order."""
    return [float(msg.angular.z) if n == "wz" else float(getattr(msg.linear, LINEAR[n]))
            for n in names]


#: a speed's place in the 6 x 6 twist covariance (x, y, z, rotation about x, y, z)
TWIST_INDEX = {"vx": 0, "vy": 1, "vz": 2, "wz": 5}


def odometry(t: float, frame: str, child: str, names: tuple[str, ...], values: Iterable[float],
             sigmas: Iterable[float] | None = None,
             pose: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)) -> Odometry:
    """An Odometry message: the speeds `values` (and their sigmas on the twist covariance's
    diagonal) and a planar pose (x, y, z, yaw)."""
    msg = Odometry(header=header(t, frame), child_frame_id=child)
    msg.twist.twist = twist(names, values)
    if sigmas is not None:
        cov = _z36()
        for n, s in zip(names, sigmas, strict=True):
            i = TWIST_INDEX[n]
            cov[7 * i] = float(s) ** 2
        msg.twist.covariance = cov  # type: ignore[assignment]
    x, y, z, yaw = pose
    msg.pose.pose.position = Point(x=float(x), y=float(y), z=float(z))
    msg.pose.pose.orientation = Quaternion(z=math.sin(yaw / 2), w=math.cos(yaw / 2))
    return msg


def pose_of(msg: Odometry, states: tuple[str, ...]) -> list[float]:
    """The state vector (x, y[, z], phi) of an Odometry message's pose."""
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    yaw = 2.0 * math.atan2(q.z, q.w)
    yaw = math.atan2(math.sin(yaw), math.cos(yaw))
    values = {"x": p.x, "y": p.y, "z": p.z, "phi": yaw}
    return [float(values[s]) for s in states]


def pose_tuple(states: tuple[str, ...], x: Iterable[float]) -> tuple[float, float, float, float]:
    """(x, y, z, yaw) of a state vector."""
    s = dict(zip(states, (float(v) for v in x), strict=True))
    return s["x"], s["y"], s.get("z", 0.0), s["phi"]
