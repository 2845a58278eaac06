"""The team's centralised NMPC (paper eq. 7-12): Gauss-Newton RTI, multiple shooting, condensing.

Formulation "reach" (the default) adds to the paper's terminal cost a price of the turn the
horizon cannot see. A nonholonomic robot whose heading is off by e at stage N still has to turn
in place for T = |e| / w_max while its reference moves on at v (then catch up at the speed limit
U): that costs about a1 |e| + a3 |e|^3 beyond the horizon, with a1 = (R_w w_max^2 + R_v v U) /
(w_max dt) (the controls) and a3 = Q_p v^2 U / (3 dt w_max^3 (U - v)) (the lag), Q_p the mean
position weight. The terminal stage costs c |e|^3 more, c = a3 + a1 / pi^2 (the model's value at
e = pi): nil near e = 0, so the paper's tracking is unchanged, and at e = pi more than driving
backwards along the path, which the paper's NLP prefers when the U-turn is longer than the
horizon. Holonomic robots need no turn (c = 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import casadi as ca
import numpy as np

from ..model import (
    TIME,
    RobotModel,
    collision_pairs,
    initial_team_state,
    lifted_discrete,
    observer_constraint,
    pair_constraint,
    team_layout,
)
from ..spec import ALL_SPEEDS, Spec, robot_weights
from .base import CFunction
from .budget import MAX_QP_CHANGES, Budget, QpSize, qp_budget

QP_INF = 1e20
#: the turn's price: the catch-up speed is at least this share of the speed limit (a reference
#: faster than the robot can never be caught up with; the price stays finite)
MIN_CATCH_UP = 0.1
#: quadratic weight on the slacks of soft constraints (keeps the QP strictly convex)
SOFT_QUADRATIC = 1e-2
#: the box of the states a call is given: each position within POSITION_BOX of its reference,
#: POSITION_BOX = BOX_SCALE * (the team's extent: the farthest reference position over the
#: spec's duration or initial position from the observer) + BOX_MARGIN; each heading within
#: HEADING_BOX of its reference (headings are integrated, not wrapped: turns add up)
BOX_SCALE, BOX_MARGIN, HEADING_BOX = 10.0, 100.0, 1e6
#: |t| of a call at most (s): beyond, t + k dt keeps too few digits of dt
MAX_TIME = 1e9
#: a collision row keeps at most this much more than the spec's distance (set_row_distances)
MAX_ROW_MARGIN = 10.0
#: the settings' ranges: Gauss-Newton steps per sample (as the spec's solver.iterations),
#: steps of solve_to, the cap of a feedback's active-set changes
MAX_ITERATIONS, MAX_SOLVE_ITER = 100, 1000
#: the structured QP's working set holds at most this many constraints (bounds and rows; fewer
#: when fewer can be independent, working_capacity): its Schur factor is the lower triangle of
#: WORKING_SET_MAX^2 doubles
WORKING_SET_MAX = 224
#: m: how far a fed-back state may move a robot's linearised positions from the prepared plan
#: before the rows pruned at preparation are checked again (at feedback, for that robot's pairs)
PRUNE_ALLOWANCE = 0.05


@dataclass(frozen=True)
class NmpcRow:
    """One collision constraint at one stage: robots a and b (b = -1: the observing robot)."""

    kind: str  # "pair" or "observer"
    a: int
    b: int


@dataclass(frozen=True)
class NmpcProblem:
    template: ClassVar[str] = "nmpc"
    prefix: str
    robots: tuple[str, ...]
    states: tuple[str, ...]            # the team's state space (model.TeamLayout)
    speeds: tuple[str, ...]            # the team's speeds united (each robot has some)
    robot_speeds: tuple[tuple[str, ...], ...]   # each robot's own speeds
    observer_speeds: tuple[str, ...]
    M: int
    nx: int
    nu: int                            # the most speeds of a robot (the stride of B's slots)
    nxi: int
    N: int
    dt: float
    Q: tuple[float, ...]      # M*nx, robot-major (0 on a state a robot lacks)
    R: tuple[float, ...]      # mnu: each robot's own speeds in turn
    P: tuple[float, ...]      # M*nx
    heading: int
    u_min: tuple[float, ...]  # mnu
    u_max: tuple[float, ...]
    rows: tuple[NmpcRow, ...]  # the collision rows of one stage (stages 1..N repeat them)
    robot_radius: float
    observer_radius: float
    soft: bool
    soft_weight: float
    soft_quadratic: float
    iterations: int
    kkt_tolerance: float
    budget: Budget                     # the sample's budget and the feedback QP's cap from it
    converged_qp_max_iter: int         # ... of one QP of the converged mode (solve, iterate)
    integrator: str
    formulation: str                   # "reach" or "paper"
    turn_price: tuple[tuple[float, ...], ...]  # per robot (A, B, D, U): c(v) below (zeros: none)
    forward_speed: int                 # index of vx among the speeds (the reference's speed v)
    observer_turn: int                 # index of wz among the observer's speeds
    min_catch_up: float                # the turn's price: catch-up speed >= this share of U
    constraint_states: tuple[int, ...]  # states the collision constraints depend on
    position_box: float                # m: a given position this far from its reference at most
    a_nonzeros: tuple[tuple[int, int], ...]  # structural nonzeros (row, col) of dx+/dx
    b_nonzeros: tuple[tuple[int, int], ...]  # ... of dx+/du (union over the robots)
    functions: tuple[CFunction, ...]
    structured: bool = False          # the structured QP (mrs_qps.inc) instead of mrs_qp
    working_capacity: int = 1         # its working set's capacity
    bounded_variables: int = 0        # QP variables with a finite limit (one bound each active)
    prune_allowance: float = PRUNE_ALLOWANCE

    heading_box: ClassVar[float] = HEADING_BOX
    max_time: ClassVar[float] = MAX_TIME
    max_row_margin: ClassVar[float] = MAX_ROW_MARGIN
    max_iterations: ClassVar[int] = MAX_ITERATIONS
    max_solve_iter: ClassVar[int] = MAX_SOLVE_ITER
    max_qp_cap: ClassVar[int] = MAX_QP_CHANGES
    working_set_max: ClassVar[int] = WORKING_SET_MAX

    @property
    def qp_backend(self) -> str:
        """The runtime file of the NMPC's QP back-end (c_runtime/mrs_<this>)."""
        return "qp_structured.inc" if self.structured else "qp_dense.inc"

    @property
    def qp_cap(self) -> int:
        """Active-set changes of one RTI feedback (over its QPs): the budget's."""
        return self.budget.qp_changes

    @property
    def nu_of(self) -> tuple[int, ...]:
        """Each robot's number of speeds (a mixed team's differ)."""
        return tuple(len(s) for s in self.robot_speeds)

    @property
    def u_offsets(self) -> tuple[int, ...]:
        """Where each robot's speeds start in a team control vector."""
        return tuple(sum(self.nu_of[:i]) for i in range(self.M))

    @property
    def mnu(self) -> int:
        """The team's speeds at one stage: the QP's inputs per stage."""
        return sum(self.nu_of)

    @property
    def uniform(self) -> bool:
        """Every robot has the same speeds: the C indexes them by arithmetic, not by table."""
        return len(set(self.robot_speeds)) == 1

    @property
    def a_rows(self) -> tuple[tuple[int, ...], ...]:
        """Columns of the nonzeros of each row of A (for A X)."""
        return tuple(tuple(c for r, c in self.a_nonzeros if r == i) for i in range(self.nx))

    @property
    def a_cols(self) -> tuple[tuple[int, ...], ...]:
        """Rows of the nonzeros of each column of A (for A' X)."""
        return tuple(tuple(r for r, c in self.a_nonzeros if c == j) for j in range(self.nx))

    @property
    def b_cols(self) -> tuple[tuple[int, ...], ...]:
        """Rows of the nonzeros of each column of B (for B' X)."""
        return tuple(tuple(r for r, c in self.b_nonzeros if c == j) for j in range(self.nu))

    @property
    def nc_stage(self) -> int:
        """Collision rows at one stage (one per robot pair and robot-observer)."""
        return len(self.rows)

    @property
    def nc(self) -> int:
        """Collision rows of the whole horizon (stages 1..N)."""
        return self.N * self.nc_stage

    @property
    def nv(self) -> int:
        """Control variables of the condensed QP."""
        return self.N * self.mnu

    @property
    def ns(self) -> int:
        """Slack variables (one per collision row in soft mode)."""
        return self.nc if self.soft else 0

    @property
    def nq(self) -> int:
        """QP variables: the inputs over the horizon and the rows' slacks."""
        return self.nv + self.ns

    @property
    def block_sizes(self) -> tuple[int, ...]:
        """The QP Hessian's blocks: one per robot, then one 1x1 block per slack."""
        return tuple(self.N * n for n in self.nu_of) + (1,) * self.ns

    @property
    def riccati_offsets(self) -> tuple[int, ...]:
        """Where each robot's Riccati factors of R + B'PB start (its own speeds squared, N
        stages: the structured QP's lq)."""
        return tuple(self.N * sum(n * n for n in self.nu_of[:i]) for i in range(self.M))

    @property
    def riccati_size(self) -> int:
        """Doubles of the structured QP's per-robot input blocks over the horizon."""
        return self.N * sum(n * n for n in self.nu_of)

    @property
    def row_a(self) -> tuple[int, ...]:
        """Each row's first robot."""
        return tuple(r.a for r in self.rows)

    @property
    def row_b(self) -> tuple[int, ...]:
        """Each row's second robot (-1: the observing robot)."""
        return tuple(r.b for r in self.rows)

    @property
    def row_distances(self) -> tuple[float, ...]:
        """The distance each stage row keeps: 2 rc for pairs, rc + rp from the observer."""
        return tuple(2 * self.robot_radius if r.kind == "pair"
                     else self.robot_radius + self.observer_radius for r in self.rows)

    @property
    def row_kind(self) -> tuple[int, ...]:
        """0: pair row, 1: observer row."""
        return tuple(0 if r.kind == "pair" else 1 for r in self.rows)


