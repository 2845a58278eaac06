"""The Python station process (`mrsgen field --station python`): the generated station (every
robot's estimator and the team's NMPC, in C, through cffi) on what comes over the network, and
the commands back on `rt/<robot>/cmd_vel`. The C node (`<name>_node`, mrsgen.field.node) does the
same in one C program; this one is the reference it is compared with.

Sample k at team time t_k = k dt: the station takes what has come for t_k (each robot's
measurement, its odometry over the last sample, the observing robot's odometry) as soon as all
of it is there, or at t_k + window with what is there; from then on it never waits on the
network: the C step, the commands sent, the estimates read, the C prepare. Anything that comes
for a sample already taken is late (counted, not used). A sample whose work ends after t_{k+1}
is a deadline miss.

Every decision is the C station's (c_runtime/mrs_station_lost.inc): this process tells it
every message it hears of a robot (`heard`, late ones too) and every observer odometry
(`observer_odometry`: the newest of any age stands in for a missing one); the C reports a robot
unheard for the timeout lost, tells its estimator it stands still with a widened speed noise,
and finds it when it is heard again. The process only stops waiting for a lost robot's data.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..loop import StationRecord, data_counts, station_counts, still_samples
from ..model import team_layout
from . import topics

if TYPE_CHECKING:
    from cyclonedds.sub import DataReader

    from ..model import RobotModel
    from ..runtime.station import Station

U, Y, XI = "u:", "y:", "xi"


class Inbox:
    """Stamped messages by source (key) and sample (k = round(stamp / dt)): put as they come,
    taken a sample at a time; a message for a sample already taken is late (counted, dropped)."""

    def __init__(self, dt: float, keys: list[str]):
        self.dt = float(dt)
        self.filed: dict[str, dict[int, object]] = {key: {} for key in keys}
        self.received = dict.fromkeys(keys, 0)
        self.late = dict.fromkeys(keys, 0)
        self.ages: dict[str, list[float]] = {key: [] for key in keys}
        self.taken = -1

    def put(self, key: str, stamp: float, value: object, now: float | None = None) -> None:
        """A message stamped `stamp` (team s), received at `now` (its age is recorded)."""
        self.received[key] += 1
        if now is not None:
            self.ages[key].append(now - stamp)
        k = int(round(stamp / self.dt))
        if k <= self.taken:
            self.late[key] += 1
            return
        self.filed[key][k] = value

    def has(self, key: str, k: int) -> bool:
        """Whether sample k's message of key has come."""
        return k in self.filed[key]

    def take(self, k: int) -> dict[str, object]:
        """Sample k's messages (None where one has not come); earlier ones are dropped."""
        out = {key: filed.pop(k, None) for key, filed in self.filed.items()}
        for filed in self.filed.values():
            for j in [j for j in filed if j < k]:
                del filed[j]
        self.taken = k
        return out


def expected_keys(k: int, names: list[str], lost: list[bool]) -> list[str]:
    """What sample k waits for: the measurement and odometry of every robot the C station does
    not hold lost, the observer's odometry (no odometry at the first sample)."""
    keys = [Y + n for n, gone in zip(names, lost, strict=True) if not gone]
    if k:
        keys += [U + n for n, gone in zip(names, lost, strict=True) if not gone] + [XI]
    return keys


