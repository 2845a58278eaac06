"""Figures of merit of a run: estimation RMSE, settling, NEES, tracking error, distances, timing."""

from __future__ import annotations

import itertools
from typing import Any, cast

import numpy as np

from ..loop import Log
from ..model import spec_layout, wrap_angle
from ..problems.example import SKIP_S  # the example program takes its figures as these

# Upper 95% quantiles of the chi-square distribution by degrees of freedom (standard tables).
CHI2_95 = {1: 3.8415, 2: 5.9915, 3: 7.8147, 4: 9.4877, 5: 11.0705, 6: 12.5916}
#: a robot is off its path farther than this from its reference position; off it for longer
#: than LOST_S outside the collision-avoidance spans, it is lost
OFF_PATH_M, LOST_S = 0.5, 10.0
#: an avoidance span: a robot within AVOID_M of another's (or the observer's) collision distance,
#: and AVOID_AFTER_S after (the detour and its way back)
AVOID_M, AVOID_AFTER_S = 0.5, 5.0


def _split(log: Log) -> tuple[list[int], int]:
    layout = spec_layout(log.spec)
    return list(layout.position), layout.heading


def errors(a: np.ndarray, b: np.ndarray, pos: list[int], head: int) -> tuple[np.ndarray, ...]:
    """Position error norm and wrapped heading error, per step and robot."""
    return (np.linalg.norm(a[..., pos] - b[..., pos], axis=-1),
            np.abs(wrap_angle(a[..., head] - b[..., head])))


SETTLE_HOLD_S = 10.0  # an error has settled once it stays in its band this long


def settle_time(err: np.ndarray, t: np.ndarray, dt: float) -> float:
    """When the 2-s trailing RMS of an error enters twice its final level (its RMS after the
    first 5 s) and stays there for 10 s (or to the end): the initial convergence, not a later
    transient such as an avoidance manoeuvre."""
    width = max(1, int(round(2.0 / dt)))
    c = np.concatenate(([0.0], np.cumsum(err**2)))
    k = np.arange(err.size)
    lo = np.maximum(0, k - width + 1)
    moving = np.sqrt((c[k + 1] - c[lo]) / (k + 1 - lo))
    late = t >= min(SKIP_S, t[-1] / 2)
    final = np.sqrt(np.mean(err[late] ** 2))
    outside = np.concatenate(([0], np.cumsum(moving > 2 * final)))
    hold = max(1, int(round(SETTLE_HOLD_S / dt)))
    for i in range(err.size):
        j = min(err.size, i + hold)
        if outside[j] == outside[i]:
            return float(t[i])
    return float(t[-1])


def nees_values(e: np.ndarray, P: np.ndarray) -> np.ndarray:
    """e' P^-1 e over the leading axes of e (..., nx) and P (..., nx, nx); inf where P is
    singular."""
    flat_e, flat_P = e.reshape(-1, e.shape[-1]), P.reshape(-1, *P.shape[-2:])
    out = np.full(flat_e.shape[0], np.inf)
    for k, (ek, Pk) in enumerate(zip(flat_e, flat_P, strict=True)):
        try:
            out[k] = ek @ np.linalg.solve(Pk, ek)
        except np.linalg.LinAlgError:
            pass
    return out.reshape(e.shape[:-1])


def nees(log: Log) -> np.ndarray:
    """Normalised estimation error squared per step and robot (heading error wrapped), each
    robot over its own states."""
    layout = spec_layout(log.spec)
    e = log.x_est - log.x_true
    e[..., layout.heading] = wrap_angle(e[..., layout.heading])
    out = np.zeros(e.shape[:2])
    for i, slots in enumerate(layout.slots):
        out[:, i] = nees_values(e[:, i][:, list(slots)], log.P_est[:, i][:, slots][:, :, slots])
    return out


def longest_run(flags: np.ndarray) -> int:
    """The longest run of consecutive true values."""
    best = run = 0
    for f in np.asarray(flags, dtype=bool):
        run = run + 1 if f else 0
        best = max(best, run)
    return best


def avoidance_spans(log: Log) -> np.ndarray:
    """(steps + 1, M): the samples of each robot's collision-avoidance spans (true states)."""
    pos, _ = _split(log)
    p = log.x_true[..., pos]
    M, dt = p.shape[1], log.spec.dt
    col = log.spec.controller.collision
    near = np.zeros(p.shape[:2], dtype=bool)
    if col is None:
        return near
    near |= np.linalg.norm(p, axis=-1) < col.robot_radius + col.observer_radius + AVOID_M
    for a, b in itertools.combinations(range(M), 2):
        close = np.linalg.norm(p[:, a] - p[:, b], axis=-1) < 2 * col.robot_radius + AVOID_M
        near[:, a] |= close
        near[:, b] |= close
    after = int(round(AVOID_AFTER_S / dt))
    spans = cast(np.ndarray, near.copy())
    for k in range(1, after + 1):
        spans[k:] |= near[:-k]
    return spans


