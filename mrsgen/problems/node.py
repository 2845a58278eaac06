"""The package's station node (node.c, `<name>_node`): the station on a DDS network with ROS 2's
topics. This module gives the numbers its glue is rendered with: the robots and their topics,
where each speed sits in a geometry_msgs/Twist, where each state sits in a pose and its
covariance, the sample time and the defaults of its options. It decides nothing: the policy is
the station's (c_runtime/mrs_station.inc, mrs_station_lost.inc).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..model import team_layout, team_models
from ..spec import Spec
from .station import LOST_AFTER

#: a speed's place in a Twist (linear x, y, z, angular x, y, z), and in its 6 x 6 covariance
TWIST_SLOT = {"vx": 0, "vy": 1, "vz": 2, "wz": 5}
#: a state's place in a pose (x, y, z, then roll, pitch, yaw) and its 6 x 6 covariance
POSE_SLOT = {"x": 0, "y": 1, "z": 2, "phi": 5}
#: the observing robot's namespace (rt/observer/odom), the frame of every pose
OBSERVER = "observer"
#: the station's diagnostics (mrsgen_msgs/msg/StationDiagnostics)
DIAGNOSTICS_TOPIC = "rt/station/diagnostics"
#: the fraction of a sample the station waits for its data (mrsgen field --window)
WINDOW = 0.5
#: the .msg texts of the package `mrsgen_msgs` (ros2_msgs.idl has the same types for DDS)
RANGE_BEARING = "mrsgen_msgs/msg/RangeBearing"
RANGE_BEARING_MSG = """\
# The observing robot's measurement of one observed robot (eq. 4 of the paper).
std_msgs/Header header   # stamp: when it was measured; frame_id: "observer"
float64 range            # m
float64 bearing          # rad, in (-pi, pi]
float64 elevation        # rad (aerial robots; 0 for ground robots)
"""
STATION_DIAGNOSTICS = "mrsgen_msgs/msg/StationDiagnostics"
STATION_DIAGNOSTICS_MSG = """\
# The station after each sample (the station node publishes it on rt/station/diagnostics).
std_msgs/Header header   # stamp: the sample's t_k (team time); frame_id: "observer"
uint32 sample            # k
int32 control_status     # the package's status codes (<name>_status.h)
int32 prepare_status
int32[] estimator_status # per robot, in team order
bool[] lost              # per robot: true while the station holds it lost
uint32 replans           # counts since the start
uint32 control_failures
uint32 estimator_failures
uint32 capped_samples
uint32 deadline_misses   # samples not done before the next one's time
float64 step_ms          # the C step (estimators, NMPC feedback), measured inside C
float64 prepare_ms       # the C prepare
float64 work_ms          # wall ms from the sample's start to its prepare's end
float64 latency_ms       # wall ms from the start (last input, or window end) to commands sent
float64 wait_ms          # team ms from t_k to the sample's start
"""


@dataclass(frozen=True)
class NodeProblem:
    template: ClassVar[str] = "node"
    name: str
    robots: tuple[str, ...]
    speed_slots: tuple[tuple[int, ...], ...]   # per robot: each own speed's Twist slot
    observer_slots: tuple[int, ...]            # the observer's speeds' Twist slots (xi's order)
    state_slots: tuple[int, ...]               # per team state: its pose slot
    nu: int                                    # the most speeds of a robot (the arrays' stride)
    default_estimate: str                      # "mhe" or "ekf": the spec's
    steps: int                                 # samples 0..steps by default (the spec's)
    dt: float
    lost_after: int
    window: float
    observer: str = OBSERVER
    diagnostics_topic: str = DIAGNOSTICS_TOPIC


def node_problem(spec: Spec) -> NodeProblem:
    """The station node's IR: its topics, slots and numbers (node.c.j2 renders them)."""
    models = team_models(spec)
    layout = team_layout(models)
    return NodeProblem(
        name=spec.name, robots=tuple(m.name for m in models),
        speed_slots=tuple(tuple(TWIST_SLOT[s] for s in m.speeds) for m in models),
        observer_slots=tuple(TWIST_SLOT[s] for s in models[0].observer_speeds),
        state_slots=tuple(POSE_SLOT[s] for s in layout.states),
        nu=layout.nu_max, default_estimate=spec.estimator.kind, steps=spec.steps,
        dt=float(spec.dt), lost_after=LOST_AFTER, window=WINDOW)
