"""The spec: YAML -> a typed, validated Spec.

pydantic checks types, unknown keys, NaN/inf and ranges and gives the field path; `_check_semantics`
adds what only the whole spec can tell (speeds a robot has, vector lengths, parsable expressions).
Every failure becomes one SpecError line: `FILE: field.path: what was expected, what was found`.
"""

from __future__ import annotations

import keyword
import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Literal

import casadi as ca
import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from .expressions import ExpressionError, parse_time_expression

C_KEYWORDS = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while", "main",
}
IDENTIFIER = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,31}$")

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Expression = float | str


class SpecError(Exception):
    """A spec that cannot be used; str() is the one line the CLI prints."""

    def __init__(self, source: str, path: str, message: str):
        self.source, self.path, self.message = source, path, message
        super().__init__(f"{source}: {path}: {message}" if path else f"{source}: {message}")


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


def _identifier(value: str) -> str:
    if not IDENTIFIER.match(value) or value in C_KEYWORDS or keyword.iskeyword(value):
        raise ValueError("expected a C identifier (a letter, then letters, digits or _, at most "
                         f"32 characters, not a C keyword), found {value!r}")
    return value


Identifier = Annotated[str, Field(min_length=1)]


class Observer(Strict):
    """The observing robot: the frame every relative state is expressed in."""

    kind: Literal["ground", "aerial"]
    holonomic: bool = False
    speeds: dict[str, Expression] = Field(default_factory=dict)


class Observed(Strict):
    name: Identifier
    kind: Literal["ground", "aerial"]
    holonomic: bool = False
    initial: dict[str, float]
    reference: dict[str, Expression]
    limits: dict[str, tuple[float, float]] = Field(default_factory=dict)
    # the robot's own NMPC weights (a list in its states' / speeds' order, or a mapping by
    # name); none: the controller's
    Q: list[NonNegative] | dict[str, NonNegative] | None = None
    R: list[Positive] | dict[str, Positive] | None = None


class NoiseCase(Strict):
    range_sigma: Positive
    bearing_sigma: Positive
    elevation_sigma: Positive | None = None


class Sensors(Strict):
    range_sigma: Positive
    bearing_sigma: Positive
    elevation_sigma: Positive | None = None
    odometry_sigma: dict[str, Positive]
    observer_odometry_sigma: dict[str, Positive] = Field(default_factory=dict)
    # the sensor's physical range: a measured range outside [min_range, max_range] is refused
    # (below the floor a range is no measurement of a robot, and its Jacobian breaks down)
    min_range: Positive = 0.01
    max_range: Positive = 50.0

    @model_validator(mode="after")
    def _range_floor_below_range(self) -> Sensors:
        if self.min_range >= self.max_range:
            raise ValueError(f"expected min_range below max_range ({self.max_range} m), found "
                             f"min_range: {self.min_range}")
        return self


class InitialUncertainty(Strict):
    """What the estimators assume of the first pose they are not told (eq. 14 gives the guess)."""

    position_sigma: Positive = 0.1
    heading_sigma: Positive = math.pi / math.sqrt(3.0)