def _nonzeros(jac: ca.SX) -> set[tuple[int, int]]:
    rows, cols = jac.sparsity().get_triplet()
    return {(int(r), int(c)) for r, c in zip(rows, cols, strict=True)}


def _team_rows(spec: Spec, m: int) -> tuple[NmpcRow, ...]:
    if spec.controller.collision is None:
        return ()
    rows = [NmpcRow("pair", a, b) for a, b in collision_pairs(m)]
    rows += [NmpcRow("observer", a, -1) for a in range(m)]
    return tuple(rows)


def working_capacity(nv: int, bounded: int, n_rows: int) -> int:
    """The structured QP's working set at most: its constraints are linearly independent, so no
    more than the variables (nv), nor than the bounds that exist (bounded: variables with a
    finite limit, one bound each at a time) and the rows, nor than WORKING_SET_MAX."""
    return max(1, min(nv, bounded + n_rows, WORKING_SET_MAX))


def bounded_variables(spec: Spec, models: list[RobotModel]) -> int:
    """The QP's speed variables with a finite limit (at least one of the two)."""
    return spec.controller.horizon * sum(
        1 for robot, model in zip(spec.observed, models, strict=True) for name in model.speeds
        if any(abs(v) < QP_INF for v in robot.limits.get(name, (-QP_INF, QP_INF))))