def station_inputs(data: dict[str, Any], models: list[RobotModel]
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The C station's inputs of a sample from its messages: y (M, ny), y_valid (M,),
    u_odometry (M, nu), odometry_valid (M,: the robot's own came). The observer's odometry is
    not among them: every observer message goes to the station as it comes
    (`observer_odometry`), and the newest stands in; so do the lost robots' rows (the C's
    policy)."""
    M, layout = len(models), team_layout(models)
    y = np.zeros((M, layout.ny_max))   # each robot's own first (model.TeamLayout)
    y_valid = np.zeros(M, dtype=bool)
    u = np.zeros((M, layout.nu_max))
    odo_valid = np.zeros(M, dtype=bool)
    for i, m in enumerate(models):
        msg = data.get(Y + m.name)
        if msg is not None:
            y[i, :m.ny] = [msg.range, msg.bearing, msg.elevation][:m.ny]
            y_valid[i] = True
        msg = data.get(U + m.name)
        if msg is not None:
            u[i, :m.nu] = topics.speeds(m.speeds, msg.twist.twist)
            odo_valid[i] = True
    return y, y_valid, u, odo_valid


class LostEvents:
    """The C station's lost and found robots as events, read after every step:
    {"robot", "lost_at_s", "last_heard_s", "last_known"} and {"robot", "found_at_s"}."""

    def __init__(self, names: list[str]):
        self.names = names
        self.lost = [False] * len(names)
        self.events: list[dict[str, Any]] = []

    def update(self, station: Station, x_est: np.ndarray) -> None:
        """Reads the station after a step (x_est: its estimate then)."""
        for i, name in enumerate(self.names):
            state = station.lost(i)
            if state["lost"] == self.lost[i]:
                continue
            self.lost[i] = state["lost"]
            if state["lost"]:
                self.events.append({"robot": name, "lost_at_s": state["changed_at_s"],
                                    "last_heard_s": state["last_heard_s"],
                                    "last_known": np.asarray(x_est[i]).tolist()})
            else:
                self.events.append({"robot": name, "found_at_s": state["changed_at_s"]})


def main(config_path: str) -> None:
    """The Python station process: the generated station fed from DDS, sample by sample."""
    from pathlib import Path

    from ..model import team_models
    from ..runtime.package import Package
    from ..spec import load_spec
    from .clock import TeamClock
    from .process import Child, wait_ns

    child = Child(config_path, "station")
    cfg = child.config
    spec = load_spec(cfg["spec_path"])
    models = team_models(spec)
    names = [m.name for m in models]
    layout = team_layout(models)
    M = len(models)
    dt, steps = float(cfg["dt"]), int(cfg["steps"])
    window = float(cfg["window_s"])
    station = Package(spec, Path(cfg["package_dir"]), Path(cfg["library"])).station()
    station.set_lost_after(int(cfg["timeout_samples"]))

    readers: dict[str, DataReader[Any]] = {}
    for n in names:
        readers[U + n] = child.reader(topics.odom(n), topics.Odometry)
        readers[Y + n] = child.reader(topics.range_bearing(n), topics.RangeBearing)
    readers[XI] = child.reader(topics.odom(topics.OBSERVER), topics.Odometry)
    robot_of = {U + n: i for i, n in enumerate(names)} | {Y + n: i for i, n in enumerate(names)}
    xi_names = models[0].observer_speeds
    writers = [child.writer(topics.cmd_vel(n), topics.Twist) for n in names]
    waitset = child.waitset(list(readers.values()))
    inbox = Inbox(dt, list(readers))
    events = LostEvents(names)
    clock = TeamClock(child.ready_and_wait_start(), float(cfg["speed"]))
    sent_commands = [0] * M   # their faults are injected where they arrive (the robots)

    record = StationRecord(steps, M, layout.nx, layout.nu_max, spec.controller.horizon)
    y_log = np.zeros((steps + 1, M, layout.ny_max))
    started, sent, finished = (np.zeros(steps + 1) for _ in range(3))
    y_valid_log = np.zeros((steps + 1, M), dtype=bool)
    odo_valid_log = np.zeros((steps + 1, M), dtype=bool)

    def drain() -> None:
        for key, reader in readers.items():
            for msg in reader.take(N=64):
                if not hasattr(msg, "header"):
                    continue
                stamp = topics.seconds(msg.header.stamp)
                inbox.put(key, stamp, msg, clock.now())
                if key == XI:
                    station.observer_odometry(stamp, topics.speeds(xi_names, msg.twist.twist))
                else:
                    station.heard(robot_of[key], stamp)

    def wait_until(t: float, done: Callable[..., bool] | None = None) -> None:
        drain()
        while not (done is not None and done()):
            left = t - clock.now()
            if left <= 0:
                break
            waitset.wait(wait_ns(clock.wall_span(left)))
            drain()

    misses = 0
    for k in range(steps + 1):
        t_k = k * dt
        wait_until(t_k)
        expected = expected_keys(k, names, events.lost)
        wait_until(t_k + window, lambda expected=expected, k=k:
                   all(inbox.has(key, k) for key in expected))
        started[k] = clock.now()
        y, y_valid, u_odo, odo_valid = station_inputs(inbox.take(k), models)
        u = None
        if k < steps:
            u = station.step(t_k, y, y_valid, u_odo, None, odometry_valid=odo_valid)
            for i, m in enumerate(models):
                writers[i].write(topics.twist(m.speeds, u[i][:m.nu]))
                sent_commands[i] += 1
        else:
            station.estimate(y, y_valid, u_odo, None, odometry_valid=odo_valid)
        sent[k] = clock.now()
        record.stepped(k, station, u)
        events.update(station, record.x_est[k])
        y_log[k], y_valid_log[k] = y, y_valid
        odo_valid_log[k] = odo_valid | np.array(events.lost)   # a lost robot's row stands in
        if k < steps:
            record.prepare(k, station)
        finished[k] = clock.now()
        if k < steps and finished[k] > t_k + dt:
            misses += 1
        child.check_parent()
    wait_until(float(cfg["station_end_s"]))
    child.write_result({
        "x_est": record.x_est.tolist(), "P_est": record.P_est.tolist(), "u": record.u.tolist(),
        "y": y_log.tolist(), "plans": record.plans.tolist(),
        "estimator_status": record.estimator_status.tolist(),
        "controller_status": record.controller_status.tolist(),
        "timing_s": {key: v.tolist() for key, v in record.timing_s.items()},
        "started_s": started.tolist(), "sent_s": sent.tolist(), "finished_s": finished.tolist(),
        "y_valid": y_valid_log.tolist(), "odometry_valid": odo_valid_log.tolist(),
        "deadline_misses": misses,
        **station_counts(station),
        "still_samples": still_samples(station, names),
        **data_counts(station, names),
        "lost_events": events.events,
        "links": {**{f"{n}/cmd_vel": {"sent": c} for n, c in zip(names, sent_commands,
                                                                   strict=True)},
                  **{_link_name(key, names): {"received": inbox.received[key],
                                              "late": inbox.late[key],
                                              "ages_s": inbox.ages[key]} for key in readers}},
    })


def _link_name(key: str, names: list[str]) -> str:
    if key == XI:
        return f"{topics.OBSERVER}/odom"
    kind, name = key.split(":")
    return f"{name}/odom" if kind + ":" == U else f"{name}/range_bearing"
