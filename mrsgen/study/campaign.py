"""A validation campaign: the closed loop over many seeds (and start headings) before a spec is
trusted, since one run says little about the worst case (DESIGN: the worst sample matters;
every robot must reach its path from any start).

Each run is Algorithm 1 (loop.simulate) with seed s; with K headings each seed also runs once
per heading h_j = -pi + 2 pi (j + 1) / K, every robot started at its spec position with heading
h_j. Runs go to worker processes (the package is compiled once, each worker loads it once).
Per run: the worst steady tracking error over the robots, the closest distances, the failure
counts and the slowest sample (C-measured; with several workers sharing the CPUs this is an
upper figure, `mrsgen bench` times one core), and the faults it was given (loop.faults: every
run of a seed gets the same ones; the report lists the options, each run its episodes).
Everything but the timing is the same for any number of workers.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..loop import simulate
from ..loop.faults import COUNTED, EPISODES, Faults, check_faults
from ..model import initial_team_state, team_models
from ..runtime import build
from ..spec import Spec, load_spec
from .metrics import LOST_S, results
from .workers import run_tasks

if TYPE_CHECKING:
    from ..runtime.package import Package

TRACKING_LIMIT_M = 0.12  # a run whose worst steady tracking error exceeds this is counted
RUN_KEYS = ("seed", "heading", "worst_tracking_m", "min_pair_distance_m",
            "min_observer_distance_m", "solver_failures", "max_sample_ms",
            "estimator_failures", "constraint_relaxations", "capped_samples",
            "longest_capped_run", "degraded_samples", "lost_robots",
            "estimation_rmse_position_m", "estimation_rmse_heading_rad", "faults")


def start_headings(count: int) -> list[float]:
    """K evenly spaced start headings in (-pi, pi]: -pi + 2 pi (j + 1) / K, j = 0..K-1."""
    return [-math.pi + 2 * math.pi * (j + 1) / count for j in range(count)]


def start_state(spec: Spec, heading: float | None) -> np.ndarray:
    """The spec's initial team state with every robot's heading replaced (None: as the spec)."""
    x0 = initial_team_state(spec)
    if heading is not None:
        x0[:, team_models(spec)[0].heading] = heading
    return x0


def run_figures(result: dict[str, Any], seed: int, heading: float | None) -> dict[str, Any]:
    """The campaign's row of one run, from its results.json object (study.metrics.results)."""
    return {
        "seed": int(seed),
        "heading": None if heading is None else float(heading),
        "worst_tracking_m": max(float(r["tracking_error_steady_m"])
                                for r in result["robots"].values()),
        "min_pair_distance_m": result["min_pair_distance_m"],
        "min_observer_distance_m": result["min_observer_distance_m"],
        "solver_failures": int(result["solver_failures"]),
        "max_sample_ms": float(result["timing_ms"]["total"]["max"]),
        "estimator_failures": int(result["estimator_failures"]),
        "constraint_relaxations": int(result["constraint_relaxations"]),
        "capped_samples": int(result["capped_samples"]),
        "longest_capped_run": int(result["longest_capped_run"]),
        "degraded_samples": int(result["degraded"]["samples"]),
        "lost_robots": sum(1 for r in result["robots"].values() if r["off_path_s"] > LOST_S),
        **estimation_figures(result),
        "faults": run_faults(result["faults"]),
    }


def estimation_figures(result: dict[str, Any]) -> dict[str, Any]:
    """A run's estimation RMSE (position, heading) over its robots' samples after the first
    5 s (the root of the robots' mean squares); None with true state."""
    robots = list(result["robots"].values())
    keys = ("estimation_rmse_position_m", "estimation_rmse_heading_rad")
    if not robots or keys[0] not in robots[0]:
        return dict.fromkeys(keys)
    return {k: float(np.sqrt(np.mean([r[k] ** 2 for r in robots]))) for k in keys}


def run_faults(faults: dict[str, Any]) -> dict[str, Any]:
    """The faults a run was given: its episodes (loop.faults: robot, start_s, samples) and
    its non-zero counts; {} for a clean run."""
    return {key: faults[key] for key in (*COUNTED, *EPISODES) if faults.get(key)}


