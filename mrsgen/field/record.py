"""What a field run produced, from what each process recorded: simulate's Log (the truth at
every sample from the robots, the station's estimates, commands and C timings) and its
results.json (mrsgen.study.metrics), plus the field's own figures: the links' counts, the
station's deadline misses and latency, what was missing, and the robots reported lost."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from ..loop import COUNTS, Log, plans_by_robot
from ..model import spec_layout, team_layout, team_models
from ..study.metrics import results

if TYPE_CHECKING:
    from ..spec import Spec


class RunOptions(Protocol):
    """What the record needs of field.run.FieldOptions (named structurally: run imports this
    module)."""

    @property
    def seed(self) -> int: ...
    @property
    def speed(self) -> float: ...
    @property
    def loss(self) -> float: ...
    @property
    def delay_ms(self) -> float: ...
    @property
    def jitter_ms(self) -> float: ...
    @property
    def silent(self) -> Mapping[str, float]: ...
    @property
    def station(self) -> str: ...

LINK_KEYS = ("sent", "dropped", "received", "late", "ignored_silent", "refused", "undelivered")


def field_log(spec: Spec, station: dict[str, Any], robots: dict[str, dict[str, Any]]) -> Log:
    """The field run as a loop.Log (the station's and robots' records), so the figures and
    plots of a simulation apply to it unchanged."""
    models = team_models(spec)
    lay = team_layout(models)   # the robots' own states into the team's state space
    steps, dt = spec.steps, spec.dt
    t = np.arange(steps + 1) * dt
    x_true = np.stack([lay.lift(i, np.asarray(robots[m.name]["x"], dtype=float))
                       for i, m in enumerate(models)], axis=1)
    x_ref = np.array([[lay.lift(i, np.array(m.reference(tk)[0]).ravel())
                       for i, m in enumerate(models)] for tk in t])
    log = Log(spec, spec.estimator.kind, "nmpc", "field", t, x_true=x_true,
              x_est=np.asarray(station["x_est"], dtype=float),
              P_est=np.asarray(station["P_est"], dtype=float), x_ref=x_ref,
              u=np.asarray(station["u"], dtype=float))
    log.timing_s = {k: np.asarray(v, dtype=float) for k, v in station["timing_s"].items()}
    log.estimator_status = np.asarray(station["estimator_status"], dtype=int)
    log.controller_status = np.asarray(station["controller_status"], dtype=int)
    for key in COUNTS:
        setattr(log, key, int(station[key]))
    log.still_samples = dict(station["still_samples"])
    y_valid = np.asarray(station["y_valid"], dtype=bool)
    odo_valid = np.asarray(station["odometry_valid"], dtype=bool)
    names = [m.name for m in models]
    log.inputs = {"y_valid": y_valid, "odometry_valid": odo_valid,
                  "y": np.asarray(station["y"], dtype=float)}
    log.plans = plans_by_robot(station["plans"], len(models))
    log.faults = {"missing_measurements": dict(zip(names, map(int, (~y_valid).sum(0)),
                                                   strict=True)),
                  "invalid_odometry": dict(zip(names, map(int, (~odo_valid[1:]).sum(0)),
                                               strict=True)),
                  "gated": station["gated"], "held": station["held"],
                  "reacquired": station["reacquired"]}
    return log


def link_counts(parts: dict[str, dict[str, Any]]) -> dict[str, dict[str, int]]:
    """Per link (`<robot>/cmd_vel`, `<robot>/odom`, `<robot>/range_bearing`, `observer/odom`):
    sent, dropped (by the injected loss), received, lost (sent and never received: dropped,
    lost on the way, ignored by a silent robot or still in flight at the end) and late
    (received after the sample it was for was taken; for cmd_vel, delivered after the end of
    the sample it was computed for); for the station's inputs, age_ms: how old (team ms) they
    were when the station got them (median, p99, max)."""
    links: dict[str, dict[str, Any]] = {}
    for part in parts.values():
        for name, counts in part.get("links", {}).items():
            merged = links.setdefault(name, dict.fromkeys(("sent", "dropped", "received",
                                                           "late"), 0))
            for key in LINK_KEYS:
                if key in counts:
                    merged[key] = merged.get(key, 0) + int(counts[key])
            if counts.get("ages_s"):
                merged["age_ms"] = _stats_ms(np.asarray(counts["ages_s"]))
    for counts in links.values():
        counts["lost"] = counts["sent"] - counts["received"]
    return dict(sorted(links.items()))


def _stats_ms(values_s: np.ndarray) -> dict[str, float]:
    ms = np.asarray(values_s, dtype=float) * 1e3
    return {"median": float(np.median(ms)), "p99": float(np.percentile(ms, 99)),
            "max": float(ms.max())}


def lost_robots(spec: Spec, station: dict[str, Any], log: Log) -> dict[str, list[dict[str, Any]]]:
    """Each robot's lost episodes: when it was reported lost, when it was last heard, its last known
    position (the station's estimate when it was reported lost), when it was found (or None),
    and how close the other robots' true positions came to that position and to the lost
    robot's true position during the episode."""
    names = [r.name for r in spec.observed]
    pos = list(spec_layout(spec).position)
    out: dict[str, list[dict[str, Any]]] = {}
    events = station["lost_events"]
    dt = spec.dt
    for e in events:
        if "lost_at_s" not in e:
            continue
        name = e["robot"]
        found = next((f["found_at_s"] for f in events if f["robot"] == name
                      and "found_at_s" in f and f["found_at_s"] > e["lost_at_s"]), None)
        k0 = int(round(e["lost_at_s"] / dt))
        k1 = log.t.size if found is None else int(round(found / dt))
        i = names.index(name)
        known = np.asarray(e.get("last_known", log.x_est[k0, i]), dtype=float)
        episode = {"lost_at_s": e["lost_at_s"], "last_heard_s": e["last_heard_s"],
                   "last_known": known.tolist(), "found_at_s": found}
        others = [j for j in range(len(names)) if j != i]
        if others and k1 > k0:
            p = log.x_true[k0:k1][..., pos]
            to_known = np.linalg.norm(p[:, others] - known[pos], axis=-1)
            to_true = np.linalg.norm(p[:, others] - p[:, [i]], axis=-1)
            episode["others_min_distance_to_last_known_m"] = float(to_known.min())
            episode["others_min_distance_m"] = float(to_true.min())
        out.setdefault(name, []).append(episode)
    return out


def collect(spec: Spec, options: RunOptions, config: dict[str, Any],
            parts: dict[str, dict[str, Any]]) -> tuple[dict[str, Any], Log]:
    """results.json's object and the Log of a field run from its processes' records."""
    station = parts["station"]
    robots = {p["robot"]: p for label, p in parts.items() if label.startswith("robot ")}
    log = field_log(spec, station, robots)
    result = results(log)
    result["seed"] = options.seed
    dt, steps = spec.dt, spec.steps
    t = np.arange(steps + 1) * dt
    started, sent, finished = (np.asarray(station[k], dtype=float)
                               for k in ("started_s", "sent_s", "finished_s"))
    speed = options.speed
    result["field"] = {
        "speed": speed, "loss": options.loss, "delay_ms": options.delay_ms,
        "jitter_ms": options.jitter_ms, "silent": dict(options.silent),
        "window_ms": config["window_s"] * 1e3, "timeout_s": config["timeout_s"],
        "domain": config["domain"], "priority": config.get("priority", 0),
        "links": link_counts(parts),
        "station": {
            "kind": options.station,   # "c": the package's node; "python": the Python process
            "samples": steps + 1,
            "deadline_misses": int(station["deadline_misses"]),
            # team time from a sample's instant to its commands' sending
            "latency_ms": _stats_ms(sent[:steps] - t[:steps]),
            # team time from a sample's instant to when it took its data
            "wait_ms": _stats_ms(started - t),
            # wall-clock time of a sample's work (take, C step, send, C prepare), Python included
            "work_wall_ms": _stats_ms((finished - started) / speed),
            # wall-clock time from a sample's start (its last input, or its window's end) to
            # its commands sent
            "command_wall_ms": _stats_ms((sent[:steps] - started[:steps]) / speed),
        },
        "watchdog_stops": {name: int(p["watchdog_stops"]) for name, p in robots.items()},
    }
    result["lost_robots"] = lost_robots(spec, station, log)
    return result, log
