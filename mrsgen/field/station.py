"""The station process: the generated station (every robot's estimator and the team's NMPC, in
C) on what comes over the network, and the commands back on `rt/<robot>/cmd_vel`.

Sample k at team time t_k = k dt: the station takes what has come for t_k (each robot's
measurement, its odometry over the last sample, the observing robot's odometry) as soon as all
of it is there, or at t_k + window with what is there; from then on it never waits on the
network: the C step (an estimator prediction for a missing measurement, the odometry held for a
missing one), the commands sent, the estimates read, the C prepare. Anything that comes for a
sample already taken is late (counted, not used, but for the newest observer odometry, which
stands in for a missing one). A sample whose work ends after t_{k+1} is a
deadline miss.

A robot the station has heard nothing from (odometry or measurement, in time or late) for
`timeout` (team s) is reported lost. A robot's watchdog stops it after the same timeout without
commands, so from then on its estimator is told it stands still: zero speeds as its odometry,
with a noise of half its speed limits (`set_noise`: its covariance, and the collision margins
the C station keeps from it, grow to the spec's max_margin within a few samples), moved only by
the observer's planned speeds; the station no longer waits for its data. Heard again, it is
found: the spec's noise again.
"""

from __future__ import annotations

import numpy as np

from ..loop import station_counts, still_samples
from ..model import team_layout
from ..problems.base import measurement_sigmas, odometry_sigmas
from . import topics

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
        #: the newest message of each source, late or not: (its sample, the message)
        self.newest: dict[str, tuple[int, object]] = {}
        self.taken = -1

    def put(self, key: str, stamp: float, value, now: float | None = None) -> None:
        """A message stamped `stamp` (team s), received at `now` (its age is recorded)."""
        self.received[key] += 1
        if now is not None:
            self.ages[key].append(now - stamp)
        k = int(round(stamp / self.dt))
        if key not in self.newest or k > self.newest[key][0]:
            self.newest[key] = (k, value)
        if k <= self.taken:
            self.late[key] += 1
            return
        self.filed[key][k] = value

    def has(self, key: str, k: int) -> bool:
        return k in self.filed[key]

    def heard(self, key: str) -> int:
        """The newest sample any message of key was for (-1: none yet)."""
        return self.newest[key][0] if key in self.newest else -1

    def take(self, k: int) -> dict[str, object]:
        """Sample k's messages (None where one has not come); earlier ones are dropped."""
        out = {key: filed.pop(k, None) for key, filed in self.filed.items()}
        for filed in self.filed.values():
            for j in [j for j in filed if j < k]:
                del filed[j]
        self.taken = k
        return out


class LostWatch:
    """Which robots are lost: nothing heard from them (odometry or measurement, in time or
    late) for `timeout` team seconds. `events` lists each robot's losses ({"robot",
    "lost_at_s", "last_heard_s"}) and finds ({"robot", "found_at_s"})."""

    def __init__(self, names: list[str], timeout: float):
        self.timeout = float(timeout)
        self.lost = dict.fromkeys(names, False)
        self.events: list[dict] = []

    def update(self, t: float, heard: dict[str, float]) -> tuple[list[str], list[str]]:
        """Sample at t; heard: each robot's newest stamp heard (team s). Returns the robots
        lost and the robots found at this sample."""
        lost, found = [], []
        for name, last in heard.items():
            silent = t - last >= self.timeout - 1e-9
            if self.lost[name] and not silent:
                self.lost[name] = False
                found.append(name)
                self.events.append({"robot": name, "found_at_s": t})
            elif silent and not self.lost[name]:
                self.lost[name] = True
                lost.append(name)
                self.events.append({"robot": name, "lost_at_s": t, "last_heard_s": last})
        return lost, found


def lost_speed_sigmas(robot) -> list[float]:
    """What a lost robot's estimator assumes of its speeds: zero, with a standard deviation of
    half the largest speed its limits allow (so that its covariance, and the collision margins
    the station keeps from it, grow as far as the spec's max_margin within a few samples)."""
    from ..spec import speed_names

    return [max(abs(robot.limits[s][0]), abs(robot.limits[s][1]), 2e-3) / 2
            for s in speed_names(robot.kind, robot.holonomic)]


def expected_keys(k: int, names: list[str], lost: dict[str, bool]) -> list[str]:
    """What sample k waits for: the measurement and odometry of every robot not lost, the
    observer's odometry (no odometry at the first sample)."""
    keys = [Y + n for n in names if not lost[n]]
    if k:
        keys += [U + n for n in names if not lost[n]] + [XI]
    return keys


