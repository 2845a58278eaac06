"""Problem M (paper Sec. 4.1, Fig. 2): Monte-Carlo comparison of the generated MHE and EKF.

For each noise case, `runs` x M robots trajectories: in each run the true robots start at their
spec positions with headings drawn uniformly in (-pi, pi] and move open loop with their
reference speeds (the observer with its spec speeds); two stations, one estimating with the MHEs
and one with the EKFs, get the same noisy measurements (the case's sigmas, which they are also
told) and odometry (the spec's sigmas), and neither
knows the initial poses: both start from eq. 14 with heading 0 (the EKF's covariance from
spec.estimator.initial; the MHE's arrival prior too, plus its heading hypotheses). Results: RMSE
over time (position, heading) per estimator and case, its time average, the steps each needs to
come within 1.5x of its final error level, and the share of trajectories whose heading error is
below 0.2 rad at 5 s and stays there.

Beside them a third station estimates on the same data with the converged MHE (the spec's,
`estimator.iterations: converged`: every sample iterated to convergence and restarted from
turned headings, whatever it costs): each case reports how far the spec's MHE is from it
(`gap_to_converged`: the MHE's average RMSE over the converged one's, minus 1).
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..loop import Trajectory, open_loop, team_inputs
from ..loop.faults import EPISODES, FaultInjector, Faults, check_faults, fault_keys
from ..model import initial_team_state, team_models, wrap_angle
from ..problems.base import measurement_sigmas
from ..runtime import build
from ..spec import Spec, SpecError, load_spec
from .metrics import errors, nees_values
from .workers import run_tasks

if TYPE_CHECKING:
    from ..model import RobotModel
    from ..runtime.package import Package
    from ..runtime.station import Station

HEADING_OK = 0.2        # rad
HEADING_OK_FROM = 5.0   # s
SETTLE_FACTOR = 1.5
FINAL_SHARE = 0.25      # the final error level: mean RMSE over the last quarter of the run
ESTIMATORS = ("mhe", "ekf")
CONVERGED = "mhe_converged"   # the reference beside them
STUDIED = (*ESTIMATORS, CONVERGED)


def converged_spec(spec: Spec) -> Spec:
    """The spec with its MHE iterated to convergence every sample (the reference); its own name,
    so the two packages' symbols never meet in one process."""
    est = spec.estimator.model_copy(update={"kind": "mhe", "iterations": "converged"})
    return spec.model_copy(update={"name": f"{spec.name[:27]}_conv", "estimator": est})


def gap(mhe: dict[str, Any], converged: dict[str, Any]) -> dict[str, float]:
    """How far the MHE's average RMSE is from the converged one's (a share: 0.1 is 10 % worse)."""
    return {f"{key}_rmse_avg": mhe[f"{key}_rmse_avg"] / converged[f"{key}_rmse_avg"] - 1.0
            for key in ("position", "heading")}


def station_inputs(trajectories: list[Trajectory],
                   injector: FaultInjector) -> list[tuple[Any, ...]]:
    """Per sample what the station is given: (y, y_valid, u_odometry, xi_odometry,
    odometry_valid), the faults injected (the same data for every estimator)."""
    out = []
    for k in range(trajectories[0].y.shape[0]):
        y, u_odo, xi_odo = team_inputs(trajectories, k)
        y, y_valid, odo_valid = injector.apply(y)
        out.append((y, y_valid, u_odo, xi_odo, odo_valid))
    return out


def run_estimators(station: Station,
                   inputs: list[tuple[Any, ...]]) -> tuple[np.ndarray, ...]:
    """The station's estimates (steps+1, M, nx), covariances (steps+1, M, nx, nx) and failed
    samples per robot (M,) on the robots' runs: their first measurements start the estimators."""
    n, M = len(inputs), station.M
    xs, Ps = np.zeros((n, M, station.nx)), np.zeros((n, M, station.nx, station.nx))
    failures = np.zeros(M, dtype=int)
    codes = station.status_codes
    fine = (codes.OK, codes.NOT_STARTED)  # waiting for a first measurement is no failure
    for k, (y, y_valid, u_odo, xi_odo, odo_valid) in enumerate(inputs):
        station.estimate(y, y_valid, u_odo, xi_odo, odometry_valid=odo_valid)
        station.prepare()
        xs[k], Ps[k] = station.estimates()
        if k:
            failures += [station.estimator_status(i) not in fine for i in range(M)]
    return xs, Ps, failures


def _case_sigmas(spec: Spec, source: str = "<spec>") -> list[tuple[float, ...]]:
    kinds = sorted({r.kind for r in spec.observed})
    if len(kinds) > 1:
        raise SpecError(source, "observed", "expected observed robots of one kind for compare "
                        "(a noise case gives one sensor's sigmas), found "
                        f"{' and '.join(kinds)}")
    kind = kinds[0]
    cases: list[Any] = spec.noise_cases or [spec.sensors]   # NoiseCase or Sensors
    return [measurement_sigmas(c, kind) for c in cases]