class Estimator(Strict):
    kind: Literal["mhe", "ekf"] = "mhe"
    horizon: Annotated[int, Field(ge=1, le=200)] = 20
    weights: Literal["inverse_variance", "inverse_sigma", "explicit"] = "inverse_variance"
    measurement_weights: list[Positive] | None = None
    odometry_weights: list[Positive] | None = None
    initial: InitialUncertainty = InitialUncertainty()
    heading_hypotheses: Annotated[int, Field(ge=1, le=16)] = 4
    hypotheses_samples: Annotated[int, Field(ge=1)] | None = None  # default: horizon + 1
    state_bounds: dict[str, tuple[float, float]] = Field(default_factory=dict)
    # Gauss-Newton iterations of the MHE a sample: a count (every hypothesis, every sample; 1: the
    # real-time iteration), "budget" (one real-time iteration, then on a window not settled more
    # until converged or the robot's share of solver.budget is spent) or "converged" (iterated
    # to convergence every sample whatever it costs: the reference `compare` reports)
    iterations: int | Literal["budget", "converged"] = 1
    # the next arrival prior is centred on the window's smoothed state where that lies outside
    # this probability's chi-square region of the filter's prediction (null: never)
    arrival_smoothing_probability: Annotated[float, Field(gt=0.5, lt=1.0)] | None = 0.999
    # a window whose real-time step moved its newest state by no more than this many sigmas of
    # its prediction is settled (budget: no further iterations that sample)
    settled_sigmas: Positive = 3.0
    # Gauss-Newton iterations a sample each robot's MHE spends on reducing its heading
    # hypotheses (their convergence and restarts): the start-up's bounded work
    startup_iterations: Annotated[int, Field(ge=1, le=10000)] = 6
    # robots of a station that reduce their hypotheses in the same sample (the others wait)
    startup_robots: Annotated[int, Field(ge=1)] = 2
    # innovation gate: a measurement whose chi-square statistic on its predicted covariance
    # exceeds the quantile of this probability is treated as missing (and counted); null: no gate
    gate_probability: Annotated[float, Field(gt=0.5, lt=1.0)] | None = 0.99999999
    # the MHE's loss on measurement residuals that pass the gate: huber (quadratic within
    # huber_threshold sigmas, linear outside) or quadratic
    robust_loss: Literal["huber", "quadratic"] = "quadratic"
    huber_threshold: Positive = 3.0

    @field_validator("iterations", mode="before")
    @classmethod
    def _iterations(cls, value: object) -> object:
        if value in ("budget", "converged") or (type(value) is int and 1 <= value <= 50):
            return value
        raise ValueError(f"expected a count 1-50, 'budget' or 'converged', found {value!r}")

    @model_validator(mode="after")
    def _explicit_needs_weights(self) -> Estimator:
        given = self.measurement_weights is not None and self.odometry_weights is not None
        if (self.weights == "explicit") != given:
            raise ValueError("expected measurement_weights and odometry_weights exactly when "
                             f"weights is 'explicit', found weights: {self.weights}")
        return self


class Collision(Strict):
    robot_radius: Positive
    observer_radius: NonNegative
    mode: Literal["hard", "soft"] = "hard"
    soft_weight: Positive = 1000.0
    margin_sigmas: NonNegative = 4.0  # extra distance kept per std. dev. of an estimated one
    max_margin: NonNegative = 0.3     # m: a robot that needs more is held still (degraded)


class Controller(Strict):
    horizon: Annotated[int, Field(ge=1, le=200)]
    # the team-wide weights: a list in the robots' state / speed order (a team of one kind), or
    # a mapping by name (x, y, z, phi; vx, vy, vz, wz: each robot takes the names it has)
    Q: list[NonNegative] | dict[str, NonNegative]
    R: list[Positive] | dict[str, Positive]
    terminal_scale: NonNegative = 1.0
    collision: Collision | None = None
    # "reach": the paper's NLP plus a terminal cost that prices the turn the horizon cannot see
    # (a robot facing away from its path turns instead of driving backwards); "paper": eq. 7-12
    formulation: Literal["reach", "paper"] = "reach"
    # m/s: where a reference's speed in the world falls below this, its heading (the tangent's)
    # is not defined: its weight and turn rate fade out (formulation reach; `check` warns)
    stall_speed: Positive = 0.05


class Solver(Strict):
    integrator: Literal["euler", "rk4"] = "euler"
    iterations: Annotated[int, Field(ge=1, le=100)] = 1
    kkt_tolerance: Positive = 1e-4
    replan_heading_jump: NonNegative = 0.5  # rad; 0: never restart the NMPC plan
    # the share of the sample time dt the station's work of a sample may take (the rest is the
    # robot's: sensing, network, drivers, margin): its deadline is the budget (problems/budget.py)
    budget: Annotated[float, Field(gt=0.0, le=0.2)] = 0.1
    # flop/s the robot's computer sustains on the solvers' kernels: turns the budget into counts
    # (default: the x86-64 machines measured here; `mrsgen bench` measures the machine it runs on)
    flop_rate: Annotated[float, Field(ge=1e6, le=1e13)] = 5e9
    # the cap of the QP's active-set changes in one feedback; default: from the budget
    active_set_changes: Annotated[int, Field(ge=1, le=1_000_000)] | None = None
    # the NMPC's QP: "structured" (per-robot blocks, pruned collision rows, never dense: memory
    # and work about linear in the team; hard collision rows only), "dense" (null-space, O(n^2)
    # memory, the one soft rows need), "auto": structured with hard rows, else dense
    qp: Literal["auto", "dense", "structured"] = "auto"


