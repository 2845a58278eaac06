"""The per-sample work budget: the spec's fraction of the sample time, turned into the counts the
generated code keeps.

A robot's deadline is its sample time. The spec states the share of it the station may spend
(`solver.budget`, default 0.1: the rest of the sample is the robot's own: sensing, the network,
the drivers, and the margin against a slow sample) and the rate its computer sustains on the
solvers' kernels (`solver.flop_rate`, default that of the x86-64 machines this project is
measured on; `mrsgen bench` measures it on the machine it runs on). The NMPC feedback's QP may
spend QP_SHARE of the budget; the rest covers the estimators, the linearisation, the warm
start and the margins.

The bound is a count of active-set changes, not a clock read inside the QP: a count gives the
same plan for the same inputs on every machine and in every run (campaigns, the C example
program and its replay reproduce the Python loop sample for sample), needs no timer on a
microcontroller, and does not make the answer worse exactly when the machine is loaded. The
count comes from an upper bound of one change's arithmetic (a full working set) at the stated
rate, so at that rate a capped feedback still ends within its share.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

#: the budget's share the NMPC feedback's QP may spend (the rest: estimators, preparation)
QP_SHARE = 0.5
#: the count is kept within these bounds (the settings' range of set_options)
MIN_QP_CHANGES, MAX_QP_CHANGES = 1, 1_000_000


@dataclass(frozen=True)
class QpSize:
    """What one active-set change of the team QP works on."""

    structured: bool
    nq: int        # QP variables
    n_rows: int    # collision rows (all stages)
    n_stages: int
    nx: int        # states per robot
    nu: int        # most speeds of a robot
    block: int     # most variables of a robot (N nu)
    working: int   # the structured QP's working-set capacity
    robots: int = 1   # blocks of the Hessian (robots) a step may touch


def change_flops(size: QpSize, working: int | None = None) -> float:
    """The floating-point operations of one active-set change with `working` constraints in the
    working set; by default a full one (the structured QP's capacity): an upper bound.

    Structured (mrs_qps.inc): one Riccati sweep (a robot's H^-1 of a normal and the states it
    drives, ~4 N (nx + nu)^2) for each block of the new constraint (two for a pair row), its
    couplings with the working set (2 nw nx), the Schur factor's row and the dual step
    (2 nw^2), the step itself (a sweep for each robot it touches: all at most), the rows'
    values and the scan of bounds and rows. Dense (mrs_qp.c): the null-space update (~6 nq^2)
    and every row's value (2 nq rows)."""
    if size.structured:
        nw = size.working if working is None else min(working, size.working)
        sweep = 4 * size.n_stages * (size.nx + size.nu) ** 2
        return float((2 + size.robots) * sweep + 2 * nw * size.nx + 2 * nw ** 2
                     + 2 * (size.nq + size.n_rows * size.nx))
    return float(6 * size.nq ** 2 + 2 * size.nq * size.n_rows)


@dataclass(frozen=True)
class Budget:
    """The budget of one sample and the QP's count that keeps within it."""

    fraction: float        # of the sample time
    seconds: float         # fraction x dt
    flop_rate: float       # flop/s the count assumes
    change_flops: float    # one active-set change at most
    qp_changes: int        # the feedback QP's cap
    given: bool            # the cap was given in the spec (solver.active_set_changes)
    size: QpSize

    @property
    def change_seconds(self) -> float:
        """One active-set change's bound in seconds at the assumed flop rate."""
        return self.change_flops / self.flop_rate

    @property
    def qp_seconds(self) -> float:
        """The capped feedback's QP work at the stated rate."""
        return self.qp_changes * self.change_seconds

    def lines(self) -> tuple[str, ...]:
        """What the headers state about it."""
        how = ("spec solver.active_set_changes" if self.given else
               f"{QP_SHARE:g} of the budget over one change's bound, {self.change_flops:.3g} "
               f"flops at {self.flop_rate:.3g} flop/s (solver.flop_rate)")
        return (
            f"budget: {self.fraction:g} of the {self.seconds / self.fraction * 1e3:g} ms sample "
            f"(solver.budget) = {self.seconds * 1e3:.3g} ms of work a sample;",
            f"the NMPC feedback's QP: at most {self.qp_changes} active-set changes ({how}): "
            f"{self.qp_seconds * 1e3:.3g} ms at that rate.",
        )


def qp_budget(fraction: float, dt: float, flop_rate: float, size: QpSize,
              given: int | None = None) -> Budget:
    """The budget of a spec's sample and the QP's cap from it (or the spec's own cap)."""
    flops = change_flops(size)
    seconds = fraction * dt
    changes = int(QP_SHARE * seconds * flop_rate // flops)
    changes = given or max(MIN_QP_CHANGES, min(MAX_QP_CHANGES, changes))
    return Budget(fraction=float(fraction), seconds=float(seconds), flop_rate=float(flop_rate),
                  change_flops=flops, qp_changes=int(changes), given=given is not None,
                  size=size)


#: the budget's share every robot's estimator together may spend on iterating a window that is
#: not settled (the rest of the non-QP half: the hypotheses' real-time iterations and their
#: reduction, the NMPC's preparation, the margins)
ESTIMATOR_SHARE = 0.25
#: the most Gauss-Newton iterations a sample a budget gives one robot's MHE (from a real-time
#: iterate GN converges in a few; more only pays for windows that will not converge anyway)
MAX_SAMPLE_ITERATIONS = 20


def mhe_iteration_flops(nx: int, ny: int, nw: int, ne: int) -> float:
    """An upper bound of one Gauss-Newton iteration of the stage-wise MHE (mrs_mhe.inc) over a
    full window: per stage the measurement update (P H', H P H', the NY Cholesky and solves),
    the prediction F P F' + G Q G', the NX Cholesky and the smoother gains' solves, the
    backward pass; doubled for the linearisation and the iterated mode's line search."""
    stage = (2 * nx * nx * ny + 2 * nx * ny * ny + ny ** 3 / 3 + 4 * nx * ny * ny
             + 4 * nx ** 3 + 2 * nx * nx * nw + nx ** 3 / 3 + 2 * nx ** 3 + 2 * nx * nx * nw
             + 2 * nx * (nx + nw))
    return float(2 * (ne + 1) * stage)


@dataclass(frozen=True)
class EstimatorBudget:
    """The iterations a sample one robot's MHE may spend, and where the count came from."""

    mode: str                 # "count" (spec estimator.iterations), "budget" or "converged"
    sample_iterations: int    # the single MHE's Gauss-Newton iterations a sample at most
    iteration_flops: float    # one iteration's bound
    robot_seconds: float      # the robot's share of the budget (budget mode)

    def line(self, flop_rate: float) -> str:
        """What the station's header states about it."""
        it = self.sample_iterations
        if self.mode == "budget":
            return (f"each robot's estimator: {ESTIMATOR_SHARE:g} of the budget over the team = "
                    f"{self.robot_seconds * 1e3:.3g} ms a robot: at most {it} Gauss-Newton "
                    f"iterations a sample (one iteration's bound {self.iteration_flops:.3g} "
                    f"flops: {it * self.iteration_flops / flop_rate * 1e3:.3g} ms at that "
                    "rate; beyond the real-time one only while its window is not settled);")
        if self.mode == "converged":
            return (f"each robot's estimator: iterated to convergence, at most {it} Gauss-Newton "
                    "iterations a sample (estimator.iterations: converged: no budget);")
        return (f"each robot's estimator: {it} Gauss-Newton iteration(s) a sample per "
                "hypothesis (estimator.iterations);")


def estimator_budget(mode: int | str, fraction: float, dt: float, flop_rate: float,
                     robots: int, iteration_flops: float, converged: int) -> EstimatorBudget:
    """The single MHE's iterations a sample: the spec's count, the robot's share of the budget
    (ESTIMATOR_SHARE over the team, at most MAX_SAMPLE_ITERATIONS), or `converged` (studies)."""
    seconds = ESTIMATOR_SHARE * fraction * dt / robots
    if mode == "budget":
        count = max(1, min(MAX_SAMPLE_ITERATIONS, int(seconds * flop_rate // iteration_flops)))
        return EstimatorBudget("budget", count, iteration_flops, seconds)
    if mode == "converged":
        return EstimatorBudget("converged", converged, iteration_flops, seconds)
    return EstimatorBudget("count", int(mode), iteration_flops, seconds)


#: a measured rate needs this many samples with active-set changes
MIN_RATE_SAMPLES = 8


def measured_flop_rate(size: QpSize, feedback_s: Sequence[float], changes: Sequence[int],
                       working: Sequence[int]) -> float | None:
    """The rate (flop/s) a machine sustains on the QP, from a closed loop's feedbacks: their
    seconds against their changes' operations (changes x change_flops at the working set they
    reached), a least-squares line whose slope is seconds per flop (the intercept: the
    feedback's fixed work). None with too few samples that changed the working set."""
    import numpy as np

    t = np.asarray(feedback_s, dtype=float)
    flops = np.array([c * change_flops(size, int(w)) for c, w in zip(changes, working,
                                                                     strict=True)])
    if np.count_nonzero(flops) < MIN_RATE_SAMPLES:
        return None
    slope = np.linalg.lstsq(np.vstack([np.ones_like(flops), flops]).T, t, rcond=None)[0][1]
    return float(1.0 / slope) if slope > 0 else None
