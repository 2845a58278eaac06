"""The field's DDS topics: ROS 2 names, type names and the byte layout rmw_cyclonedds_cpp
uses (XCDR1, little endian), and the conversions between speed/state vectors and messages."""

import math
import struct

import pytest

pytest.importorskip("cyclonedds")

from mrsgen.field import topics  # noqa: E402


class Cdr:
    """Plain CDR (XCDR1) little endian, aligned from the start of the payload."""

    def __init__(self):
        self.out = bytearray()

    def _align(self, n: int) -> None:
        self.out += b"\0" * (-len(self.out) % n)

    def i32(self, v):
        self._align(4)
        self.out += struct.pack("<i", v)

    def u32(self, v):
        self._align(4)
        self.out += struct.pack("<I", v)

    def f64(self, *vs):
        for v in vs:
            self._align(8)
            self.out += struct.pack("<d", v)

    def string(self, s: str):
        data = s.encode() + b"\0"
        self.u32(len(data))
        self.out += data

    def payload(self) -> bytes:
        return b"\x00\x01\x00\x00" + bytes(self.out)


def test_ros2_names():
    assert topics.cmd_vel("R1") == "rt/R1/cmd_vel"
    assert topics.odom("R1") == "rt/R1/odom"
    assert topics.range_bearing("R2") == "rt/R2/range_bearing"
    assert topics.odom(topics.OBSERVER) == "rt/observer/odom"
    assert topics.Twist.__idl_typename__ == "geometry_msgs::msg::dds_::Twist_"
    assert topics.Odometry.__idl_typename__ == "nav_msgs::msg::dds_::Odometry_"
    assert topics.Header.__idl_typename__ == "std_msgs::msg::dds_::Header_"
    assert topics.RangeBearing.__idl_typename__ == "mrsgen_msgs::msg::dds_::RangeBearing_"
    table = topics.topic_table(["A", "B"])
    assert len(table) == 9 and ("rt/A/cmd_vel", "geometry_msgs/msg/Twist", "station", "A") in table


def test_twist_is_six_doubles_as_in_ros2():
    msg = topics.twist(("vx", "wz"), [0.3, -0.2])
    c = Cdr()
    c.f64(0.3, 0.0, 0.0, 0.0, 0.0, -0.2)
    assert msg.serialize() == c.payload()
    assert topics.Twist.deserialize(c.payload()) == msg
    aerial = topics.twist(("vx", "vy", "vz", "wz"), [1, 2, 3, 4])
    assert topics.speeds(("vx", "vy", "vz", "wz"), aerial) == [1, 2, 3, 4]
    assert (aerial.linear.y, aerial.linear.z, aerial.angular.z) == (2, 3, 4)


def test_odometry_has_the_whole_nav_msgs_layout():
    msg = topics.odometry(12.25, "R1/odom", "R1/base_link", ("vx", "wz"), [0.4, 0.1],
                          sigmas=[0.01, 0.1], pose=(1.0, 2.0, 0.0, 0.5))
    c = Cdr()
    c.i32(12)
    c.u32(250_000_000)
    c.string("R1/odom")
    c.string("R1/base_link")
    c.f64(1.0, 2.0, 0.0, 0.0, 0.0, math.sin(0.25), math.cos(0.25))
    c.f64(*[0.0] * 36)
    c.f64(0.4, 0.0, 0.0, 0.0, 0.0, 0.1)
    cov = [0.0] * 36
    cov[0], cov[35] = 0.01**2, 0.1**2
    c.f64(*cov)
    assert msg.serialize() == c.payload()
    back = topics.Odometry.deserialize(c.payload())
    assert topics.seconds(back.header.stamp) == pytest.approx(12.25)
    assert topics.pose_of(back, ("x", "y", "phi")) == pytest.approx([1.0, 2.0, 0.5])
    assert topics.speeds(("vx", "wz"), back.twist.twist) == pytest.approx([0.4, 0.1])


def test_range_bearing_layout_and_msg_text():
    msg = topics.RangeBearing(header=topics.header(0.1, "observer"), range=2.0, bearing=-0.5,
                              elevation=0.25)
    c = Cdr()
    c.i32(0)
    c.u32(100_000_000)
    c.string("observer")
    c.f64(2.0, -0.5, 0.25)
    assert msg.serialize() == c.payload()
    fields = [ln.split()[:2] for ln in topics.RANGE_BEARING_MSG.splitlines()
              if ln and not ln.startswith("#")]
    assert fields == [["std_msgs/Header", "header"], ["float64", "range"],
                      ["float64", "bearing"], ["float64", "elevation"]]