class Spec(Strict):
    name: Identifier
    dt: Positive
    duration: Positive
    observer: Observer
    observed: list[Observed] = Field(min_length=1, max_length=32)
    sensors: Sensors
    noise_cases: list[NoiseCase] = Field(default_factory=list)
    estimator: Estimator = Estimator()
    controller: Controller
    solver: Solver = Solver()

    @property
    def steps(self) -> int:
        """Samples in the run (duration / dt)."""
        return int(round(self.duration / self.dt))


#: every state and speed a robot can have, in the order every list of them follows
ALL_STATES = ("x", "y", "z", "phi")
ALL_SPEEDS = ("vx", "vy", "vz", "wz")


def state_names(kind: str) -> tuple[str, ...]:
    """A robot kind's states, in the order every state vector follows."""
    return ALL_STATES if kind == "aerial" else ("x", "y", "phi")


def speed_names(kind: str, holonomic: bool) -> tuple[str, ...]:
    """The speeds a robot commands: nonholonomic ones have no lateral speed vy (eq. 1-3)."""
    names = ALL_SPEEDS if kind == "aerial" else ("vx", "vy", "wz")
    return names if holonomic else tuple(n for n in names if n != "vy")


def measurement_names(kind: str) -> tuple[str, ...]:
    """A robot kind's measurements: range, bearing (and elevation)."""
    return ("r", "theta", "alpha") if kind == "aerial" else ("r", "theta")


def is_mixed(spec: Spec) -> bool:
    """Robots of more than one kind or holonomy: each has its own speeds."""
    return len({(r.kind, r.holonomic) for r in spec.observed}) > 1


def robot_weights(spec: Spec, robot: Observed) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The robot's NMPC weights (Q over its states, R over its speeds): its own, else the
    controller's. The spec's checks make sure they fit."""
    ctrl = spec.controller
    return (_weights(robot.Q if robot.Q is not None else ctrl.Q, state_names(robot.kind)),
            _weights(robot.R if robot.R is not None else ctrl.R,
                     speed_names(robot.kind, robot.holonomic)))


def _weights(given: list[float] | dict[str, float], names: tuple[str, ...]) -> tuple[float, ...]:
    if isinstance(given, dict):
        return tuple(float(given[n]) for n in names)
    return tuple(float(w) for w in given)


def load_spec(path: str | Path) -> Spec:
    """Read and validate a spec file; raises SpecError with one line naming file and field."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise SpecError(source, "", f"expected a readable UTF-8 YAML file, found {err}") from None
    return parse_spec(text, source)