def _seed(seed: int, case: int, run: int) -> np.random.SeedSequence:
    return np.random.SeedSequence([seed, case, run])


_PACKAGES: dict[tuple[str, str, str], tuple[Spec, Package, Package]] = {}


def _task(args: tuple[Any, ...]) -> dict[str, Any]:
    """One Monte-Carlo run of one noise case: the team, both estimators, same data."""
    spec_path, case, run, seed, sigma, package_dir, converged_dir, faults = args
    key = (spec_path, package_dir, converged_dir)
    if key not in _PACKAGES:  # once per worker process
        spec = load_spec(spec_path)
        _PACKAGES[key] = (spec, build(spec, out_dir=package_dir),
                          build(converged_spec(spec), out_dir=converged_dir))
    spec, package, converged = _PACKAGES[key]
    models = team_models(spec)
    rng = np.random.default_rng(_seed(seed, case, run))
    x0 = initial_team_state(spec)   # one kind: the team's states are each robot's
    trajectories = []
    for i, m in enumerate(models):
        x0[i, m.heading] = math.pi - 2 * math.pi * rng.random()  # uniform in (-pi, pi]
        trajectories.append(open_loop(spec, m, x0[i], rng, sigma))
    injector = FaultInjector(faults or Faults(), models, (seed, case, run), spec)
    inputs = station_inputs(trajectories, injector)
    out = {"case": case, "run": run, "faults": {**injector.counts, **injector.records()},
           "robots": [
        {"robot": m.name, "heading0": float(x0[i, m.heading])} for i, m in enumerate(models)]}
    for name in STUDIED:
        station = (converged.station(estimate="mhe") if name == CONVERGED
                   else package.station(estimate=name))
        for i, m in enumerate(models):
            odo_sigma = package.problems[f"{spec.name}_{m.name}_mhe"].odometry_sigma
            station.set_noise(i, odo_sigma, sigma)
        xs, Ps, failures = run_estimators(station, inputs)
        for i, m in enumerate(models):
            truth = trajectories[i].x
            e_pos, e_head = errors(xs[:, i], truth, list(m.position), m.heading)
            out["robots"][i][name] = {"position_error": e_pos, "heading_error": e_head,
                                      "failures": int(failures[i]),
                                      "nees": _nees(m, truth, xs[:, i], Ps[:, i])}
    return out


def _nees(model: RobotModel, truth: np.ndarray, est: np.ndarray,
          Ps: np.ndarray) -> np.ndarray:
    e = est - truth
    e[:, model.heading] = wrap_angle(e[:, model.heading])
    return nees_values(e, Ps)


def settle_steps(rmse: np.ndarray, factor: float = SETTLE_FACTOR,
                 final_share: float = FINAL_SHARE) -> int:
    """First step from which the RMSE stays within factor x its final level (mean of the last
    final_share of the run)."""
    n = len(rmse)
    final = float(np.mean(rmse[int(n * (1 - final_share)):]))
    above = np.nonzero(rmse > factor * final)[0]
    return 0 if len(above) == 0 else int(above[-1] + 1)


def summarise(errors_pos: np.ndarray, errors_head: np.ndarray, dt: float) -> dict[str, Any]:
    """errors_*: (trajectories, steps+1). RMSE over time across trajectories and its figures."""
    rmse_pos = np.sqrt(np.mean(errors_pos**2, axis=0))
    rmse_head = np.sqrt(np.mean(errors_head**2, axis=0))
    k5 = min(int(round(HEADING_OK_FROM / dt)), errors_head.shape[1] - 1)
    ok = np.all(errors_head[:, k5:] < HEADING_OK, axis=1)
    return {
        "position_rmse_avg": float(np.mean(rmse_pos)),
        "heading_rmse_avg": float(np.mean(rmse_head)),
        "position_rmse_final": float(np.mean(rmse_pos[int(len(rmse_pos) * (1 - FINAL_SHARE)):])),
        "heading_rmse_final": float(np.mean(rmse_head[int(len(rmse_head) * (1 - FINAL_SHARE)):])),
        "position_steps_to_1_5x_final": settle_steps(rmse_pos),
        "heading_steps_to_1_5x_final": settle_steps(rmse_head),
        "heading_success": float(np.mean(ok)),
        "position_rmse": rmse_pos.tolist(),
        "heading_rmse": rmse_head.tolist(),
    }