@pytest.mark.parametrize("t", [0.0, 0.1, 1.9999999996, 65.0, 1234.5678])
def test_stamps_round_trip(t):
    s = topics.stamp(t)
    assert 0 <= s.nanosec < 1_000_000_000
    assert topics.seconds(s) == pytest.approx(t, abs=1e-9)


def test_best_effort_unacknowledged_and_xcdr1():
    from cyclonedds.core import Policy

    q = topics.qos()
    assert q[Policy.Reliability] == Policy.Reliability.BestEffort
    assert q[Policy.Durability] == Policy.Durability.Volatile
    assert q[Policy.DataRepresentation].use_cdrv0_representation


def rosbags_store():
    pytest.importorskip("rosbags")
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    store.register(get_types_from_msg(topics.RANGE_BEARING_MSG, "mrsgen_msgs/msg/RangeBearing"))
    store.register(get_types_from_msg(topics.STATION_DIAGNOSTICS_MSG,
                                      "mrsgen_msgs/msg/StationDiagnostics"))
    return store


def as_rosbags(store, msg, msgtype: str):
    """The same message as rosbags' type, field by field (its field definitions)."""
    import numpy as np

    dtypes = {"float64": np.float64, "int32": np.int32, "bool": np.bool_}
    fields = {}
    for name, (node, info) in store.fielddefs[msgtype][1]:
        value = getattr(msg, name)
        if node.name == "NAME":
            fields[name] = as_rosbags(store, value, info)
        elif node.name in ("ARRAY", "SEQUENCE") and info[0][0].name == "NAME":
            fields[name] = [as_rosbags(store, v, info[0][1]) for v in value]
        elif node.name in ("ARRAY", "SEQUENCE"):
            fields[name] = np.array(value, dtype=dtypes[info[0][1][0]])
        else:
            fields[name] = value
    return store.types[msgtype](**fields)


def test_every_field_topics_bytes_are_rosbags_serialisation():
    """The DDS payloads (the wheel's XCDR1, the C node's types are the same IDL) equal ROS 2's
    CDR as `rosbags` (an independent implementation) writes it, for every message type."""
    store = rosbags_store()
    pose = topics.Pose(position=topics.Point(x=1.0, y=-2.0, z=0.5),
                       orientation=topics.Quaternion(z=math.sin(0.3), w=math.cos(0.3)))
    cases = [
        (topics.twist(("vx", "vy", "wz"), [0.3, -0.1, 0.2]), "geometry_msgs/msg/Twist"),
        (topics.odometry(3.5, "R1/odom", "R1/base_link", ("vx", "wz"), [0.4, 0.1],
                         sigmas=[0.01, 0.1], pose=(1.0, 2.0, 0.0, 0.5)),
         "nav_msgs/msg/Odometry"),
        (topics.RangeBearing(header=topics.header(0.1, "observer"), range=2.0, bearing=-0.5,
                             elevation=0.25), "mrsgen_msgs/msg/RangeBearing"),
        (topics.PoseStamped(header=topics.header(1.2, "observer"), pose=pose),
         "geometry_msgs/msg/PoseStamped"),
        (topics.Path(header=topics.header(1.2, "observer"),
                     poses=[topics.PoseStamped(header=topics.header(1.2 + 0.1 * j, "observer"),
                                               pose=pose) for j in range(3)]),
         "nav_msgs/msg/Path"),
        (topics.StationDiagnostics(header=topics.header(2.0, "observer"), sample=20,
                                   control_status=0, prepare_status=0,
                                   estimator_status=[0, 12], lost=[False, True], replans=1,
                                   control_failures=0, estimator_failures=2, capped_samples=3,
                                   deadline_misses=0, step_ms=0.1, prepare_ms=0.05, work_ms=0.2,
                                   latency_ms=0.12, wait_ms=3.0),
         "mrsgen_msgs/msg/StationDiagnostics"),
    ]
    for msg, msgtype in cases:
        theirs = store.serialize_cdr(as_rosbags(store, msg, msgtype), msgtype)
        assert msg.serialize() == bytes(theirs), msgtype
