"""The team station: Algorithm 1 per sample in C (c_runtime/mrs_station.inc).

It holds every robot's estimator and the team NMPC; this module gives the numbers its policy is
generated with: which states are positions, the collision rows and their distances, the
covariance margins and the heading jump that restarts the plan.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..model import RobotModel
from ..spec import Spec
from .estimator import EstimatorProblem
from .nmpc import NmpcProblem


@dataclass(frozen=True)
class StationProblem:
    template: ClassVar[str] = "station"
    prefix: str
    nmpc_prefix: str
    robots: tuple[str, ...]
    estimators: tuple[str, ...]       # the robots' estimator prefixes, in team order
    M: int
    nx: int
    nu: int
    ny: int
    nxi: int
    heading: int
    dt: float
    positions: tuple[int, ...]        # state indices of the position (the collision rows')
    row_a: tuple[int, ...]
    row_b: tuple[int, ...]            # -1: the observing robot
    row_distances: tuple[float, ...]  # the spec's: 2 rc, rc + rp
    margin_sigmas: float
    max_margin: float
    replan_heading_jump: float
    default_estimate: str             # "mhe" or "ekf"


def station_problem(spec: Spec, models: list[RobotModel], estimators: list[EstimatorProblem],
                    nmpc: NmpcProblem) -> StationProblem:
    col = spec.controller.collision
    m0 = models[0]
    return StationProblem(
        prefix=f"{spec.name}_station", nmpc_prefix=nmpc.prefix,
        robots=tuple(m.name for m in models),
        estimators=tuple(e.prefix for e in estimators),
        M=len(models), nx=m0.nx, nu=m0.nu, ny=m0.ny, nxi=m0.nxi, heading=m0.heading,
        dt=float(spec.dt), positions=tuple(m0.position),
        row_a=nmpc.row_a, row_b=nmpc.row_b, row_distances=nmpc.row_distances,
        margin_sigmas=float(col.margin_sigmas) if col else 0.0,
        max_margin=float(col.max_margin) if col else 0.0,
        replan_heading_jump=float(spec.solver.replan_heading_jump),
        default_estimate=spec.estimator.kind,
    )
