"""A robot's estimator as the station runs it: its MHE with heading hypotheses, or its EKF.

The heading is not measured and the MHE is not convex in it, so while the window fills one MHE
per initial heading runs side by side; at `keep_until` samples the best is refined (iterated to
convergence, restarted from `restarts` turned headings) and kept alone. This module gives the
numbers of that policy; the policy itself is C (c_runtime/mrs_estimator.inc).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..model import RobotModel
from ..spec import Spec

#: turned restarts of the best hypothesis at the reduction
RESTARTS = 4
#: Gauss-Newton iterations and step tolerance of the reduction's convergence runs
REFINE_ITERATIONS = 30
REFINE_TOLERANCE = 1e-6
#: heading sigma of the arrival prior while hypotheses compete: effectively flat
FLAT_HEADING_SIGMA = 100.0


@dataclass(frozen=True)
class EstimatorProblem:
    template: ClassVar[str] = "estimator"
    prefix: str
    robot: str
    mhe_prefix: str
    ekf_prefix: str
    nx: int
    heading: int
    default_kind: str                 # "mhe" or "ekf"
    hypothesis_headings: tuple[float, ...]
    keep_until: int
    restarts: int
    refine_iterations: int
    refine_tolerance: float
    startup_iterations: int           # of the reduction's, at most this many a sample
    flat_heading_sigma: float


def hypothesis_headings(count: int) -> tuple[float, ...]:
    """Initial headings spread over the circle, the first one 0 (eq. 14's guess)."""
    return tuple(math.remainder(2 * math.pi * i / count, 2 * math.pi) for i in range(count))


def estimator_problem(spec: Spec, model: RobotModel) -> EstimatorProblem:
    est = spec.estimator
    base = f"{spec.name}_{model.name}"
    return EstimatorProblem(
        prefix=f"{base}_estimator", robot=model.name,
        mhe_prefix=f"{base}_mhe", ekf_prefix=f"{base}_ekf",
        nx=model.nx, heading=model.heading,
        default_kind=est.kind,
        hypothesis_headings=hypothesis_headings(est.heading_hypotheses),
        keep_until=est.hypotheses_samples or est.horizon + 1,
        restarts=RESTARTS, refine_iterations=REFINE_ITERATIONS,
        refine_tolerance=REFINE_TOLERANCE, startup_iterations=est.startup_iterations,
        flat_heading_sigma=FLAT_HEADING_SIGMA,
    )
