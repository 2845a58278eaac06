"""The robots as CasADi functions: kinematics (eq. 1-3), measurements (eq. 4), references,
collisions.

Everything is relative to the observing robot's frame. A robot's model only knows its own kind and
holonomy; the team is a list of such models sharing the observer's speeds xi.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from .expressions import parse_time_expression
from .spec import (
    ALL_SPEEDS,
    ALL_STATES,
    Observed,
    Spec,
    measurement_names,
    speed_names,
    state_names,
)


def _full(names: tuple[str, ...], values: ca.SX) -> dict[str, ca.SX]:
    """Named speeds -> all four (vx, vy, vz, wz), the ones a robot lacks being zero."""
    full = {n: ca.SX(0) for n in ALL_SPEEDS}
    for i, n in enumerate(names):
        full[n] = values[i]
    return full


def wrap(angle: ca.SX) -> ca.SX:
    """Angle to (-pi, pi], smooth where it matters (its derivative is 1 away from +-pi)."""
    return ca.atan2(ca.sin(angle), ca.cos(angle))


def wrap_angle(angle):
    """The same on numbers and numpy arrays."""
    return np.arctan2(np.sin(angle), np.cos(angle))


@dataclass(frozen=True)
class RobotModel:
    """One observed robot relative to the observing robot."""

    name: str
    kind: str
    states: tuple[str, ...]
    speeds: tuple[str, ...]
    observer_speeds: tuple[str, ...]
    measurements: tuple[str, ...]
    dt: float
    integrator: str
    reference_exprs: tuple[ca.SX, ...]  # x(t), y(t)[, z(t)] as expressions of T
    observer_exprs: tuple[ca.SX, ...]  # observer speeds as expressions of T

    @property
    def nx(self) -> int:
        return len(self.states)

    @property
    def nu(self) -> int:
        return len(self.speeds)

    @property
    def nxi(self) -> int:
        return len(self.observer_speeds)

    @property
    def ny(self) -> int:
        return len(self.measurements)

    @property
    def heading(self) -> int:
        return self.states.index("phi")

    @property
    def position(self) -> tuple[int, ...]:
        return tuple(i for i, s in enumerate(self.states) if s != "phi")

    @property
    def angle_measurements(self) -> tuple[int, ...]:
        return tuple(i for i, m in enumerate(self.measurements) if m != "r")

    def symbols(self) -> tuple[ca.SX, ca.SX, ca.SX]:
        return ca.SX.sym("x", self.nx), ca.SX.sym("u", self.nu), ca.SX.sym("xi", self.nxi)

    def rate(self, x: ca.SX, u: ca.SX, xi: ca.SX) -> ca.SX:
        """Continuous relative kinematics, eq. 1-3."""
        s = dict(zip(self.states, ca.vertsplit(x), strict=True))
        v, w = _full(self.speeds, u), _full(self.observer_speeds, xi)
        c, sn = ca.cos(s["phi"]), ca.sin(s["phi"])
        rates = {
            "x": v["vx"] * c - v["vy"] * sn - w["vx"] + s["y"] * w["wz"],
            "y": v["vy"] * c + v["vx"] * sn - w["vy"] - s["x"] * w["wz"],
            "z": v["vz"] - w["vz"],
            "phi": v["wz"] - w["wz"],
        }
        return ca.vertcat(*(rates[n] for n in self.states))

    def discrete(self, x: ca.SX, u: ca.SX, xi: ca.SX) -> ca.SX:
        """One sampling step, speeds held: explicit Euler (the paper's) or RK4."""
        h = self.dt
        if self.integrator == "euler":
            return x + h * self.rate(x, u, xi)
        k1 = self.rate(x, u, xi)
        k2 = self.rate(x + h / 2 * k1, u, xi)
        k3 = self.rate(x + h / 2 * k2, u, xi)
        k4 = self.rate(x + h * k3, u, xi)
        return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    def measure(self, x: ca.SX) -> ca.SX:
        """Range, bearing (and elevation), eq. 4."""
        s = dict(zip(self.states, ca.vertsplit(x), strict=True))
        z = s.get("z", ca.SX(0))
        planar = ca.sqrt(s["x"] ** 2 + s["y"] ** 2)
        out = [ca.sqrt(s["x"] ** 2 + s["y"] ** 2 + z**2), ca.atan2(s["y"], s["x"])]
        if self.kind == "aerial":
            out.append(ca.atan2(z, planar))
        return ca.vertcat(*out)

    def initial_guess(self, y: ca.SX) -> ca.SX:
        """Eq. 14: the pose from one measurement, heading zero (it is not measured)."""
        r, theta = y[0], y[1]
        alpha = y[2] if self.kind == "aerial" else ca.SX(0)
        pos = {"x": r * ca.cos(alpha) * ca.cos(theta), "y": r * ca.cos(alpha) * ca.sin(theta),
               "z": r * ca.sin(alpha), "phi": ca.SX(0)}
        return ca.vertcat(*(pos[n] for n in self.states))

    def measurement_residual(self, y: ca.SX, x: ca.SX) -> ca.SX:
        """y - h(x) with the angles wrapped."""
        e = y - self.measure(x)
        return ca.vertcat(*(wrap(e[i]) if i in self.angle_measurements else e[i]
                            for i in range(self.ny)))

    @cached_property
    def reference(self) -> ca.Function:
        """t -> (reference state, reference speeds), from the path and the frame's motion."""
        t = TIME
        xr, yr = self.reference_exprs[0], self.reference_exprs[1]
        zr = self.reference_exprs[2] if self.kind == "aerial" else ca.SX(0)
        w = _full(self.observer_speeds, ca.vertcat(*self.observer_exprs))
        cx = ca.jacobian(xr, t) + w["vx"] - yr * w["wz"]
        cy = ca.jacobian(yr, t) + w["vy"] + xr * w["wz"]
        phir = ca.atan2(cy, cx)
        speeds = {"vx": ca.sqrt(cx**2 + cy**2), "vy": ca.SX(0),
                  "vz": ca.jacobian(zr, t) + w["vz"], "wz": ca.jacobian(phir, t) + w["wz"]}
        state = {"x": xr, "y": yr, "z": zr, "phi": phir}
        return ca.Function(f"{self.name}_reference", [t],
                           [ca.vertcat(*(state[n] for n in self.states)),
                            ca.vertcat(*(speeds[n] for n in self.speeds))])

    @cached_property
    def observer_speed_function(self) -> ca.Function:
        return ca.Function("observer_speeds", [TIME], [ca.vertcat(*self.observer_exprs)])


TIME = ca.SX.sym("t")


def robot_model(spec: Spec, robot: Observed) -> RobotModel:
    obs = spec.observer
    xi_names = speed_names(obs.kind, obs.holonomic)
    axes = ("x", "y", "z") if robot.kind == "aerial" else ("x", "y")
    return RobotModel(
        name=robot.name,
        kind=robot.kind,
        states=state_names(robot.kind),
        speeds=speed_names(robot.kind, robot.holonomic),
        observer_speeds=xi_names,
        measurements=measurement_names(robot.kind),
        dt=spec.dt,
        integrator=spec.solver.integrator,
        reference_exprs=tuple(parse_time_expression(robot.reference[a], TIME) for a in axes),
        observer_exprs=tuple(parse_time_expression(obs.speeds.get(n, 0.0), TIME)
                             for n in xi_names),
    )


def team_models(spec: Spec) -> list[RobotModel]:
    return [robot_model(spec, r) for r in spec.observed]




@dataclass(frozen=True)
class TeamLayout:
    """How team arrays hold robots of different kinds: states in the team's state space (the
    robots' states united, x y [z] phi: a ground robot's z is 0, the plane it drives in), speeds
    and measurements each robot's own first, padded with zeros to the widest. A team of one kind
    has no padding."""

    states: tuple[str, ...]
    slots: tuple[tuple[int, ...], ...]   # per robot: where its own states sit in the team's
    nu: tuple[int, ...]
    ny: tuple[int, ...]

    @property
    def nx(self) -> int:
        return len(self.states)

    @property
    def nu_max(self) -> int:
        return max(self.nu)

    @property
    def ny_max(self) -> int:
        return max(self.ny)

    @property
    def heading(self) -> int:
        return self.states.index("phi")

    @property
    def position(self) -> tuple[int, ...]:
        return tuple(i for i, s in enumerate(self.states) if s != "phi")

    def own(self, i: int, x_team: np.ndarray) -> np.ndarray:
        """Robot i's own states from its team-space row (the last axis)."""
        return np.asarray(x_team)[..., list(self.slots[i])]

    def lift(self, i: int, x_own: np.ndarray) -> np.ndarray:
        """Robot i's own states (last axis) into the team space, absent states 0."""
        x_own = np.asarray(x_own, dtype=float)
        out = np.zeros(x_own.shape[:-1] + (self.nx,))
        out[..., list(self.slots[i])] = x_own
        return out



def pad_rows(rows, width: int) -> np.ndarray:
    """Per-robot vectors of their own lengths -> (M, width), zeros after each."""
    out = np.zeros((len(rows), width))
    for i, row in enumerate(rows):
        row = np.asarray(row, dtype=float).ravel()
        out[i, :row.size] = row
    return out


def team_layout(models: list[RobotModel]) -> TeamLayout:
    return _layout([m.states for m in models], [m.nu for m in models], [m.ny for m in models])


def spec_layout(spec: Spec) -> TeamLayout:
    """The same from the spec alone (no CasADi model built)."""
    robots = spec.observed
    return _layout([state_names(r.kind) for r in robots],
                   [len(speed_names(r.kind, r.holonomic)) for r in robots],
                   [len(measurement_names(r.kind)) for r in robots])


def _layout(own_states: list[tuple[str, ...]], nu: list[int], ny: list[int]) -> TeamLayout:
    present = {s for states in own_states for s in states}
    states = tuple(s for s in ALL_STATES if s in present)
    return TeamLayout(states=states,
                      slots=tuple(tuple(states.index(s) for s in own) for own in own_states),
                      nu=tuple(nu), ny=tuple(ny))


def lifted_discrete(model: RobotModel, layout: TeamLayout, i: int) -> ca.Function:
    """Robot i's sampling step on its team-space state (its own speeds): the states it lacks
    are carried unchanged (a ground robot's z stays 0)."""
    x = ca.SX.sym("x", layout.nx)
    u, xi = ca.SX.sym("u", model.nu), ca.SX.sym("xi", model.nxi)
    own = ca.vertcat(*(x[j] for j in layout.slots[i]))
    step = model.discrete(own, u, xi)
    parts = [x[j] for j in range(layout.nx)]
    for a, j in enumerate(layout.slots[i]):
        parts[j] = step[a]
    return ca.Function(f"step{i}", [x, u, xi], [ca.vertcat(*parts)])


def initial_team_state(spec: Spec) -> np.ndarray:
    """The spec's initial relative states in the team's state space, (M, nx)."""
    layout = spec_layout(spec)
    return np.array([layout.lift(i, [r.initial[s] for s in state_names(r.kind)])
                     for i, r in enumerate(spec.observed)])


def collision_pairs(m: int) -> list[tuple[int, int]]:
    return [(a, b) for a in range(m) for b in range(a + 1, m)]


def pair_constraint(p_a: ca.SX, p_b: ca.SX, radius: float) -> ca.SX:
    """Eq. 11: <= 0 when robots a and b (discs of radius rc) do not overlap."""
    d = p_a - p_b
    return 1 - ca.dot(d, d) / (4 * radius**2)


def observer_constraint(p: ca.SX, robot_radius: float, observer_radius: float) -> ca.SX:
    """Eq. 12: <= 0 when the robot keeps rc + rp from the observing robot at the origin."""
    return 1 - ca.dot(p, p) / (robot_radius + observer_radius) ** 2
