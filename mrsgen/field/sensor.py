"""The sensor process: the observing robot's sensors. It measures each robot's range, bearing
(and elevation, aerial robots) from the robot's true pose of each sample (eq. 4, with the
spec's noise, seeded) as soon as the pose comes on `rt/<robot>/ground_truth`, and sends it,
stamped with the pose's instant, on `rt/<robot>/range_bearing`; every sample it sends the
observing robot's own odometry on `rt/observer/odom` (the mean of its speeds over the last
sample, with the spec's observer odometry noise).

The measurement needs the robot's answer (as a two-way radio range does): a robot silent from
T on is not measured from T on."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, cast

import numpy as np

from ..model import RobotModel

if TYPE_CHECKING:
    from ..loop.sensors import RobotSensors
    from .topics import Odometry, RangeBearing

SENSOR_STREAM = 0x5E50
SIMPSON = (1 / 6, 4 / 6, 1 / 6)


def mean_observer_speeds(model: RobotModel, t0: float, t1: float) -> np.ndarray:
    """The observer's mean speeds over [t0, t1] (Simpson's rule on its speeds of t)."""
    f = model.observer_speed_function
    if t1 <= t0:
        return np.array(f(t0)).ravel()
    points = (t0, (t0 + t1) / 2, t1)
    return cast(np.ndarray,   # three points: never sum()'s start 0
                sum(w * np.array(f(t)).ravel() for w, t in zip(SIMPSON, points, strict=True)))


def measurement(sensor: RobotSensors, model: RobotModel, truth: Odometry) -> RangeBearing:
    """The RangeBearing message of a robot's true pose (an Odometry message), with the noise
    of `sensor` (a loop.sensors.RobotSensors), stamped with the pose's instant."""
    from . import topics

    y = sensor.measure(np.array(topics.pose_of(truth, model.states)))
    return topics.RangeBearing(header=topics.header(topics.seconds(truth.header.stamp),
                                                    topics.OBSERVER),
                               range=float(y[0]), bearing=float(y[1]),
                               elevation=float(y[2]) if y.size > 2 else 0.0)


def main(config_path: str) -> None:
    """The sensor process: the observer's measurements of each robot's ground truth, and the
    observer's odometry."""
    from ..loop.sensors import RobotSensors
    from ..model import team_models
    from ..spec import load_spec
    from . import topics
    from .clock import TeamClock
    from .link import Courier, Link, LinkFaults, link_rng
    from .process import Child, wait_ns
    from .robot import DeadReckoning

    child = Child(config_path, "sensor")
    cfg = child.config
    spec = load_spec(cfg["spec_path"])
    models = team_models(spec)
    names = [m.name for m in models]
    seed, dt, steps = int(cfg["seed"]), float(cfg["dt"]), int(cfg["steps"])
    rng = np.random.default_rng([seed, SENSOR_STREAM])  # the observer's odometry
    sensors = [RobotSensors(spec, m, np.random.default_rng([seed, SENSOR_STREAM, 1 + i]))
               for i, m in enumerate(models)]  # a stream per robot's measurements
    observer_sigma = sensors[0].observer_sigma
    xi_names = models[0].observer_speeds
    silent = {n: float(cfg["silent"].get(n, math.inf)) for n in names}
    faults = LinkFaults(**cfg["faults"])

    truth = [child.reader(topics.ground_truth(n), topics.Odometry) for n in names]
    meas_writers = [child.writer(topics.range_bearing(n), topics.RangeBearing) for n in names]
    odom_writer = child.writer(topics.odom(topics.OBSERVER), topics.Odometry)
    waitset = child.waitset(truth)
    clock = TeamClock(child.ready_and_wait_start(), float(cfg["speed"]))
    courier = Courier() if faults.delays else None
    links = [Link(f"{n}/range_bearing", w.write, faults, clock,
                  link_rng(seed, f"{n}/range_bearing"), courier)
             for n, w in zip(names, meas_writers, strict=True)]
    odom_name = f"{topics.OBSERVER}/odom"
    odom = Link(odom_name, odom_writer.write, faults, clock, link_rng(seed, odom_name), courier)
    reckoning = DeadReckoning(xi_names)
    frame, base = f"{topics.OBSERVER}/odom", f"{topics.OBSERVER}/base_link"
    measured = [0] * len(names)
    k, end = 0, float(cfg["sensor_end_s"])

    clock.sleep_until(0.0)
    while True:
        now = clock.now()
        while k <= steps and now >= k * dt:
            t_k = k * dt
            xi = mean_observer_speeds(models[0], t_k - dt, t_k) if k else np.zeros(len(xi_names))
            xi = xi + rng.normal(0.0, observer_sigma) if k else xi
            pose = reckoning.add(xi, dt if k else 0.0)
            odom.send(topics.odometry(t_k, frame, base, xi_names, xi, observer_sigma, pose))
            k += 1
        if now >= end:
            break
        child.check_parent()
        until = min(k * dt, end) if k <= steps else end
        waitset.wait(wait_ns(clock.wall_span(until - clock.now())))
        for i, reader in enumerate(truth):
            for msg in reader.take(N=64):
                if not isinstance(msg, topics.Odometry):
                    continue
                if topics.seconds(msg.header.stamp) >= silent[names[i]]:
                    continue
                links[i].send(measurement(sensors[i], models[i], msg))
                measured[i] += 1
    if courier is not None:
        courier.close()
    undelivered = courier.undelivered if courier else 0
    child.write_result({
        "links": {**{lk.name: lk.counts() for lk in links}, odom_name: odom.counts()},
        "measured": dict(zip(names, measured, strict=True)), "undelivered": undelivered,
    })
