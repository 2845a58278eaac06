"""Problem M (paper Sec. 4.1, Fig. 2): Monte-Carlo comparison of the generated MHE and EKF.

For each noise case, `runs` x M robots trajectories: the true robot starts at its spec position with
a heading drawn uniformly in (-pi, pi] and moves open loop with its reference speeds (the observer
with its spec speeds); both estimators get the same noisy measurements (the case's sigmas, which
they are also told) and odometry (the spec's sigmas), and neither knows the initial pose: both start
from eq. 14 with heading 0 (the EKF's covariance from spec.estimator.initial; the MHE's arrival
prior too, plus its heading hypotheses). Results: RMSE over time (position, heading) per estimator
and case, its time average, the steps each needs to come within 1.5x of its final error level, and
the share of trajectories whose heading error is below 0.2 rad at 5 s and stays there.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .metrics import errors as metric_errors
from .metrics import nees_values
from .model import wrap_angle
from .problems import odometry_sigmas
from .sim import EkfEstimator, plant_step_function
from .spec import Spec, load_spec

HEADING_OK = 0.2        # rad
HEADING_OK_FROM = 5.0   # s
SETTLE_FACTOR = 1.5
FINAL_SHARE = 0.25      # the final error level: mean RMSE over the last quarter of the run
ESTIMATORS = ("mhe", "ekf")


@dataclass(frozen=True)
class Trajectory:
    """One robot's simulated run: truth (steps+1, nx), measurements (steps+1, ny), and the
    odometry over each sample (steps, nu) and (steps, nxi): row k is applied from k to k+1."""

    x: np.ndarray
    y: np.ndarray
    u_odo: np.ndarray
    xi_odo: np.ndarray


class _Functions:
    """Numeric CasADi functions of one robot model (the plant and the sensors)."""

    def __init__(self, model):
        import casadi as ca

        x = ca.SX.sym("x", model.nx)
        self.f = plant_step_function(model, "model")
        self.h = ca.Function("h", [x], [model.measure(x)])
        self.model = model


def simulate(model, spec: Spec, x0, measurement_sigma, rng: np.random.Generator,
             steps: int | None = None, functions: _Functions | None = None) -> Trajectory:
    """Open-loop truth with the reference speeds, noisy measurements and odometry."""
    fn = functions or _Functions(model)
    steps = spec.steps if steps is None else steps
    odo_sig = np.array(odometry_sigmas(spec, model.speeds, model.observer_speeds))
    u_sig, xi_sig = odo_sig[:model.nu], odo_sig[model.nu:]
    m_sig = np.asarray(measurement_sigma, float)
    xs = np.zeros((steps + 1, model.nx))
    xs[0] = x0
    u_odo = np.zeros((steps, model.nu))
    xi_odo = np.zeros((steps, model.nxi))
    for k in range(steps):
        t = k * spec.dt
        u = np.asarray(model.reference(t)[1]).ravel()
        xi = np.asarray(model.observer_speed_function(t)).ravel()
        xs[k + 1] = np.asarray(fn.f(xs[k], u, xi)).ravel()
        u_odo[k] = u + u_sig * rng.standard_normal(model.nu)
        xi_odo[k] = xi + xi_sig * rng.standard_normal(model.nxi)
    ys = np.zeros((steps + 1, model.ny))
    for k in range(steps + 1):
        ys[k] = np.asarray(fn.h(xs[k])).ravel() + m_sig * rng.standard_normal(model.ny)
    return Trajectory(xs, ys, u_odo, xi_odo)


def run_estimator(estimator, traj: Trajectory) -> tuple[np.ndarray, np.ndarray, int]:
    """Estimates (steps+1, nx), covariances (steps+1, nx, nx) and the count of failed steps."""
    n = traj.y.shape[0]
    nx = traj.x.shape[1]
    xs, Ps = np.zeros((n, nx)), np.zeros((n, nx, nx))
    estimator.start(traj.y[0])
    xs[0], Ps[0] = estimator.x, estimator.P
    failures = 0
    for k in range(1, n):
        estimator.step(traj.y[k], traj.u_odo[k - 1], traj.xi_odo[k - 1])
        failures += int(estimator.status != 0)
        xs[k], Ps[k] = estimator.x, estimator.P
    return xs, Ps, failures


def errors(model, truth: np.ndarray, est: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position error norm and wrapped heading error over time."""
    return metric_errors(est, truth, list(model.position), model.heading)


def _case_sigmas(spec: Spec) -> list[tuple[float, ...]]:
    from .problems import measurement_sigmas

    kind = spec.observed[0].kind
    cases = spec.noise_cases or [spec.sensors]
    return [measurement_sigmas(c, kind) for c in cases]


def _seed(seed: int, case: int, run: int) -> np.random.SeedSequence:
    return np.random.SeedSequence([seed, case, run])


