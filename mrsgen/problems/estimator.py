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
from .base import robot_estimator_fields
from .budget import EstimatorBudget, estimator_budget, mhe_iteration_flops

#: turned restarts of the best hypothesis at the reduction
RESTARTS = 4
#: Gauss-Newton iterations and step tolerance of the reduction's convergence runs
REFINE_ITERATIONS = 30
REFINE_TOLERANCE = 1e-6
#: the converged mode's iterations a sample at most, and the step tolerance of both modes
CONVERGED_ITERATIONS = 50
CONVERGED_TOLERANCE = 1e-8
#: heading sigma of the arrival prior while hypotheses compete: effectively flat
FLAT_HEADING_SIGMA = 100.0
#: a measurement farther from the last one taken than the robot and the observer can move apart
#: since, plus this many sigmas of the two measurements' positions, is implausible (refused)
JUMP_SIGMAS = 5.0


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
    budget: EstimatorBudget           # the single MHE's iterations a sample, and why
    settled_sigmas: float             # a real-time step within these: the window is settled
    sample_tolerance: float           # the further iterations' step tolerance (converged)
    sample_restarts: int              # 1: the converged mode's turned restarts every sample
    # what the station's data are checked against before the MHE or EKF sees them
    ny: int
    nu: int
    nxi: int
    dt: float
    angle_mask: tuple[int, ...]       # 1 where a measurement row is an angle
    min_range: float
    max_range: float
    speed_box: tuple[float, ...]      # |odometry| beyond: not odometry (robot's, observer's)
    robot_speed: float                # m/s: the most the robot's linear speeds reach together
    # the sigmas the jump gate starts with (set_noise replaces them, as it does the MHE's)
    odometry_sigma: tuple[float, ...]       # the robot's speeds, then the observer's
    measurement_sigma: tuple[float, ...]
    robot_linear: tuple[int, ...]     # 1 where a robot speed is linear (not the turn rate)
    jump_sigmas: float
    observer_axes: tuple[int, ...]    # where the observer's vx, vy, vz are in xi (-1: none)

    @property
    def nw(self) -> int:
        """The MHE's process-noise variables: the robot's speeds, then the observer's."""
        return self.nu + self.nxi

    @property
    def sample_iterations(self) -> int:
        """The single MHE's iterations a sample the estimator drives (a count is the MHE's own:
        every hypothesis takes it in its feedback)."""
        return 1 if self.budget.mode == "count" else self.budget.sample_iterations


def hypothesis_headings(count: int) -> tuple[float, ...]:
    """Initial headings spread over the circle, the first one 0 (eq. 14's guess)."""
    return tuple(math.remainder(2 * math.pi * i / count, 2 * math.pi) for i in range(count))


def estimator_problem(spec: Spec, model: RobotModel) -> EstimatorProblem:
    """The robot estimator's IR: the station's policy over the robot's MHE and EKF."""
    est = spec.estimator
    base = f"{spec.name}_{model.name}"
    shared = robot_estimator_fields(spec, model, base)
    robot = next(r for r in spec.observed if r.name == model.name)
    linear = [max(abs(v) for v in robot.limits[n]) for n in model.speeds if n != "wz"]
    sigma = shared["measurement_sigma"]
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
        budget=estimator_budget(est.iterations, spec.solver.budget, float(spec.dt),
                                spec.solver.flop_rate, len(spec.observed),
                                mhe_iteration_flops(model.nx, model.ny, model.nu + model.nxi,
                                                    est.horizon), CONVERGED_ITERATIONS),
        settled_sigmas=0.0 if est.iterations == "converged" else est.settled_sigmas,
        sample_tolerance=CONVERGED_TOLERANCE if est.iterations == "converged"
        else REFINE_TOLERANCE,
        sample_restarts=int(est.iterations == "converged"),
        ny=model.ny, nu=model.nu, nxi=model.nxi, dt=float(spec.dt),
        angle_mask=tuple(int(i in model.angle_measurements) for i in range(model.ny)),
        min_range=shared["min_range"], max_range=shared["max_range"],
        speed_box=shared["speed_box"], robot_speed=math.hypot(*linear),
        odometry_sigma=tuple(shared["odometry_sigma"]), measurement_sigma=tuple(sigma),
        robot_linear=tuple(int(n != "wz") for n in model.speeds), jump_sigmas=JUMP_SIGMAS,
        observer_axes=observer_axes(model),
    )


def observer_axes(model: RobotModel) -> tuple[int, ...]:
    """Where the observer's vx, vy, vz are in its odometry xi (-1: none); its wz is the last,
    as in the robots' speeds (spec.speed_names): the jump gate moves a measured position with
    them."""
    names = model.observer_speeds
    return tuple(names.index(n) if n in names else -1 for n in ("vx", "vy", "vz"))