def qp_size(spec: Spec, models: list[RobotModel]) -> QpSize:
    """What one active-set change of the spec's team QP works on."""
    ctrl, col = spec.controller, spec.controller.collision
    rows = len(_team_rows(spec, len(models)))
    soft = bool(col is not None and col.mode == "soft")
    nu = max(m.nu for m in models)
    nv = ctrl.horizon * sum(m.nu for m in models)
    nq = nv + (ctrl.horizon * rows if soft else 0)
    bounded = bounded_variables(spec, models)
    structured = spec.solver.qp == "structured" or (spec.solver.qp == "auto" and not soft)
    return QpSize(structured=structured, nq=nq, n_rows=rows * ctrl.horizon,
                  n_stages=ctrl.horizon, nx=team_layout(models).nx, nu=nu,
                  block=ctrl.horizon * nu,
                  working=working_capacity(nv, bounded, rows * ctrl.horizon),
                  robots=len(models))


def sample_budget(spec: Spec, models: list[RobotModel]) -> Budget:
    """The spec's per-sample budget and the NMPC feedback's QP cap from it."""
    return qp_budget(spec.solver.budget, float(spec.dt), spec.solver.flop_rate,
                     qp_size(spec, models), spec.solver.active_set_changes)


def turn_prices(spec: Spec, models: list[RobotModel]) -> tuple[tuple[float, ...], ...]:
    """Per robot (A, B, D, U) of the turn's price c(v) = D v^2 / (U - v) + (A + B v) / pi^2
    (v: the reference's forward speed at stage N): A = R_w w_max / dt, B = R_v U / (w_max dt),
    D = Q_p U / (3 dt w_max^3), from the robot's own weights. Zeros for holonomic robots and
    formulation "paper"."""
    ctrl = spec.controller
    prices = []
    for robot, model in zip(spec.observed, models, strict=True):
        w_max = max(abs(v) for v in robot.limits["wz"])
        u_max = robot.limits["vx"][1]
        if ctrl.formulation != "reach" or robot.holonomic or w_max <= 0 or u_max <= 0:
            prices.append((0.0, 0.0, 0.0, 0.0))
            continue
        q, r = robot_weights(spec, robot)
        q_pos = sum(q[i] for i in model.position) / len(model.position)
        r_v, r_w = r[model.speeds.index("vx")], r[model.speeds.index("wz")]
        dt = spec.dt
        prices.append((r_w * w_max / dt, r_v * u_max / (w_max * dt),
                       q_pos * u_max / (3.0 * dt * w_max**3), u_max))
    return tuple(prices)