def _worst(values: list[Any],
           pick: Callable[[list[float]], float]) -> float | None:
    """pick (max or min) of the values that exist; NaN if any is NaN (a broken run must not
    hide behind the others)."""
    present = [float(v) for v in values if v is not None]
    if not present:
        return None
    if any(math.isnan(v) for v in present):
        return float("nan")
    return pick(present)


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The campaign's summary of its runs: the count, how many tracked worse than 0.12 m (NaN
    counts as worse), the worst of each figure, the total failures and capped samples, the
    longest capped run, the samples with a robot held still (degraded) and the runs that lost
    a robot (off its path for more than LOST_S)."""
    return {
        "runs": len(runs),
        "tracking_over_0_12": sum(1 for r in runs
                                  if not r["worst_tracking_m"] <= TRACKING_LIMIT_M),
        "worst_tracking_m": _worst([r["worst_tracking_m"] for r in runs], max),
        "min_pair_distance_m": _worst([r["min_pair_distance_m"] for r in runs], min),
        "min_observer_distance_m": _worst([r["min_observer_distance_m"] for r in runs], min),
        "solver_failures": sum(int(r["solver_failures"]) for r in runs),
        "max_sample_ms": _worst([r["max_sample_ms"] for r in runs], max),
        "estimator_failures": sum(int(r.get("estimator_failures", 0)) for r in runs),
        "constraint_relaxations": sum(int(r.get("constraint_relaxations", 0)) for r in runs),
        "capped_samples": sum(int(r.get("capped_samples", 0)) for r in runs),
        "longest_capped_run": max((int(r.get("longest_capped_run", 0)) for r in runs),
                                  default=0),
        "degraded_samples": sum(int(r.get("degraded_samples", 0)) for r in runs),
        "lost_robots": sum(1 for r in runs if r.get("lost_robots", 0) > 0),
        **{key: _rms([r.get(key) for r in runs]) for key in
           ("estimation_rmse_position_m", "estimation_rmse_heading_rad")},
    }


def _rms(values: list[Any]) -> float | None:
    """The root mean square of the runs' figures that exist (the campaign's estimation RMSE)."""
    present = [float(v) for v in values if v is not None]
    return float(np.sqrt(np.mean(np.square(present)))) if present else None


_PACKAGES: dict[tuple[str, str], tuple[Spec, Package]] = {}


def _task(args: tuple[Any, ...]) -> tuple[int, dict[str, Any]]:
    """One closed loop in a worker: the package is loaded once per process."""
    index, spec_path, package_dir, seed, heading, estimator, controller, plant, faults = args
    key = (spec_path, package_dir)
    if key not in _PACKAGES:
        spec = load_spec(spec_path)
        _PACKAGES[key] = (spec, build(spec, out_dir=Path(package_dir)))
    spec, package = _PACKAGES[key]
    log = simulate(spec, package, estimator=estimator, controller=controller, seed=seed,
                   x0=start_state(spec, heading), plant=plant, faults=faults)
    return index, run_figures(results(log), seed, heading)


def campaign(spec_path: str | Path, seeds: int, headings: int | None = None,
             workers: int | None = None, estimator: str = "spec", controller: str = "nmpc",
             plant: str = "model", out_dir: str | Path | None = None,
             progress: bool = True, faults: Faults | None = None,
             scheduler: str | None = None) -> dict[str, Any]:
    """Closed loops of seeds 0..seeds-1 (times `headings` start headings when given); writes
    out_dir/campaign.json, campaign.csv and campaign.png and returns the JSON's object.
    estimator "spec" is the spec's; workers default to the CPUs (1: in this process)."""
    from tqdm import tqdm

    if seeds < 1 or (headings is not None and headings < 1) or (workers is not None
                                                                  and workers < 1):
        raise ValueError("seeds, headings and workers must be at least 1")
    t_start = time.perf_counter()
    spec_path = str(spec_path)
    spec = load_spec(spec_path)
    estimator = spec.estimator.kind if estimator == "spec" else estimator
    faults = faults or Faults()
    check_faults(faults, spec)   # before anything runs or is written
    if faults.any and estimator == "truth":
        raise ValueError("faults: with the true states there are no sensors to fault")
    out_dir = Path(out_dir if out_dir is not None else Path("results") / f"{spec.name}_campaign")
    package = build(spec)  # compile once in the parent; the workers load it
    heads = start_headings(headings) if headings else [None]
    tasks = [(i, spec_path, str(package.directory), seed, h, estimator, controller, plant,
              faults)
             for i, (seed, h) in enumerate((s, h) for s in range(seeds) for h in heads)]
    workers = min(len(tasks), workers or os.cpu_count() or 1)
    with tqdm(total=len(tasks), desc=f"campaign {spec.name}", unit="run",
              disable=not progress) as bar:
        runs = [row for _, row in run_tasks(_task, tasks, workers, scheduler, bar)]
    report = {
        "spec": spec.name, "source": spec_path, "estimator": estimator,
        "controller": controller, "plant": plant, "seeds": seeds, "headings": headings,
        "steps": spec.steps, "dt": spec.dt, "workers": workers,
        "faults": faults.options(),
        "scheduler": scheduler,
        "tracking_limit_m": TRACKING_LIMIT_M,
        "runs": runs, "summary": summarise(runs),
        "elapsed_s": time.perf_counter() - t_start,
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "campaign.json").write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    write_csv(out_dir / "campaign.csv", runs)
    plot(out_dir / "campaign.png", report, spec)
    return report