def approach_samples(log: Log, r_pos: np.ndarray) -> np.ndarray:
    """Per robot: the samples it needs at least to reach its path from its start, its first
    distance at its top linear speed (a far start is an approach, not a robot lost)."""
    speeds = [np.linalg.norm([max(abs(v) for v in robot.limits[n]) for n in robot.limits
                              if not n.startswith("w")]) for robot in log.spec.observed]
    return cast(np.ndarray, np.ceil(r_pos[0] / np.maximum(speeds, 1e-9) / log.spec.dt).astype(int))


def off_path_s(log: Log) -> np.ndarray:
    """Per robot: the longest time it was more than OFF_PATH_M from its reference position
    outside its collision-avoidance spans and after the least time its approach takes (s)."""
    pos, head = _split(log)
    r_pos, _ = errors(log.x_true, log.x_ref, pos, head)
    off = (r_pos > OFF_PATH_M) & ~avoidance_spans(log)
    for i, k in enumerate(approach_samples(log, r_pos)):
        off[:k, i] = False
    return cast(np.ndarray,
                np.array([longest_run(off[:, i]) for i in range(off.shape[1])]) * log.spec.dt)


def robot_metrics(log: Log) -> dict[str, dict[str, float]]:
    """Each robot's figures of a run (tracking, estimation, distance off its path) by name."""
    pos, head = _split(log)
    t, dt = log.t, log.spec.dt
    late = t >= min(SKIP_S, t[-1] / 2)
    steady = t >= t[-1] * 2 / 3
    e_pos, e_head = errors(log.x_est, log.x_true, pos, head)
    r_pos, r_head = errors(log.x_true, log.x_ref, pos, head)
    out = {}
    estimated = log.estimator != "truth"
    slots = spec_layout(log.spec).slots
    n = nees(log) if estimated else None
    off = off_path_s(log)
    for i, robot in enumerate(log.spec.observed):
        m: dict[str, float] = {
            "tracking_error_steady_m": float(r_pos[steady, i].mean()),
            "heading_error_steady_rad": float(r_head[steady, i].mean()),
            "off_path_s": float(off[i]),
        }
        if estimated:
            assert n is not None
            m.update({
                "estimation_rmse_position_m": float(np.sqrt(np.mean(e_pos[late, i] ** 2))),
                "estimation_rmse_heading_rad": float(np.sqrt(np.mean(e_head[late, i] ** 2))),
                "estimation_settle_s": max(settle_time(e_pos[:, i], t, dt),
                                           settle_time(e_head[:, i], t, dt)),
                "nees_within_95_fraction": float(np.mean(n[1:, i] <= CHI2_95[len(slots[i])])),
            })
        out[robot.name] = m
    return out


def distances(log: Log) -> tuple[np.ndarray, np.ndarray]:
    """Closest pair distance and closest observer distance per step (true states)."""
    pos, _ = _split(log)
    p = log.x_true[..., pos]
    M = p.shape[1]
    pairs = [np.linalg.norm(p[:, a] - p[:, b], axis=-1)
             for a, b in itertools.combinations(range(M), 2)]
    pair = np.min(pairs, axis=0) if pairs else np.full(p.shape[0], np.inf)
    return pair, np.linalg.norm(p, axis=-1).min(axis=1)


def results(log: Log) -> dict[str, Any]:
    """The results.json object of a run."""
    pair, observer = distances(log)
    tm = log.timing_s
    nmpc_step = tm["feedback"] + tm["preparation"]
    per_sample = tm["total"]  # the station's step and prepare, measured inside C
    timing = {
        "estimator": {r.name: _avg_max(tm["estimator"][:, i])
                      for i, r in enumerate(log.spec.observed)},
        "nmpc": {**_avg_max(nmpc_step), "feedback_avg": float(tm["feedback"].mean() * 1e3),
                 "feedback_max": float(tm["feedback"].max() * 1e3)},
        "total": _avg_max(per_sample),
    }
    if log.estimator == "mhe":
        timing["mhe"] = timing["estimator"]
    return {
        "spec": log.spec.name,
        "steps": int(log.t.size - 1),
        "dt": log.spec.dt,
        "estimator": log.estimator,
        "controller": log.controller,
        "plant": log.plant,
        "robots": robot_metrics(log),
        "min_pair_distance_m": float(pair.min()) if np.isfinite(pair).all() else None,
        "min_observer_distance_m": float(observer.min()),
        "solver_failures": int(log.controller_failures),
        "constraint_relaxations": int(log.controller_relaxations),
        "controller_replans": int(log.controller_replans),
        "turn_restarts": int(log.turn_restarts),
        "estimator_failures": int(log.estimator_failures),
        "capped_samples": int(log.capped_samples),
        "longest_capped_run": int(log.longest_capped_run),
        "degraded": {"samples": int(log.degraded_samples),
                     "robots": {k: int(v) for k, v in log.still_samples.items() if v}},
        "faults": dict(log.faults),
        "timing_ms": timing,
    }


def _avg_max(values_s: np.ndarray) -> dict[str, float]:
    ms = np.asarray(values_s) * 1e3
    return {"avg": float(ms.mean()), "max": float(ms.max())}
