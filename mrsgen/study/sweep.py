"""`mrsgen bench --sweep`: the NMPC's time per RTI step (true state feedback) against the team
size M and the horizon N, with fitted power laws, to show where the centralised scheme stands.

Each `--sweep name=v1,v2,...` varies one parameter with the other at its default (M = 3,
N = the spec's horizon or 20). Teams come from the spec's robots (copies beyond its own, each
row of copies 3 m further along y), or, without a spec, from `generated_team`: aerial
nonholonomic robots on circles around a ring, each circle crossing its neighbours', half of
them turning the other way, so that pair rows are active where the paths cross."""

from __future__ import annotations

import copy
import csv
import math
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import ArrayLike

from ..runtime import build
from ..spec import parse_spec
from .bench import nmpc_closed_loop, workspace_bytes
from .timing import one_core, summary_ms

SWEEPABLE = ("robots", "horizon")
DEFAULT_ROBOTS = 3
DEFAULT_HORIZON = 20
DURATION_S = 10.0       # of each timed closed loop
COPY_OFFSET_M = 3.0     # between rows of copies of a spec's team
CIRCLE_RADIUS_M = 1.0   # of each generated robot's path
NEIGHBOUR_GAP_M = 1.2   # between neighbouring circle centres (< 2 radii: the paths cross)
OBSERVER_CLEARANCE_M = 1.5  # from the observer (at the origin) to the nearest path
TEN_HZ_MS = 100.0       # the sample time of a 10 Hz loop: the line on the plot
COLUMNS = ("robots", "horizon", "median_ms", "p99_ms", "max_ms", "workspace_bytes", "failures")


def generated_team(robots: int, horizon: int) -> dict[str, Any]:
    """A spec (as data) of `robots` aerial robots on crossing circles, seen by one observer."""
    ring = NEIGHBOUR_GAP_M / (2.0 * math.sin(math.pi / robots)) if robots > 1 else 0.0
    observed = []
    for i in range(robots):
        a = 2.0 * math.pi * i / robots
        cx = OBSERVER_CLEARANCE_M + CIRCLE_RADIUS_M + ring * (1.0 + math.cos(a))
        cy = ring * math.sin(a)
        turn = 1.0 if i % 2 == 0 else -1.0
        phase = a + (math.pi if i % 2 else 0.0)  # neighbours meet where their circles cross
        w = 0.2
        x0 = cx + CIRCLE_RADIUS_M * math.cos(phase)
        y0 = cy + CIRCLE_RADIUS_M * math.sin(phase)
        observed.append({
            "name": f"R{i + 1}", "kind": "aerial", "holonomic": False,
            "initial": {"x": round(x0, 6), "y": round(y0, 6), "z": 0.5,
                        "phi": round(phase + turn * math.pi / 2, 6)},
            "reference": {"x": f"{cx:.6f} + {CIRCLE_RADIUS_M}*cos({phase:.6f} + {turn * w}*t)",
                          "y": f"{cy:.6f} + {CIRCLE_RADIUS_M}*sin({phase:.6f} + {turn * w}*t)",
                          "z": "0.5"},
            "limits": {"vx": [-0.25, 0.6], "vz": [-0.25, 0.6], "wz": [-0.7, 0.7]}})
    return {
        "name": f"sweep_m{robots}_n{horizon}", "dt": 0.1, "duration": DURATION_S,
        "observer": {"kind": "aerial", "holonomic": False,
                     "speeds": {"vx": 0.0, "vz": 0.0, "wz": 0.0}},
        "observed": observed,
        "sensors": {"range_sigma": 0.0167, "bearing_sigma": 0.0175, "elevation_sigma": 0.0175,
                    "odometry_sigma": {"vx": 0.01, "vz": 0.01, "wz": 0.0873},
                    "observer_odometry_sigma": {"vx": 0.01, "vz": 0.01, "wz": 0.0873}},
        "estimator": {"kind": "mhe", "horizon": 10, "heading_hypotheses": 1},
        "controller": {"horizon": horizon, "Q": [10, 10, 10, 0.1], "R": [25, 25, 25],
                       "terminal_scale": 5,
                       "collision": {"robot_radius": 0.2, "observer_radius": 0.3,
                                     "mode": "hard"}},
        "solver": {"integrator": "euler", "iterations": 1},
    }


def team_from_spec(data: dict[str, Any], robots: int, horizon: int) -> dict[str, Any]:
    """The spec's team cut or copied to `robots` robots, its controller horizon `horizon`."""
    data = copy.deepcopy(data)
    own = data["observed"]
    team = []
    for j in range(robots):
        robot = copy.deepcopy(own[j % len(own)])
        row = j // len(own)
        if row:
            robot["name"] = f"{robot['name']}_{row}"
            shift = row * COPY_OFFSET_M
            robot["initial"]["y"] = float(robot["initial"].get("y", 0.0)) + shift
            robot["reference"]["y"] = f"({robot['reference'].get('y', 0)}) + {shift}"
        team.append(robot)
    data["observed"] = team
    data["controller"]["horizon"] = horizon
    data["duration"] = min(float(data["duration"]), DURATION_S)
    data["name"] = f"{data['name']}_m{robots}_n{horizon}"
    return data