def write_csv(path: Path, runs: list[dict[str, Any]]) -> None:
    """One row per run, the run objects' keys as columns (None: an empty cell; a run's faults
    as JSON)."""
    keys = list(RUN_KEYS) + [k for k in (runs[0] if runs else {}) if k not in RUN_KEYS]
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in runs:
            w.writerow({k: "" if r.get(k) is None else json.dumps(r[k])
                        if isinstance(r[k], (dict, list)) else r[k] for k in keys})


def _label(run: dict[str, Any]) -> str:
    return str(run["seed"]) if run["heading"] is None else f"{run['seed']}/{run['heading']:.2f}"


def plot(path: Path, report: dict[str, Any], spec: Spec) -> Path:
    """Per run: worst tracking (with the 0.12 m line), the closest distances (with 2 rc and
    rc + rp), the slowest sample."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = report["runs"]
    idx = np.arange(len(runs))

    def values(key: str) -> np.ndarray:
        return np.array([np.nan if r[key] is None else r[key] for r in runs], dtype=float)

    fig, ax = plt.subplots(3, 1, figsize=(max(7.0, 0.25 * len(runs) + 3), 8), sharex=True)
    ax[0].plot(idx, values("worst_tracking_m"), "o", label="worst robot")
    ax[0].axhline(TRACKING_LIMIT_M, color="r", ls="--", label=f"{TRACKING_LIMIT_M} m")
    ax[0].set(title="steady tracking error", ylabel="m")
    pairs = any(r["min_pair_distance_m"] is not None for r in runs)  # None: one robot
    if pairs:
        ax[1].plot(idx, values("min_pair_distance_m"), "o", label="closest pair")
    ax[1].plot(idx, values("min_observer_distance_m"), "s", color="C1",
               label="closest to observer")
    col = spec.controller.collision
    if col is not None:
        if pairs:
            ax[1].axhline(2 * col.robot_radius, color="C0", ls="--", label="2 rc")
        ax[1].axhline(col.robot_radius + col.observer_radius, color="C1", ls=":",
                      label="rc + rp")
    ax[1].set(title="minimum distances (true states)", ylabel="m")
    ax[2].plot(idx, values("max_sample_ms"), "o", color="C2", label="slowest sample")
    ax[2].set(title="time per sample (C-measured, max)", ylabel="ms",
              xlabel="run (seed/heading rad)" if report["headings"] else "run (seed)")
    step = max(1, len(runs) // 40)
    ax[2].set_xticks(idx[::step], [_label(r) for r in runs[::step]], rotation=90)
    for a in ax:
        a.legend(fontsize="small")
        a.grid(alpha=0.3)
    fig.suptitle(f"{report['spec']}: {len(runs)} runs, estimator {report['estimator']}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