def compare(spec_path: str | Path, runs: int = 15, workers: int | None = None, seed: int = 0,
            out_dir: str | Path | None = None, progress: bool = True, faults: Faults | None = None,
            scheduler: str | None = None) -> dict[str, Any]:
    """The Monte-Carlo study (with `faults` injected into the estimators' inputs, the same for
    both); writes out_dir/compare.json, compare.csv and compare.png."""
    from tqdm import tqdm

    t_start = time.perf_counter()
    spec_path = str(spec_path)
    spec = load_spec(spec_path)
    sigmas = _case_sigmas(spec, spec_path)
    faults = faults or Faults()
    check_faults(faults, spec)   # before anything is written
    out_dir = Path(out_dir if out_dir is not None else Path("results") / spec.name)
    out_dir.mkdir(parents=True, exist_ok=True)
    package = build(spec)  # compile once; the workers load it
    reference = build(converged_spec(spec))
    tasks = [(spec_path, c, r, seed, sigmas[c], str(package.directory),
              str(reference.directory), faults)
             for c in range(len(sigmas)) for r in range(runs)]
    workers = workers or max(1, min(len(tasks), os.cpu_count() or 1))
    with tqdm(total=len(tasks), desc="compare", unit="run", disable=not progress) as bar:
        results = run_tasks(_task, tasks, workers, scheduler, bar)
    results.sort(key=lambda r: (r["case"], r["run"]))
    cases = []
    for c, sigma in enumerate(sigmas):
        robots = [rob for r in results if r["case"] == c for rob in r["robots"]]
        entry: dict[str, Any]
        entry = {"case": c + 1, "measurement_sigma": list(sigma), "trajectories": len(robots),
                 "faults": {**{key: sum(r["faults"][key] for r in results if r["case"] == c)
                               for key in fault_keys()},
                            **{key: [{"run": r["run"], **r["faults"][key]} for r in results
                                     if r["case"] == c and r["faults"][key]]
                               for key in EPISODES}}}
        for name in STUDIED:
            e_pos = np.array([rob[name]["position_error"] for rob in robots])
            e_head = np.array([rob[name]["heading_error"] for rob in robots])
            nees = np.array([rob[name]["nees"] for rob in robots])
            entry[name] = summarise(e_pos, e_head, spec.dt)
            entry[name]["failures"] = int(sum(rob[name]["failures"] for rob in robots))
            entry[name]["nees_avg"] = float(np.mean(nees[:, 1:][np.isfinite(nees[:, 1:])]))
        entry["gap_to_converged"] = gap(entry["mhe"], entry[CONVERGED])
        cases.append(entry)
    report = {
        "spec": spec.name, "runs": runs, "robots": len(spec.observed), "seed": seed,
        "dt": spec.dt, "steps": spec.steps, "workers": workers,
        "scheduler": scheduler,
        "mhe": {"horizon": spec.estimator.horizon, "weights": spec.estimator.weights,
                "heading_hypotheses": spec.estimator.heading_hypotheses,
                "iterations": spec.estimator.iterations,
                "sample_iterations": reference_iterations(package, spec)},
        "faults": faults.options(),
        "cases": cases,
        "elapsed_s": time.perf_counter() - t_start,
    }
    (out_dir / "compare.json").write_text(json.dumps(report, indent=1), encoding="utf-8")
    _write_csv(out_dir / "compare.csv", report)
    _plot(out_dir / "compare.png", report)
    return report


def reference_iterations(package: Package, spec: Spec) -> dict[str, int]:
    """The spec's MHE's Gauss-Newton iterations a sample at most, per robot."""
    return {m.name: package.problems[f"{spec.name}_{m.name}_estimator"].sample_iterations
            for m in team_models(spec)}


def _write_csv(path: Path, report: dict[str, Any]) -> None:
    """Long format: case, estimator, step, t, position_rmse, heading_rmse."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["case", "estimator", "step", "t", "position_rmse", "heading_rmse"])
        for c in report["cases"]:
            for name in STUDIED:
                for k, (ep, eh) in enumerate(zip(c[name]["position_rmse"],
                                                 c[name]["heading_rmse"], strict=True)):
                    w.writerow([c["case"], name, k, f"{k * report['dt']:.6g}", f"{ep:.6g}",
                                f"{eh:.6g}"])


def _plot(path: Path, report: dict[str, Any]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = report["cases"]
    shown = cases[1] if len(cases) > 1 else cases[0]
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    t = np.arange(len(shown["mhe"]["position_rmse"])) * report["dt"]
    for name, style in (("mhe", "-"), ("ekf", "--"), (CONVERGED, ":")):
        ax[0, 0].plot(t, shown[name]["position_rmse"], style, label=name.upper())
        ax[0, 1].plot(t, shown[name]["heading_rmse"], style, label=name.upper())
    ax[0, 0].set(title=f"case {shown['case']}: position RMSE", xlabel="t [s]", ylabel="m",
                 yscale="log")
    ax[0, 1].set(title=f"case {shown['case']}: heading RMSE", xlabel="t [s]", ylabel="rad",
                 yscale="log")
    idx = np.arange(len(cases))
    for j, (key, unit) in enumerate((("position_rmse_avg", "m"), ("heading_rmse_avg", "rad"))):
        for i, name in enumerate(ESTIMATORS):
            ax[1, j].bar(idx + (i - 0.5) * 0.38, [c[name][key] for c in cases], 0.38,
                         label=name.upper())
        ax[1, j].set(xticks=idx, xticklabels=[f"case {c['case']}" for c in cases],
                     title=f"average {key.split('_')[0]} RMSE", ylabel=unit)
    for a in ax.ravel():
        a.legend()
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
