"""A robot's process: its body moving in wall-clock time under the speed commands it gets on
`rt/<robot>/cmd_vel`, its odometry on `rt/<robot>/odom` and, for the simulation, its true pose
on `rt/<robot>/ground_truth`.

The body is the robot's pose relative to the observing robot, moved by the kinematics (eq. 1-3)
with the command it holds and the observer's true speeds xi(t), integrated by RK4 (10 substeps
over each interval between two events: a command's arrival, a sample, the watchdog; an
interval is at most a sample). A command takes effect when it arrives (clipped to the robot's
limits; the link's loss, delay and jitter are injected here, as it arrives: link.Inbound); the
robot holds it until the next one, and after `timeout` (team s) without one it stops (a
watchdog, as robot bases have on cmd_vel).

Every sample instant t_k = k dt it publishes its true pose and its odometry: the speeds it ran
over the last sample (their mean) with the spec's odometry noise (seeded), and a pose dead-
reckoned from them in its own odom frame. From `silent` on it answers nothing: no odometry,
and the commands it gets are ignored (its watchdog stops it)."""

from __future__ import annotations

import math
from collections.abc import Iterable

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from ..model import RobotModel, rk4_time_steps
from .topics import pose_tuple

RK4_SUBSTEPS = 10
ROBOT_STREAM = 0x50B0


def flow_function(model: RobotModel, substeps: int = RK4_SUBSTEPS) -> ca.Function:
    """(x, u, t0, h) -> x(t0 + h): RK4 with the observer's speeds xi(t) evaluated at every
    stage, u held."""
    x, u, _ = model.symbols()
    t0, h = ca.SX.sym("t0"), ca.SX.sym("h")

    def rate(xk: ca.SX, t: ca.SX) -> ca.SX:
        return model.rate(xk, u, model.observer_speed_function(t))

    xk = rk4_time_steps(rate, x, t0, h, substeps)
    return ca.Function(f"{model.name}_flow", [x, u, t0, h], [xk])


class RobotBody:
    """A robot's true state in team time: `command(t, u)` at a command's arrival, `advance(t)`
    to move it to t, `mean_speeds()` for its odometry. Times only go forward."""

    def __init__(self, model: RobotModel, x0: ArrayLike, lower: ArrayLike, upper: ArrayLike,
                 timeout: float) -> None:
        self.model = model
        self._flow = flow_function(model)
        self.x = np.array(x0, dtype=float)
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.timeout = float(timeout)
        self.t = 0.0
        self.u = np.zeros(model.nu)
        self._command_t = -math.inf
        self._integral = np.zeros(model.nu)
        self._since = 0.0
        self.watchdog_stops = 0

    def _integrate(self, t: float) -> None:
        h = t - self.t
        if h <= 0:
            return
        self.x = np.array(self._flow(self.x, self.u, self.t, h)).ravel()
        self._integral += self.u * h
        self.t = t

    def advance(self, t: float) -> None:
        """Moves to team time t; the watchdog stops the robot `timeout` after its last
        command."""
        stop = self._command_t + self.timeout
        if np.any(self.u) and self.t < stop <= t:
            self._integrate(stop)
            self.u = np.zeros(self.model.nu)
            self.watchdog_stops += 1
        self._integrate(t)

    def command(self, t: float, u: ArrayLike) -> bool:
        """A command arriving at t: held from t on. A command with a non-finite speed is
        ignored (False)."""
        u = np.asarray(u, dtype=float)
        if u.shape != (self.model.nu,) or not np.all(np.isfinite(u)):
            return False
        self.advance(t)
        self.u = np.clip(u, self.lower, self.upper)
        self._command_t = t
        return True

    def mean_speeds(self) -> np.ndarray:
        """The mean speeds since the last call (zeros over an empty span)."""
        span = self.t - self._since
        mean = self._integral / span if span > 0 else np.zeros(self.model.nu)
        self._integral = np.zeros(self.model.nu)
        self._since = self.t
        return mean


class DeadReckoning:
    """A planar pose in the robot's own odom frame, integrated from its measured speeds."""

    def __init__(self, speeds: tuple[str, ...]) -> None:
        self.speeds = speeds
        self.x = self.y = self.z = self.yaw = 0.0

    def add(self, u: Iterable[float], span: float) -> tuple[float, float, float, float]:
        """The odometry pose (x, y, z, yaw) after `span` s at the speeds u."""
        s = dict(zip(self.speeds, (float(v) for v in u), strict=True))
        vx, vy, vz, wz = s.get("vx", 0.0), s.get("vy", 0.0), s.get("vz", 0.0), s["wz"]
        c, sn = math.cos(self.yaw), math.sin(self.yaw)
        self.x += span * (vx * c - vy * sn)
        self.y += span * (vx * sn + vy * c)
        self.z += span * vz
        self.yaw = math.atan2(math.sin(self.yaw + span * wz), math.cos(self.yaw + span * wz))
        return self.x, self.y, self.z, self.yaw