def station_inputs(k: int, data: dict, models, lost: dict[str, bool], xi_newest=None,
                   xi_planned=None):
    """The C station's inputs of sample k from its messages: y (M, ny), y_valid (M,),
    u_odometry (M, nu), xi_odometry (M, nxi), odometry_valid (M,).

    The observer's odometry is sample k's, or else the newest that came (xi_newest, a message
    or None); a robot's odometry row is valid when its own came for sample k and some observer
    odometry is there. A lost robot's row is zero speeds (its watchdog has stopped it) and the
    observer's planned speeds over the last sample (xi_planned, the spec's; its noisy odometry
    would make the estimate of a robot nothing measures wander): it is predicted standing
    where it was last known. At the first sample the odometry is zero (unused)."""
    M, m0, layout = len(models), models[0], team_layout(models)
    y = np.zeros((M, layout.ny_max))   # each robot's own first (model.TeamLayout)
    y_valid = np.zeros(M, dtype=bool)
    u = np.zeros((M, layout.nu_max))
    xi = np.zeros((M, m0.nxi))
    odo_valid = np.ones(M, dtype=bool)
    for i, m in enumerate(models):
        msg = data.get(Y + m.name)
        if msg is not None:
            y[i, :m.ny] = [msg.range, msg.bearing, msg.elevation][:m.ny]
            y_valid[i] = True
    if k == 0:
        return y, y_valid, u, xi, odo_valid
    xi_msg = data.get(XI)
    if xi_msg is None:
        xi_msg = xi_newest
    observer = (np.array(topics.speeds(m0.observer_speeds, xi_msg.twist.twist))
                if xi_msg is not None else None)
    for i, m in enumerate(models):
        msg = data.get(U + m.name)
        if lost[m.name]:
            xi[i] = np.zeros(m0.nxi) if xi_planned is None else xi_planned
        elif msg is not None and observer is not None:
            u[i, :m.nu] = topics.speeds(m.speeds, msg.twist.twist)
            xi[i] = observer
        else:
            odo_valid[i] = False
    return y, y_valid, u, xi, odo_valid