def sweep_points(sweeps: dict[str, list[int]], default_horizon: int) -> list[tuple[int, int]]:
    """(robots, horizon) of every point: each sweep with the other parameter at its default."""
    points: list[tuple[int, int]] = []
    for name, values in sweeps.items():
        for v in values:
            p = (v, default_horizon) if name == "robots" else (DEFAULT_ROBOTS, v)
            if p not in points:
                points.append(p)
    return points


def fit_exponent(x: ArrayLike, y: ArrayLike) -> float | None:
    """The exponent of a power law y ~ x^p fitted in least squares on log-log axes."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 2 or np.ptp(x) == 0:
        return None
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def time_point(data: dict[str, Any]) -> dict[str, Any]:
    """One sweep point: build the team's package, time its RTI closed loop on one core."""
    spec = parse_spec(yaml.safe_dump(data), data["name"])
    package = build(spec)
    with one_core():
        loop = nmpc_closed_loop(spec, runs=1, package=package, repeats=2)
    step = summary_ms(loop["step_s"])
    nmpc = next(p for p in package.problems if p.endswith("_nmpc"))
    return {"robots": len(spec.observed), "horizon": spec.controller.horizon,
            "median_ms": step["median"], "p99_ms": step["p99"], "max_ms": step["max"],
            "workspace_bytes": workspace_bytes(package)[nmpc], "failures": int(loop["failures"])}


def run_sweep(sweeps: dict[str, list[int]], spec_data: dict[str, Any] | None = None,
              progress: bool = True) -> dict[str, Any]:
    """Every point timed, and the exponents: in M from M = 3 at the default horizon, in N at
    M = 3."""
    from tqdm import tqdm

    horizon = int(spec_data["controller"]["horizon"]) if spec_data else DEFAULT_HORIZON
    points = []
    todo = sweep_points(sweeps, horizon)
    for m, n in tqdm(todo, desc="sweep", unit="team", disable=not progress):
        data = team_from_spec(spec_data, m, n) if spec_data else generated_team(m, n)
        points.append(time_point(data))
    by_m = [p for p in points if p["horizon"] == horizon and p["robots"] >= DEFAULT_ROBOTS]
    by_n = [p for p in points if p["robots"] == DEFAULT_ROBOTS]
    return {"points": points,
            "exponent_robots": fit_exponent([p["robots"] for p in by_m],
                                            [p["median_ms"] for p in by_m]),
            "exponent_horizon": fit_exponent([p["horizon"] for p in by_n],
                                             [p["median_ms"] for p in by_n]),
            "default_robots": DEFAULT_ROBOTS, "default_horizon": horizon,
            "team": "the spec's robots" if spec_data else "generated: crossing circles"}


def write_csv(path: Path, points: list[dict[str, Any]]) -> Path:
    """The sweep's points as CSV (COLUMNS), for a spreadsheet or a plot."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows({k: p[k] for k in COLUMNS} for p in points)
    return path


def plot(path: Path, report: dict[str, Any], sample_ms: float = TEN_HZ_MS) -> Path:
    """Log-log median and max against M and against N, the fits, the sample-time line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, other, label in ((axes[0], "robots", "horizon", "robots M"),
                                  (axes[1], "horizon", "robots", "horizon N")):
        fixed = report["default_horizon"] if key == "robots" else report["default_robots"]
        pts = sorted((p for p in report["points"] if p[other] == fixed), key=lambda p: p[key])
        x = [p[key] for p in pts]
        ax.loglog(x, [p["median_ms"] for p in pts], "o-", label="median")
        ax.loglog(x, [p["max_ms"] for p in pts], "s--", label="max")
        ax.axhline(sample_ms, color="k", lw=0.8, ls=":", label=f"{sample_ms:g} ms (10 Hz)")
        exponent = report[f"exponent_{key}"]
        fit = "" if exponent is None else f", median ~ {label.split()[1]}^{exponent:.2f}"
        ax.set_xlabel(label)
        ax.set_ylabel("RTI step (ms)")
        ax.set_title(f"{other} = {fixed}{fit}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def parse_sweeps(values: tuple[str, ...]) -> dict[str, list[int]]:
    """`robots=1,2,3` ... -> {"robots": [1, 2, 3]}; ValueError names what is wrong."""
    out: dict[str, list[int]] = {}
    for text in values:
        name, _, listed = text.partition("=")
        if name not in SWEEPABLE or not listed:
            raise ValueError(f"--sweep {text!r}: expected robots=... or horizon=... "
                             "(comma-separated positive integers)")
        try:
            numbers = [int(v) for v in listed.split(",")]
        except ValueError:
            numbers = []
        if not numbers or min(numbers) < 1:
            raise ValueError(f"--sweep {text!r}: expected comma-separated positive integers")
        out[name] = numbers
    return out
