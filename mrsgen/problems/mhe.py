"""The moving horizon estimator of one observed robot (paper eq. 5-6, Section 3.1).

Window at sample q: states x_{q-NE..q}, and per interval the robot's speeds u and the observer's
speeds xi (both measured by odometry) as decision variables; multiple shooting dynamics; LSQ cost

    ||x_{q-NE} - xbar||^2_A + sum_k ||y_k - h(x_k)||^2_V + sum_k ||[u_k; xi_k] - odometry_k||^2_W,

subject to bounds on the robot's speeds and (spec estimator.state_bounds) on the states.

The generated C solves its Gauss-Newton system stage-wise: the GN system of this LSQ problem is a
linear-Gaussian smoothing problem, so a Kalman filter forward and a Rauch-Tung-Striebel pass
backward give the exact GN step in O(NE) (covariance form: A^-1, V^-1 and W^-1 are the prior,
measurement and odometry covariances). This module only computes the data the template renders.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import casadi as ca

from ..model import RobotModel
from ..spec import Spec
from .base import (
    CFunction,
    RobotEstimator,
    estimator_weights,
    gate_threshold,
    robot_estimator_fields,
)

# Speed bounds are the robot's limits widened by this share of their range plus this many odometry
# sigmas: odometry is noisy, and a bound meant for the controller must not bias the estimate.
BOUND_MARGIN_RANGE = 0.1
BOUND_MARGIN_SIGMAS = 3.0
NO_BOUND = 1e20  # |bound| >= this means "no bound" (the observer's speeds have none)
# iterate() and set_iterations() accept 1..MAX_ITERATIONS Gauss-Newton iterations (a bound on the
# work of one call; the spec's startup_iterations are at most this many too)
MAX_ITERATIONS = 10000
# The window's smoothed state is evidence against the arrival prior only where the window has
# settled there: its last Gauss-Newton step within this squared Mahalanobis distance (of the
# prediction) at that sample. An iterate still on its way (a hypothesis just reduced, a turn)
# moved Problem M's case-1 robots into a wrong heading basin for seconds.
ARRIVAL_SETTLED_STEP = 1.0


@dataclass(frozen=True)
class MheProblem(RobotEstimator):
    """initial_sigma gives the arrival cost's first A = diag(sigma^-2); the sigmas are the
    default noise, which set_noise replaces at run time."""

    template: ClassVar[str] = "mhe"
    ne: int                                # NE: intervals of a full window (NE + 1 samples)
    heading: int                           # index of phi in the state
    weight_power: int                      # 2: inverse variance, 1: inverse sigma, 0: explicit
    odometry_weight: tuple[float, ...]     # W and V diagonals from the spec's rule
    measurement_weight: tuple[float, ...]
    w_lower: tuple[float, ...]             # bounds on [u; xi] (+-NO_BOUND: none)
    w_upper: tuple[float, ...]
    x_lower: tuple[float, ...]             # bounds on the states (spec estimator.state_bounds;
    x_upper: tuple[float, ...]             # +-NO_BOUND: none)
    iterations: int                        # GN iterations per sample (1 = RTI)
    tolerance: float                       # step size that counts as converged
    huber: float                           # Huber threshold in sigmas (0: quadratic loss)
    max_iterations: int                    # iterate()'s cap (MAX_ITERATIONS)
    arrival_threshold: float               # chi2 quantile: a smoothed arrival mean beyond (0: no)
    arrival_settled_step: float            # ... where its last step was within this
    functions: tuple[CFunction, ...]

    @property
    def bounded(self) -> tuple[int, ...]:
        """1 for each noise variable with a bound (not +-NO_BOUND)."""
        return tuple(int(lo > -NO_BOUND or hi < NO_BOUND)
                     for lo, hi in zip(self.w_lower, self.w_upper, strict=True))

    @property
    def x_bounded(self) -> tuple[int, ...]:
        """1 for each state with a bound."""
        return tuple(int(lo > -NO_BOUND or hi < NO_BOUND)
                     for lo, hi in zip(self.x_lower, self.x_upper, strict=True))

    @property
    def bounded_states(self) -> tuple[str, ...]:
        """The names of the bounded states (for the header)."""
        return tuple(s for s, b in zip(self.states, self.x_bounded, strict=True) if b)

    @property
    def state_bounds(self) -> bool:
        """Any state bounded: the generated C holds states at their bounds only then."""
        return any(self.x_bounded)



def speed_bounds(spec: Spec, model: RobotModel,
                 sigmas: tuple[float, ...]) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The MHE's bounds on the speeds it estimates: the robot's limits widened by a share of
    their range and some odometry sigmas; the observer's unbounded (NO_BOUND)."""
    robot = next(r for r in spec.observed if r.name == model.name)
    lower, upper = [], []
    for i, name in enumerate(model.speeds):
        lo, hi = robot.limits[name]
        margin = BOUND_MARGIN_RANGE * (hi - lo) + BOUND_MARGIN_SIGMAS * sigmas[i]
        lower.append(lo - margin)
        upper.append(hi + margin)
    lower += [-NO_BOUND] * model.nxi
    upper += [NO_BOUND] * model.nxi
    return tuple(lower), tuple(upper)