def main(config_path: str) -> None:
    from pathlib import Path

    from ..model import team_models
    from ..runtime.package import Package
    from ..spec import load_spec
    from .clock import TeamClock
    from .link import Courier, Link, LinkFaults, link_rng
    from .process import Child, wait_ns
    from .sensor import mean_observer_speeds

    child = Child(config_path, "station")
    cfg = child.config
    spec = load_spec(cfg["spec_path"])
    models = team_models(spec)
    names = [m.name for m in models]
    layout = team_layout(models)
    M, nx = len(models), layout.nx
    seed, dt, steps = int(cfg["seed"]), float(cfg["dt"]), int(cfg["steps"])
    window, timeout = float(cfg["window_s"]), float(cfg["timeout_s"])
    faults = LinkFaults(**cfg["faults"])
    station = Package(spec, Path(cfg["package_dir"]), Path(cfg["library"])).station()
    noise = {}  # robot -> (the spec's odometry and measurement sigmas, the odometry ones lost)
    for i, (m, r) in enumerate(zip(models, spec.observed, strict=True)):
        odo = list(odometry_sigmas(spec, m.speeds, m.observer_speeds))
        noise[m.name] = (i, odo, list(measurement_sigmas(spec.sensors, m.kind)),
                         lost_speed_sigmas(r) + odo[m.nu:])

    readers = {}
    for n in names:
        readers[U + n] = child.reader(topics.odom(n), topics.Odometry)
        readers[Y + n] = child.reader(topics.range_bearing(n), topics.RangeBearing)
    readers[XI] = child.reader(topics.odom(topics.OBSERVER), topics.Odometry)
    writers = [child.writer(topics.cmd_vel(n), topics.Twist) for n in names]
    waitset = child.waitset(list(readers.values()))
    inbox = Inbox(dt, list(readers))
    watch = LostWatch(names, timeout)
    clock = TeamClock(child.ready_and_wait_start(), float(cfg["speed"]))
    courier = Courier() if faults.delays else None
    links = [Link(f"{n}/cmd_vel", w.write, faults, clock, link_rng(seed, f"{n}/cmd_vel"),
                  courier) for n, w in zip(names, writers, strict=True)]

    x_est = np.zeros((steps + 1, M, nx))
    P_est = np.zeros((steps + 1, M, nx, nx))
    u_log = np.zeros((steps, M, layout.nu_max))
    est_status = np.zeros((steps + 1, M), dtype=int)
    ctrl_status = np.zeros(steps, dtype=int)
    times = {n: np.zeros(steps) for n in ("feedback", "preparation", "total")}
    times["estimator"] = np.zeros((steps, M))
    started, sent, finished = (np.zeros(steps + 1) for _ in range(3))
    y_valid_log = np.zeros((steps + 1, M), dtype=bool)
    odo_valid_log = np.zeros((steps + 1, M), dtype=bool)

    def drain() -> None:
        for key, reader in readers.items():
            for msg in reader.take(N=64):
                if hasattr(msg, "header"):
                    inbox.put(key, topics.seconds(msg.header.stamp), msg, clock.now())

    def wait_until(t: float, done=None) -> None:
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
        expected = expected_keys(k, names, watch.lost)
        wait_until(t_k + window, lambda expected=expected, k=k:
                   all(inbox.has(key, k) for key in expected))
        started[k] = clock.now()
        data = inbox.take(k)
        heard = {n: max(inbox.heard(U + n), inbox.heard(Y + n), 0) * dt for n in names}
        newly, found = watch.update(t_k, heard) if k else ([], [])
        for n in newly + found:  # a lost robot's speeds are unknown: zero, widely spread
            i, odo, meas, lost_odo = noise[n]
            station.set_noise(i, lost_odo if n in newly else odo, meas)
        xi_newest = inbox.newest.get(XI, (0, None))[1]
        planned = mean_observer_speeds(models[0], t_k - dt, t_k) if any(watch.lost.values()) \
            else None
        y, y_valid, u_odo, xi_odo, odo_valid = station_inputs(k, data, models, watch.lost,
                                                              xi_newest, planned)
        y_valid_log[k], odo_valid_log[k] = y_valid, odo_valid
        if k < steps:
            u = station.step(t_k, y, y_valid, u_odo, xi_odo, odometry_valid=odo_valid)
            for i, m in enumerate(models):
                links[i].send(topics.twist(m.speeds, u[i][:m.nu]), deadline=t_k + dt)
            u_log[k] = u
        else:
            station.estimate(y, y_valid, u_odo, xi_odo, odometry_valid=odo_valid)
        sent[k] = clock.now()
        x_est[k], P_est[k] = station.estimates()
        for event in watch.events:  # where the robots lost now were last known
            if event["robot"] in newly and event.get("lost_at_s") == t_k:
                event["last_known"] = x_est[k, names.index(event["robot"])].tolist()
        est_status[k] = [station.estimator_status(i) for i in range(M)]
        if k < steps:
            station.prepare()
            est_status[k] = [station.estimator_status(i) for i in range(M)]
            ctrl_status[k] = station.control_status
            times["feedback"][k] = station.control_time
            times["preparation"][k] = station.nmpc_preparation_time
            times["total"][k] = station.step_time + station.prepare_time
            times["estimator"][k] = [station.estimator_time(i) for i in range(M)]
        finished[k] = clock.now()
        if k < steps and finished[k] > t_k + dt:
            misses += 1
        child.check_parent()
    wait_until(float(cfg["station_end_s"]))
    if courier is not None:
        courier.close()
    counts = [station.data_counts(i) for i in range(M)]
    child.write_result({
        "x_est": x_est.tolist(), "P_est": P_est.tolist(), "u": u_log.tolist(),
        "estimator_status": est_status.tolist(), "controller_status": ctrl_status.tolist(),
        "timing_s": {key: v.tolist() for key, v in times.items()},
        "started_s": started.tolist(), "sent_s": sent.tolist(), "finished_s": finished.tolist(),
        "y_valid": y_valid_log.tolist(), "odometry_valid": odo_valid_log.tolist(),
        "deadline_misses": misses,
        **station_counts(station),
        "still_samples": still_samples(station, names),
        "gated": {n: c[0] for n, c in zip(names, counts, strict=True)},
        "held": {n: c[1] for n, c in zip(names, counts, strict=True)},
        "reacquired": {n: c[2] for n, c in zip(names, counts, strict=True)},
        "lost_events": watch.events,
        "links": {**{lk.name: {**lk.counts()} for lk in links},
                  **{_link_name(key, names): {"received": inbox.received[key],
                                              "late": inbox.late[key],
                                              "ages_s": inbox.ages[key]} for key in readers}},
        "undelivered": courier.undelivered if courier else 0,
    })


def _link_name(key: str, names: list[str]) -> str:
    if key == XI:
        return f"{topics.OBSERVER}/odom"
    kind, name = key.split(":")
    return f"{name}/odom" if kind + ":" == U else f"{name}/range_bearing"