def _task(args) -> dict:
    """One Monte-Carlo run of one noise case: every robot, both estimators, same data."""
    spec_path, case, run, seed, sigma, package_dir = args
    from .model import team_models
    from .runtime import build
    from .runtime_mhe import MheEstimator

    key = (spec_path, package_dir)
    if key not in _PACKAGES:  # once per worker process
        spec = load_spec(spec_path)
        _PACKAGES[key] = (spec, build(spec, out_dir=package_dir))
    spec, package = _PACKAGES[key]
    rng = np.random.default_rng(_seed(seed, case, run))
    out = {"case": case, "run": run, "robots": []}
    for model, robot in zip(team_models(spec), spec.observed, strict=True):
        x0 = np.array([robot.initial[s] for s in model.states], float)
        x0[model.heading] = math.pi - 2 * math.pi * rng.random()  # uniform in (-pi, pi]
        traj = simulate(model, spec, x0, sigma, rng, functions=_functions(model))
        mhe_p = package.problems[f"{spec.name}_{model.name}_mhe"]
        odo_sigma = mhe_p.odometry_sigma
        result = {"robot": model.name, "heading0": float(x0[model.heading])}
        for name in ESTIMATORS:
            if name == "mhe":
                est = MheEstimator(package, model.name, odometry_sigma=odo_sigma,
                                   measurement_sigma=sigma)
            else:
                est = EkfEstimator(package.ekf(model.name), odo_sigma, sigma)
            xs, Ps, failures = run_estimator(est, traj)
            e_pos, e_head = errors(model, traj.x, xs)
            result[name] = {"position_error": e_pos, "heading_error": e_head,
                            "failures": failures, "nees": _nees(model, traj.x, xs, Ps)}
        out["robots"].append(result)
    return out


_FUNCTIONS: dict = {}
_PACKAGES: dict = {}


def _functions(model) -> _Functions:
    key = (model.name, model.kind, model.dt, model.integrator, model.speeds,
           model.observer_speeds, str(model.reference_exprs), str(model.observer_exprs))
    if key not in _FUNCTIONS:
        _FUNCTIONS[key] = _Functions(model)
    return _FUNCTIONS[key]


def _nees(model, truth, est, Ps) -> np.ndarray:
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


def summarise(errors_pos: np.ndarray, errors_head: np.ndarray, dt: float) -> dict:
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


def compare(spec_path, runs: int = 15, workers: int | None = None, seed: int = 0,
            out_dir=None, progress: bool = True) -> dict:
    """The Monte-Carlo study; writes out_dir/compare.json, compare.csv and compare.png."""
    from tqdm import tqdm

    from .runtime import build

    t_start = time.perf_counter()
    spec_path = str(spec_path)
    spec = load_spec(spec_path)
    out_dir = Path(out_dir if out_dir is not None else Path("results") / spec.name)
    out_dir.mkdir(parents=True, exist_ok=True)
    package = build(spec)  # compile once; the workers load it
    sigmas = _case_sigmas(spec)
    tasks = [(spec_path, c, r, seed, sigmas[c], str(package.directory))
             for c in range(len(sigmas)) for r in range(runs)]
    workers = workers or max(1, min(len(tasks), os.cpu_count() or 1))
    results = []
    bar = tqdm(total=len(tasks), desc="compare", unit="run", disable=not progress)
    if workers == 1:
        for t in tasks:
            results.append(_task(t))
            bar.update()
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for res in pool.map(_task, tasks):
                results.append(res)
                bar.update()
    bar.close()
    results.sort(key=lambda r: (r["case"], r["run"]))
    cases = []
    for c, sigma in enumerate(sigmas):
        robots = [rob for r in results if r["case"] == c for rob in r["robots"]]
        entry = {"case": c + 1, "measurement_sigma": list(sigma), "trajectories": len(robots)}
        for name in ESTIMATORS:
            e_pos = np.array([rob[name]["position_error"] for rob in robots])
            e_head = np.array([rob[name]["heading_error"] for rob in robots])
            nees = np.array([rob[name]["nees"] for rob in robots])
            entry[name] = summarise(e_pos, e_head, spec.dt)
            entry[name]["failures"] = int(sum(rob[name]["failures"] for rob in robots))
            entry[name]["nees_avg"] = float(np.mean(nees[:, 1:][np.isfinite(nees[:, 1:])]))
        cases.append(entry)
    report = {
        "spec": spec.name, "runs": runs, "robots": len(spec.observed), "seed": seed,
        "dt": spec.dt, "steps": spec.steps, "workers": workers,
        "mhe": {"horizon": spec.estimator.horizon, "weights": spec.estimator.weights,
                "heading_hypotheses": spec.estimator.heading_hypotheses,
                "iterations": spec.estimator.iterations},
        "cases": cases,
        "elapsed_s": time.perf_counter() - t_start,
    }
    (out_dir / "compare.json").write_text(json.dumps(report, indent=1), encoding="utf-8")
    _write_csv(out_dir / "compare.csv", report)
    _plot(out_dir / "compare.png", report)
    return report


def table(report: dict) -> str:
    """The summary as a plain text table."""
    lines = ["case est  pos_rmse  head_rmse  pos_steps  head_steps  head_ok"]
    for c in report["cases"]:
        for name in ESTIMATORS:
            s = c[name]
            lines.append(f"{c['case']:>4} {name}  {s['position_rmse_avg']:8.4f}  "
                         f"{s['heading_rmse_avg']:9.4f}  {s['position_steps_to_1_5x_final']:9d}  "
                         f"{s['heading_steps_to_1_5x_final']:10d}  {s['heading_success']:7.2f}")
    return "\n".join(lines)


def _write_csv(path: Path, report: dict) -> None:
    """Long format: case, estimator, step, t, position_rmse, heading_rmse."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["case", "estimator", "step", "t", "position_rmse", "heading_rmse"])
        for c in report["cases"]:
            for name in ESTIMATORS:
                for k, (ep, eh) in enumerate(zip(c[name]["position_rmse"],
                                                 c[name]["heading_rmse"], strict=True)):
                    w.writerow([c["case"], name, k, f"{k * report['dt']:.6g}", f"{ep:.6g}",
                                f"{eh:.6g}"])


def _plot(path: Path, report: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = report["cases"]
    shown = cases[1] if len(cases) > 1 else cases[0]
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    t = np.arange(len(shown["mhe"]["position_rmse"])) * report["dt"]
    for name, style in (("mhe", "-"), ("ekf", "--")):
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