def state_bounds(spec: Spec, model: RobotModel) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Per state (phi like any other component, no wrapping), +-NO_BOUND where none."""
    bounds = spec.estimator.state_bounds
    lower = tuple(float(bounds[s][0]) if s in bounds else -NO_BOUND for s in model.states)
    upper = tuple(float(bounds[s][1]) if s in bounds else NO_BOUND for s in model.states)
    return lower, upper


def mhe_problem(spec: Spec, model: RobotModel) -> MheProblem:
    """The MHE IR of one robot: its CasADi functions, weights, bounds and window."""
    prefix = f"{spec.name}_{model.name}_mhe"
    est = spec.estimator
    x, u, xi = model.symbols()
    w = ca.vertcat(u, xi)
    y = ca.SX.sym("y", model.ny)
    xn = model.discrete(x, u, xi)
    h = model.measure(x)
    dynamics = ca.Function("dynamics", [x, w], [xn, ca.jacobian(xn, x), ca.jacobian(xn, w)])
    measure = ca.Function("measure", [x], [h, ca.jacobian(h, x)])
    guess = ca.Function("initial_guess", [y], [model.initial_guess(y)])
    common = robot_estimator_fields(spec, model, prefix)
    odo_sigma, meas_sigma = common["odometry_sigma"], common["measurement_sigma"]
    lower, upper = speed_bounds(spec, model, odo_sigma)
    x_lower, x_upper = state_bounds(spec, model)
    power = {"inverse_variance": 2, "inverse_sigma": 1, "explicit": 0}[est.weights]
    return MheProblem(
        **common,
        ne=est.horizon,
        heading=model.heading,
        weight_power=power,
        odometry_weight=estimator_weights(spec, odo_sigma, est.odometry_weights),
        measurement_weight=estimator_weights(spec, meas_sigma, est.measurement_weights),
        w_lower=lower, w_upper=upper,
        x_lower=x_lower, x_upper=x_upper,
        iterations=est.iterations if isinstance(est.iterations, int) else 1,
        tolerance=1e-10,
        huber=est.huber_threshold if est.robust_loss == "huber" else 0.0,
        max_iterations=MAX_ITERATIONS,
        arrival_threshold=gate_threshold(est.arrival_smoothing_probability, model.nx),
        arrival_settled_step=ARRIVAL_SETTLED_STEP,
        functions=(
            CFunction("mhe_dynamics", dynamics, ("x", "v"), ("xn", "F", "G")),
            CFunction("mhe_measure", measure, ("x",), ("h", "H")),
            CFunction("mhe_initial_guess", guess, ("y",), ("x",)),
        ),
    )