def parse_spec(text: str, source: str = "<spec>") -> Spec:
    """A Spec from YAML text; any error is one SpecError naming `source` and the field."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(err, "problem", None) or "invalid YAML"
        raise SpecError(source, "", f"expected valid YAML, found {problem}{where}") from None
    if not isinstance(data, dict):
        raise SpecError(source, "", "expected a YAML mapping of spec fields, found "
                        f"{type(data).__name__}")
    try:
        spec = Spec.model_validate(data)
    except ValidationError as err:
        raise _first_error(source, err) from None
    _check_semantics(spec, source)
    return spec


def _first_error(source: str, err: ValidationError) -> SpecError:
    first = err.errors()[0]
    path = ""
    for part in first["loc"]:
        path += f"[{part}]" if isinstance(part, int) else (f".{part}" if path else str(part))
    message = first["msg"]
    for prefix in ("Value error, ", "Assertion failed, "):
        message = message.removeprefix(prefix)
    if first["type"] == "missing":
        return SpecError(source, path, "expected this field, found nothing")
    if first["type"] == "extra_forbidden":
        return SpecError(source, path, "expected no such field (unknown key)")
    if message.startswith("expected"):
        return SpecError(source, path, message)
    found = first.get("input")
    shown = repr(found) if not isinstance(found, (dict, list)) else type(found).__name__
    if len(shown) > 60:
        shown = shown[:57] + "..."
    message = message.removeprefix("Input should be ").split(", got")[0]
    return SpecError(source, path, f"expected {message[0].lower() + message[1:]}, found {shown}")


def _check_semantics(spec: Spec, source: str) -> None:
    _Semantics(spec, source).run()


class _Semantics:
    """What only the whole spec can tell: the speeds each robot has, vector lengths,
    expressions that parse. Each section has its check; the first failure raises."""

    def __init__(self, spec: Spec, source: str):
        self.spec, self.source = spec, source
        self.kinds = {r.kind for r in spec.observed}
        self.observer_speeds = speed_names(spec.observer.kind, spec.observer.holonomic)

    def run(self) -> None:
        self.name("name", self.spec.name)
        self.observer()
        self.observed()
        self.sensors()
        self.controller()
        self.estimator()
        col = self.spec.controller.collision
        if self.spec.solver.qp == "structured" and col is not None and col.mode == "soft":
            self.fail("solver.qp", "expected dense or auto with soft collision rows (the "
                      "structured QP takes hard rows), found structured")
        if self.spec.steps < 1:
            self.fail("duration", f"expected at least one step of dt = {self.spec.dt}, found "
                      f"{self.spec.duration}")

    # -- helpers
    def fail(self, path: str, message: str) -> None:
        raise SpecError(self.source, path, message)

    def name(self, path: str, value: str) -> None:
        try:
            _identifier(value)
        except ValueError as err:
            self.fail(path, str(err))

    def keys(self, path: str, given: Mapping[str, object], allowed: tuple[str, ...],
             required: bool) -> None:
        for key in given:
            if key not in allowed:
                self.fail(f"{path}.{key}", f"expected one of {', '.join(allowed)}, found {key!r}")
        missing = [k for k in allowed if k not in given]
        if required and missing:
            self.fail(f"{path}.{missing[0]}", "expected this field, found nothing")

    def expression(self, path: str, value: Expression) -> None:
        try:
            parse_time_expression(value, ca.SX.sym("t"))
        except ExpressionError as err:
            self.fail(path, str(err))

    def intervals(self, path: str, bounds: Mapping[str, tuple[float, float]],
                  around_zero: bool) -> None:
        for key, (low, high) in bounds.items():
            if low >= high:
                self.fail(f"{path}.{key}", f"expected lower < upper, found [{low}, {high}]")
            if around_zero and (low > 0 or high < 0):
                self.fail(f"{path}.{key}", "expected limits around 0 (standing still must be "
                          f"allowed), found [{low}, {high}]")

    # -- sections
    def observer(self) -> None:
        speeds = self.spec.observer.speeds
        self.keys("observer.speeds", speeds, self.observer_speeds, required=False)
        for key, value in speeds.items():
            self.expression(f"observer.speeds.{key}", value)

    def observed(self) -> None:
        names = set()
        for i, robot in enumerate(self.spec.observed):
            where = f"observed[{i}]"
            self.name(f"{where}.name", robot.name)
            if robot.name in names:
                self.fail(f"{where}.name", f"expected a unique robot name, found {robot.name!r} "
                          "twice")
            names.add(robot.name)
            if robot.kind == "ground" and self.spec.observer.kind == "aerial":
                self.fail(f"{where}.kind", "expected 'aerial' (a ground robot seen from an aerial "
                          "observer is not modelled), found 'ground'")
            self.keys(f"{where}.initial", robot.initial, state_names(robot.kind), required=True)
            axes = ("x", "y", "z") if robot.kind == "aerial" else ("x", "y")
            path = f"{where}.reference"
            if "phi" in robot.reference and not robot.holonomic:
                self.fail(f"{path}.phi", "expected no heading reference for a nonholonomic "
                          "robot (it faces along its path), found one")
            self.keys(path, {k: v for k, v in robot.reference.items() if k != "phi"}, axes,
                      required=True)
            for key, value in robot.reference.items():
                self.expression(f"{where}.reference.{key}", value)
            speeds = speed_names(robot.kind, robot.holonomic)
            self.keys(f"{where}.limits", robot.limits, speeds, required=True)
            self.intervals(f"{where}.limits", robot.limits, around_zero=True)

    def sensors(self) -> None:
        sensors = self.spec.sensors
        speeds = tuple(dict.fromkeys(n for r in self.spec.observed
                                     for n in speed_names(r.kind, r.holonomic)))
        self.keys("sensors.odometry_sigma", sensors.odometry_sigma, speeds, required=True)
        self.keys("sensors.observer_odometry_sigma", sensors.observer_odometry_sigma,
                  self.observer_speeds, required=True)
        cases = [("sensors", sensors)] + [(f"noise_cases[{i}]", c)
                                          for i, c in enumerate(self.spec.noise_cases)]
        for where, case in cases:
            if "aerial" in self.kinds and case.elevation_sigma is None:
                self.fail(f"{where}.elevation_sigma", "expected a positive number for aerial "
                          "robots, found nothing")
            if "aerial" not in self.kinds and case.elevation_sigma is not None:
                self.fail(f"{where}.elevation_sigma", "expected no elevation for ground robots "
                          "(their measurement is range and bearing)")

    def controller(self) -> None:
        ctrl = self.spec.controller
        for i, robot in enumerate(self.spec.observed):
            states = state_names(robot.kind)
            speeds = speed_names(robot.kind, robot.holonomic)
            self.robot_weights(i, robot, "Q", states)
            self.robot_weights(i, robot, "R", speeds)
            q, _ = robot_weights(self.spec, robot)
            if sum(q) <= 0:
                where = f"observed[{i}].Q" if robot.Q is not None else "controller.Q"
                self.fail(where, f"expected at least one positive weight for {robot.name}, "
                          "found all zero")
        col = ctrl.collision
        if is_mixed(self.spec) and (self.spec.solver.qp == "dense" or
                                    (col is not None and col.mode == "soft")):
            where = "solver.qp" if self.spec.solver.qp == "dense" else "controller.collision.mode"
            found = "dense" if where == "solver.qp" else "soft"
            self.fail(where, "expected the structured QP with hard rows for a team of robots "
                      "with different speeds (the dense QP's kernels take one speed layout), "
                      f"found {found}")

    def robot_weights(self, i: int, robot: Observed, key: str, names: tuple[str, ...]) -> None:
        """The robot's Q or R (its own, else the controller's) fits its states or speeds."""
        own = getattr(robot, key)
        where = f"observed[{i}].{key}" if own is not None else f"controller.{key}"
        given = own if own is not None else getattr(self.spec.controller, key)
        if isinstance(given, dict):
            allowed = names if own is not None else ALL_STATES if key == "Q" else ALL_SPEEDS
            for name in given:
                if name not in allowed:
                    self.fail(f"{where}.{name}", f"expected one of {', '.join(allowed)}, "
                              f"found {name!r}")
            for name in names:
                if name not in given:
                    self.fail(f"{where}.{name}", f"expected a weight for {robot.name}'s "
                              f"{name}, found nothing")
            return
        if len(given) != len(names):
            other = "" if own is not None else \
                f" (or a mapping by name, or observed[{i}].{key})"
            self.fail(where, f"expected {len(names)} weights ({', '.join(names)}) for "
                      f"{robot.name}{other}, found {len(given)}")

    def estimator(self) -> None:
        est = self.spec.estimator
        states = tuple(dict.fromkeys(n for r in self.spec.observed for n in state_names(r.kind)))
        self.keys("estimator.state_bounds", est.state_bounds, states, required=False)
        self.intervals("estimator.state_bounds", est.state_bounds, around_zero=False)
        if est.weights != "explicit":
            return
        # _explicit_needs_weights has refused explicit weights without both lists
        assert est.measurement_weights is not None and est.odometry_weights is not None
        for i, robot in enumerate(self.spec.observed):
            measurements = measurement_names(robot.kind)
            if len(est.measurement_weights) != len(measurements):
                self.fail("estimator.measurement_weights", f"expected {len(measurements)} "
                          f"weights ({', '.join(measurements)}) for observed[{i}] "
                          f"({robot.name}), found {len(est.measurement_weights)}")
            n = len(speed_names(robot.kind, robot.holonomic)) + len(self.observer_speeds)
            if len(est.odometry_weights) != n:
                self.fail("estimator.odometry_weights", f"expected {n} weights ({robot.name}'s "
                          f"speeds, then the observer's), found {len(est.odometry_weights)}")
