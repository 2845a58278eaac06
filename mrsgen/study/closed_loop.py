"""The main job: build the spec's package, run Algorithm 1, write results.json and the plots."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..loop import Log, simulate
from ..loop.faults import Faults
from ..runtime import build
from ..spec import Spec
from .metrics import results
from .plots import plot_run


def run_closed_loop(spec: Spec, estimator: str, controller: str, *, seed: int = 0,
                    plant: str = "model", out: Path | None = None,
                    faults: Faults | None = None, progress: bool = False,
                    bag: Path | None = None) -> tuple[dict[str, Any], list[Path]]:
    """`mrsgen simulate`: results.json and the plots in out (if given), the run's rosbag2 in
    bag (if given: study.bag)."""
    package = build(spec)
    log = simulate(spec, package, estimator=estimator, controller=controller, seed=seed,
                   plant=plant, faults=faults, progress=progress)
    result = results(log)
    result["seed"] = seed
    return result, write_run(result, log, out, bag)


def write_run(result: dict[str, Any], log: Log, out: Path | None, bag: Path | None) -> list[Path]:
    """A run's results.json and plots in out, its rosbag2 in bag (each if given; simulate's
    and the field's alike); the plots written."""
    plots: list[Path] = []
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps(result, indent=1) + "\n")
        plots = plot_run(log, out)
    if bag is not None:
        from .bag import write_bag

        write_bag(log, bag)
    return plots