def turn_price(factors: tuple[float, ...], v: Any) -> Any:
    """c(v) of one robot; works on numbers and CasADi expressions alike."""
    import casadi as ca

    a, b, d, u = factors
    return d * v**2 / ca.fmax(u - v, MIN_CATCH_UP * u) + (a + b * v) / ca.pi**2


def position_box(spec: Spec, models: list[RobotModel]) -> float:
    """BOX_SCALE * the team's extent + BOX_MARGIN (m): the extent is the farthest position of
    the references at the samples of the spec's duration and of the initial states."""
    times = ca.DM(np.arange(spec.steps + 1) * spec.dt).T
    extent = float(np.abs(initial_team_state(spec)[:, list(team_layout(models).position)]).max())
    for model in models:
        xr = np.array(model.reference.map(times.shape[1])(times)[0])
        extent = max(extent, float(np.abs(xr[list(model.position)]).max()))
    return float(np.ceil(BOX_SCALE * extent + BOX_MARGIN))   # a round number for the header


def nmpc_problem(spec: Spec, models: list[RobotModel]) -> NmpcProblem:
    """The team NMPC's IR: what nmpc.c.j2 renders and the runtime checks against."""
    prefix = f"{spec.name}_nmpc"
    layout = team_layout(models)
    m0 = models[0]
    ctrl, col = spec.controller, spec.controller.collision
    nx = layout.nx
    r: list[float]
    q, r, u_min, u_max = [], [], [], []
    for i, (robot, model) in enumerate(zip(spec.observed, models, strict=True)):
        q_own, r_own = robot_weights(spec, robot)
        q += [float(w) for w in layout.lift(i, q_own)]
        r += r_own
        for name in model.speeds:
            lo, hi = robot.limits.get(name, (-QP_INF, QP_INF))
            u_min.append(float(lo))
            u_max.append(float(hi))

    functions = []
    a_nz, b_nz = set(), set()
    for i, model in enumerate(models):
        step = lifted_discrete(model, layout, i)
        x, u, xi = step.sx_in(0), step.sx_in(1), step.sx_in(2)
        xn = step(x, u, xi)
        a_nz |= _nonzeros(ca.jacobian(xn, x))
        b_nz |= _nonzeros(ca.jacobian(xn, u))
        dyn = ca.Function(f"dyn{i}", [x, u, xi],
                          [xn, ca.jacobian(xn, x), ca.jacobian(xn, u)])
        functions.append(CFunction(f"robot_dynamics_{i}", dyn, ("x", "u", "xi"),
                                   ("xn", "A", "B")))
        xr, ur = model.reference(TIME)
        xr_team = [ca.SX(0)] * nx
        for a, j in enumerate(layout.slots[i]):
            xr_team[j] = xr[a]
        # The time is echoed so the C function uses its argument even for constant references.
        ref = ca.Function(f"ref{i}", [TIME], [ca.vertcat(*xr_team), ur, TIME])
        functions.append(CFunction(f"robot_reference_{i}", ref, ("t",),
                                   ("xr", "ur", "t_echo")))
        hw = ca.Function(f"hw{i}", [TIME], [model.heading_weight(TIME), TIME])
        functions.append(CFunction(f"robot_heading_weight_{i}", hw, ("t",), ("share", "t_echo")))
    obs = ca.Function("xi", [TIME], [m0.observer_speed_function(TIME), TIME])
    functions.append(CFunction("observer_speed_function", obs, ("t",), ("xi", "t_echo")))

    rr = col.robot_radius if col else 1.0
    rp = col.observer_radius if col else 0.0
    if col is not None:
        xa, xb = ca.SX.sym("xa", nx), ca.SX.sym("xb", nx)
        pos = list(layout.position)
        hp = pair_constraint(xa[pos], xb[pos], rr)
        pair = ca.Function("pair", [xa, xb],
                           [hp, ca.jacobian(hp, xa), ca.jacobian(hp, xb)])
        functions.append(CFunction("pair_function", pair, ("xa", "xb"), ("h", "Ja", "Jb")))
        ho = observer_constraint(xa[pos], rr, rp)
        obsc = ca.Function("obstacle", [xa], [ho, ca.jacobian(ho, xa)])
        functions.append(CFunction("observer_function", obsc, ("xa",), ("h", "Ja")))

    rows = _team_rows(spec, len(models))
    soft = bool(col is not None and col.mode == "soft")
    size = qp_size(spec, models)
    return NmpcProblem(
        prefix=prefix,
        robots=tuple(m.name for m in models),
        states=layout.states,
        speeds=tuple(n for n in ALL_SPEEDS if any(n in m.speeds for m in models)),
        robot_speeds=tuple(m.speeds for m in models),
        observer_speeds=m0.observer_speeds,
        M=len(models), nx=nx, nu=max(m.nu for m in models), nxi=m0.nxi,
        N=ctrl.horizon, dt=float(spec.dt),
        Q=tuple(q), R=tuple(r),
        P=tuple(ctrl.terminal_scale * w for w in q),
        heading=layout.heading,
        u_min=tuple(u_min), u_max=tuple(u_max),
        rows=rows,
        robot_radius=float(rr), observer_radius=float(rp),
        soft=soft,
        soft_weight=float(col.soft_weight) if col else 0.0,
        soft_quadratic=SOFT_QUADRATIC,
        iterations=spec.solver.iterations,
        kkt_tolerance=float(spec.solver.kkt_tolerance),
        budget=sample_budget(spec, models),
        converged_qp_max_iter=max(100, 4 * size.nq),
        integrator=spec.solver.integrator,
        formulation=ctrl.formulation,
        turn_price=turn_prices(spec, models),
        forward_speed=m0.speeds.index("vx"),
        observer_turn=m0.observer_speeds.index("wz"),
        min_catch_up=MIN_CATCH_UP,
        constraint_states=layout.position,
        position_box=position_box(spec, models),
        a_nonzeros=tuple(sorted(a_nz)), b_nonzeros=tuple(sorted(b_nz)),
        functions=tuple(functions),
        structured=size.structured,
        working_capacity=size.working,
        bounded_variables=bounded_variables(spec, models),
    )
