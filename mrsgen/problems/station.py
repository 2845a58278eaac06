"""The team station: Algorithm 1 per sample in C (c_runtime/mrs_station.inc).

It holds every robot's estimator and the team NMPC; this module gives the numbers its policy is
generated with: which states are positions, the collision rows and their distances, the
covariance margins and the heading jump that restarts the plan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..model import RobotModel, team_layout
from ..spec import Observed, Spec, speed_names
from .base import measurement_sigmas, odometry_sigmas
from .estimator import EstimatorProblem
from .nmpc import NmpcProblem

#: samples with nothing heard from a robot before the station reports it lost: the cmd_vel
#: watchdog of the field's robots, which then stop (a robot base's usual timeout at 10 Hz)
LOST_AFTER = 5
#: a robot whose own collision margin has exceeded max_margin this long is held still
#: (degraded): a lossy link's single missing samples pass, a gap of seconds does not
STILL_AFTER_S = 0.5


def still_after(dt: float) -> int:
    """The samples in a row over max_margin before a robot is held still."""
    return max(1, math.ceil(STILL_AFTER_S / dt - 1e-9))


def lost_speed_sigmas(robot: Observed) -> tuple[float, ...]:
    """What a lost robot's estimator assumes of its speeds: zero, with a standard deviation of
    half the largest speed its limits allow, so that its covariance, and with it the collision
    margin the others keep from it, grows to the spec's max_margin within a few samples."""
    return tuple(max(abs(robot.limits[s][0]), abs(robot.limits[s][1]), 2e-3) / 2
                 for s in speed_names(robot.kind, robot.holonomic))


@dataclass(frozen=True)
class StationProblem:
    template: ClassVar[str] = "station"
    prefix: str
    nmpc_prefix: str
    uniform: bool                     # every robot has the team's states and speeds
    robots: tuple[str, ...]
    estimators: tuple[str, ...]       # the robots' estimator prefixes, in team order
    M: int
    nx: int                           # the team's state space (NMPC's)
    nu: int                           # the most speeds of a robot: the stride of u arrays
    ny: int                           # the most measurements of a robot: the stride of y
    nxi: int
    state_slots: tuple[tuple[int, ...], ...]   # per robot: its estimator's states in the team's
    nu_of: tuple[int, ...]            # each robot's speeds
    u_offsets: tuple[int, ...]        # where the NMPC's team controls hold them
    ny_of: tuple[int, ...]            # each robot's measurements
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
    startup_robots: int               # robots reducing their hypotheses in one sample
    startup_iterations: int           # each one's Gauss-Newton iterations a sample
    sample_iterations: int            # the most a robot's single MHE iterates a sample
    work_bound: tuple[str, ...]       # the worst sample's work, in iterations (header lines)
    # the lost-robot policy (c_runtime/mrs_station_lost.inc)
    odometry_sigmas: tuple[tuple[float, ...], ...]     # per robot: own speeds, the observer's
    measurement_sigmas: tuple[tuple[float, ...], ...]
    lost_speed_sigmas: tuple[tuple[float, ...], ...]   # a lost robot's speeds' noise
    lost_after: int = LOST_AFTER
    still_after: int = 1              # samples over max_margin before a robot is held still


def station_problem(spec: Spec, models: list[RobotModel], estimators: list[EstimatorProblem],
                    nmpc: NmpcProblem) -> StationProblem:
    """The station's IR: Algorithm 1's data over the robots' estimators and the NMPC."""
    col = spec.controller.collision
    layout = team_layout(models)
    return StationProblem(
        prefix=f"{spec.name}_station", nmpc_prefix=nmpc.prefix, uniform=nmpc.uniform,
        robots=tuple(m.name for m in models),
        estimators=tuple(e.prefix for e in estimators),
        M=len(models), nx=layout.nx, nu=layout.nu_max, ny=layout.ny_max, nxi=models[0].nxi,
        state_slots=layout.slots, nu_of=nmpc.nu_of, u_offsets=nmpc.u_offsets,
        ny_of=layout.ny, heading=layout.heading,
        dt=float(spec.dt), positions=layout.position,
        row_a=nmpc.row_a, row_b=nmpc.row_b, row_distances=nmpc.row_distances,
        margin_sigmas=float(col.margin_sigmas) if col else 0.0,
        max_margin=float(col.max_margin) if col else 0.0,
        replan_heading_jump=float(spec.solver.replan_heading_jump),
        default_estimate=spec.estimator.kind,
        startup_robots=min(spec.estimator.startup_robots, len(models)),
        startup_iterations=spec.estimator.startup_iterations,
        sample_iterations=max(e.sample_iterations for e in estimators),
        work_bound=work_bound(estimators[0], nmpc, min(spec.estimator.startup_robots,
                                                          len(models))),
        odometry_sigmas=tuple(odometry_sigmas(spec, m.speeds, m.observer_speeds)
                              for m in models),
        measurement_sigmas=tuple(measurement_sigmas(spec.sensors, m.kind) for m in models),
        lost_speed_sigmas=tuple(lost_speed_sigmas(r) for r in spec.observed),
        still_after=still_after(spec.dt),
    )


def work_bound(estimator: EstimatorProblem, nmpc: NmpcProblem,
               startup_robots: int) -> tuple[str, ...]:
    """What one sample can cost at most, known when the code is generated: the lines the
    station's header states."""
    e = estimator
    hypotheses = len(e.hypothesis_headings)
    stages = nmpc.N
    rows = len(nmpc.row_a) * stages
    if nmpc.structured:
        working = (f"at most {nmpc.working_capacity} constraints, the QP's capacity, of its "
                   f"{nmpc.nq} bounds and {rows} collision rows")
        change = ("each change O(nw^2) on the working set's factor, nw <= "
                  f"{nmpc.working_capacity}, and Riccati sweeps of the robots it touches")
    else:
        working = f"at most {nmpc.nq} bounds and {rows} collision rows"
        change = "each change one O(n^2) factor update"
    return nmpc.budget.lines() + (
        f"NMPC preparation: {stages} stages linearised and condensed, the QP factorised and the "
        f"last feedback's working set re-added ({working}), plus one new plan's initialisation "
        "after a heading jump;",
        f"NMPC feedback: at most {nmpc.qp_cap} active-set changes over at most 2 QPs of "
        f"{nmpc.nq} variables ({change});",
        f"each robot's MHE: {hypotheses} hypotheses' real-time iterations side by side for the "
        f"first {e.keep_until} samples, then at most {e.startup_iterations} Gauss-Newton "
        f"iterations a sample reducing them ({e.refine_iterations} at most per hypothesis and "
        f"per turned restart, {max(e.restarts - 1, 0)} restarts), then one real-time iteration; "
        f"at most {startup_robots} robots reduce in one sample (the others wait in team order);",
        e.budget.line(nmpc.budget.flop_rate),
    )
