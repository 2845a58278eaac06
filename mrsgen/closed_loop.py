"""The main job: build the spec's solvers, run Algorithm 1, write results.json and the plots."""

from __future__ import annotations

import json
from pathlib import Path

from .metrics import results
from .plots import plot_run
from .runtime import build
from .sim import EkfEstimator, ReferenceSpeeds, simulate
from .spec import Spec


def make_controller(package, name: str):
    """The team controller by name: the generated NMPC, or the reference speeds."""
    from .model import team_models

    if name == "reference":
        return ReferenceSpeeds(team_models(package.spec))
    from .runtime_nmpc import NmpcController

    return NmpcController(package)


def make_estimator_factory(package, name: str):
    """A function model -> estimator of that robot, or None for true-state feedback."""
    if name == "truth":
        return None
    if name == "ekf":
        return lambda model: EkfEstimator(package.ekf(model.name))
    from .runtime_mhe import MheEstimator

    return lambda model: MheEstimator(package, model.name)


def run_closed_loop(spec: Spec, estimator: str, controller: str, *, seed: int = 0,
                    plant: str = "model", out: Path | None = None,
                    progress: bool = False) -> tuple[dict, list[Path]]:
    package = build(spec)
    log = simulate(spec, make_estimator_factory(package, estimator),
                   make_controller(package, controller), seed=seed, estimator_name=estimator,
                   controller_name=controller, plant=plant, progress=progress)
    result = results(log)
    result["seed"] = seed
    plots: list[Path] = []
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps(result, indent=1) + "\n")
        plots = plot_run(log, out)
    return result, plots