def main(config_path: str, name: str) -> None:
    """The robot process: its body, its odometry and ground truth, the commands it takes."""
    from cyclonedds.sub import DataReader  # noqa: F401  (the DDS library loads here)

    from ..loop.sensors import RobotSensors
    from ..model import initial_team_state, spec_layout, team_models
    from ..spec import load_spec
    from . import topics
    from .clock import TeamClock
    from .link import Courier, Inbound, Link, LinkFaults, link_rng
    from .process import Child, wait_ns

    child = Child(config_path, "robot", name)
    cfg = child.config
    spec = load_spec(cfg["spec_path"])
    models = team_models(spec)
    i = [m.name for m in models].index(name)
    model = models[i]
    robot = spec.observed[i]
    lower = [robot.limits[s][0] for s in model.speeds]
    upper = [robot.limits[s][1] for s in model.speeds]
    seed, dt, steps = int(cfg["seed"]), float(cfg["dt"]), int(cfg["steps"])
    rng = np.random.default_rng([seed, ROBOT_STREAM, i])
    sigma = RobotSensors(spec, model, rng).speed_sigma
    x0 = spec_layout(spec).own(i, initial_team_state(spec)[i])   # the robot's own states
    body = RobotBody(model, x0, lower, upper, cfg["timeout_s"])
    reckoning = DeadReckoning(model.speeds)
    silent_at = float(cfg["silent"].get(name, math.inf))
    faults = LinkFaults(**cfg["faults"])

    commands = child.reader(topics.cmd_vel(name), topics.Twist)
    odom_writer = child.writer(topics.odom(name), topics.Odometry)
    truth_writer = child.writer(topics.ground_truth(name), topics.Odometry)
    waitset = child.waitset([commands])
    clock = TeamClock(child.ready_and_wait_start(), float(cfg["speed"]))
    courier = Courier() if faults.delays else None
    odom = Link(f"{name}/odom", odom_writer.write, faults, clock,
                link_rng(seed, f"{name}/odom"), courier)
    # the commands' faults are injected here, where they arrive (link.Inbound)
    inbound = Inbound(f"{name}/cmd_vel", faults, link_rng(seed, f"{name}/cmd_vel"))

    frame, base = f"{name}/odom", f"{name}/base_link"
    x_log = np.full((steps + 1, model.nx), np.nan)
    received = ignored = refused = 0
    k, end = 0, float(cfg["robot_end_s"])

    def publish_due(now: float) -> None:
        nonlocal k
        while k <= steps and now >= k * dt:
            t_k = k * dt
            body.advance(t_k)
            x_log[k] = body.x
            truth_writer.write(topics.odometry(t_k, "observer", base, model.speeds, body.u,
                                               pose=pose_tuple(model.states, body.x)))
            mean = body.mean_speeds()
            if t_k < silent_at:
                measured = mean + rng.normal(0.0, sigma) if k else mean
                pose = reckoning.add(measured, dt if k else 0.0)
                odom.send(topics.odometry(t_k, frame, base, model.speeds, measured, sigma,
                                          pose))
            k += 1

    def apply_due(now: float) -> None:
        """The commands whose time has come, each at its instant."""
        nonlocal received, ignored, refused
        for t, msg in inbound.due(now):
            publish_due(t)
            if t >= silent_at:
                ignored += 1
                continue
            received += 1
            if not body.command(t, topics.speeds(model.speeds, msg)):
                refused += 1

    clock.sleep_until(0.0)
    while True:
        now = clock.now()
        apply_due(now)
        publish_due(now)
        if k > steps and now >= end:
            break
        child.check_parent()
        until = min(k * dt, end) if k <= steps else end
        due = inbound.next_due()
        if due is not None:
            until = min(until, due)
        waitset.wait(wait_ns(clock.wall_span(until - clock.now())))
        for msg in commands.take(N=64):
            if isinstance(msg, topics.Twist):
                t = clock.now()   # a command is for the sample it was sent in
                inbound.arrive(msg, t, deadline=(math.floor(t / dt + 1e-9) + 1) * dt)
    if courier is not None:
        courier.close()
    child.write_result({
        "robot": name, "x": x_log.tolist(),
        "links": {f"{name}/odom": {**odom.counts(),
                                    "undelivered": courier.undelivered if courier else 0},
                  f"{name}/cmd_vel": {"received": received, "ignored_silent": ignored,
                                      "refused": refused, "dropped": inbound.dropped,
                                      "late": inbound.late, "undelivered": inbound.waiting}},
        "watchdog_stops": body.watchdog_stops,
    })
