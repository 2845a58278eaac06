"""The robots as CasADi functions: kinematics (eq. 1-3), measurements (eq. 4), references,
collisions.

Everything is relative to the observing robot's frame. A robot's model only knows its own kind and
holonomy; the team is a list of such models sharing the observer's speeds xi.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, overload

import casadi as ca
import numpy as np
import numpy.typing as npt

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


@overload
def wrap_angle(angle: float) -> float: ...
@overload
def wrap_angle(angle: np.ndarray) -> np.ndarray: ...
def wrap_angle(angle: float | np.ndarray) -> float | np.ndarray:
    """The same on numbers and numpy arrays."""
    return np.arctan2(np.sin(angle), np.cos(angle))


class StateIndices:
    """Where a robot's (or a team's) states are by name: RobotModel and TeamLayout alike."""

    states: tuple[str, ...]

    @property
    def nx(self) -> int:
        """States."""
        return len(self.states)

    @property
    def heading(self) -> int:
        """The heading's index among the states."""
        return self.states.index("phi")

    @property
    def position(self) -> tuple[int, ...]:
        """The position states' indices."""
        return tuple(i for i, s in enumerate(self.states) if s != "phi")


@dataclass(frozen=True)
class RobotModel(StateIndices):
    """One observed robot relative to the observing robot."""

    name: str
    kind: str
    holonomic: bool
    states: tuple[str, ...]
    speeds: tuple[str, ...]
    observer_speeds: tuple[str, ...]
    measurements: tuple[str, ...]
    dt: float
    integrator: str
    reference_exprs: tuple[ca.SX, ...]  # x(t), y(t)[, z(t)] as expressions of T
    observer_exprs: tuple[ca.SX, ...]  # observer speeds as expressions of T
    heading_expr: ca.SX | None = None  # phi(t) of a holonomic robot; None: its path's tangent
    stall_speed: float = 0.0           # m/s: a holonomic robot's tangent heading fades out
                                       # below it (0: never)
    turn_limit: float = 0.0            # rad/s: the tangent's rate saturates there (0: never)

    @property
    def nu(self) -> int:
        """Speeds."""
        return len(self.speeds)

    @property
    def nxi(self) -> int:
        """The observer's speeds."""
        return len(self.observer_speeds)

    @property
    def ny(self) -> int:
        """Measurements."""
        return len(self.measurements)


    @property
    def angle_measurements(self) -> tuple[int, ...]:
        """The measurements that are angles (wrapped where compared)."""
        return tuple(i for i, m in enumerate(self.measurements) if m != "r")

    def symbols(self) -> tuple[ca.SX, ca.SX, ca.SX]:
        """Fresh CasADi symbols x, u, xi of this robot's sizes."""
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

    def _path_velocity(self) -> tuple[ca.SX, ca.SX, ca.SX, dict[str, ca.SX]]:
        """The reference path (xr, yr, zr) and the observer's speeds w."""
        xr, yr = self.reference_exprs[0], self.reference_exprs[1]
        zr = self.reference_exprs[2] if self.kind == "aerial" else ca.SX(0)
        return xr, yr, zr, _full(self.observer_speeds, ca.vertcat(*self.observer_exprs))

    def world_velocity(self) -> tuple[ca.SX, ca.SX]:
        """(cx, cy): the reference's planar velocity in the world, in the observer's axes
        (cx = dxr/dt + vbx - yr wbz, cy = dyr/dt + vby + xr wbz): its tangent is the heading."""
        t = TIME
        xr, yr, _, w = self._path_velocity()
        return (ca.jacobian(xr, t) + w["vx"] - yr * w["wz"],
                ca.jacobian(yr, t) + w["vy"] + xr * w["wz"])

    def _tangent_fade(self, speed2: ca.SX) -> ca.SX:
        """A holonomic robot's share of its tangent heading's weight: |c|^4 / (|c|^4 + v0^4),
        1 where the path moves, 0 where it stalls (v0 the stall speed): it need not face its
        motion, and the tangent's direction is undefined at a stall. 1 for other robots."""
        v4 = self.stall_speed ** 4
        if not self.holonomic or self.heading_expr is not None or v4 == 0:
            return ca.SX(1)
        return speed2**2 / (speed2**2 + v4)

    def _saturated(self, rate: ca.SX) -> ca.SX:
        """The tangent's rate, smoothly saturated at the robot's turn limit w:
        rate / (1 + (rate / w)^4)^(1/4) (within 1.5 % of it up to w / 2): where the path
        stalls the tangent turns faster than any robot can, and a reference asking for it
        makes a robot spin."""
        w = self.turn_limit
        return rate / (1 + (rate / w) ** 4) ** 0.25 if w > 0 else rate

    @cached_property
    def reference(self) -> ca.Function:
        """t -> (reference state, reference speeds), from the path and the frame's motion.

        The heading is the path's tangent atan2(cy, cx) (or a holonomic robot's own phi(t));
        the speeds: |c| forward (a holonomic robot with its own heading: c in its axes), vz
        the path's climb, wz the heading's rate. Where the path stalls the tangent's rate is
        bounded by the robot's turn limit (and a holonomic robot's fades out with its weight,
        heading_weight), so no robot spins."""
        t = TIME
        xr, yr, zr, w = self._path_velocity()
        cx, cy = self.world_velocity()
        speeds = {"vz": ca.jacobian(zr, t) + w["vz"]}
        if self.heading_expr is not None:
            phir = self.heading_expr
            cos, sin = ca.cos(phir), ca.sin(phir)
            speeds.update(vx=cx * cos + cy * sin, vy=cy * cos - cx * sin,
                          wz=ca.jacobian(phir, t) + w["wz"])
        else:
            phir = ca.atan2(cy, cx)
            speed2 = cx**2 + cy**2
            turn = (cx * ca.jacobian(cy, t) - cy * ca.jacobian(cx, t)) / speed2
            speeds.update(vx=ca.sqrt(speed2), vy=ca.SX(0),
                          wz=self._tangent_fade(speed2) * self._saturated(turn) + w["wz"])
        state = {"x": xr, "y": yr, "z": zr, "phi": phir}
        return ca.Function(f"{self.name}_reference", [t],
                           [ca.vertcat(*(state[n] for n in self.states)),
                            ca.vertcat(*(speeds[n] for n in self.speeds))])

    @cached_property
    def heading_weight(self) -> ca.Function:
        """t -> the share of the heading's weight the reference keeps: a holonomic robot does
        not follow its path's tangent through a stall (the tangent's fade); a nonholonomic one
        must face its motion (1), and so must a heading of the robot's own."""
        cx, cy = self.world_velocity()
        return ca.Function(f"{self.name}_heading_weight", [TIME],
                           [self._tangent_fade(cx**2 + cy**2)])

    @cached_property
    def observer_speed_function(self) -> ca.Function:
        """The observer's speeds as a function of t (the spec's expressions)."""
        return ca.Function("observer_speeds", [TIME], [ca.vertcat(*self.observer_exprs)])


TIME = ca.SX.sym("t")


@dataclass(frozen=True)
class Stall:
    """A span where a robot's reference hardly moves in the world: its tangent heading is not
    defined there (it swings as fast as the speed is small)."""

    robot: str
    start_s: float
    end_s: float
    min_speed: float   # m/s
    at_s: float        # when the speed is least

    def line(self, stall_speed: float) -> str:
        """The warning `check` prints for this stall."""
        return (f"{self.robot}: its reference's speed in the world falls to {self.min_speed:.3g} "
                f"m/s at t = {self.at_s:.1f} s (below {stall_speed:g} m/s from "
                f"{self.start_s:.1f} to {self.end_s:.1f} s): its path's heading is undefined "
                "there")


def rk4_time_steps(rate: Callable[[Any, Any], Any], x: Any, t: Any, h: Any, substeps: int) -> Any:
    """x(t + h) of dx/dt = rate(x, t) by `substeps` RK4 steps; numbers or CasADi expressions
    alike (the field's robots and a recording's observer pose share it), hence the Any types."""
    step = h / substeps
    for _ in range(substeps):
        k1 = rate(x, t)
        k2 = rate(x + step / 2 * k1, t + step / 2)
        k3 = rate(x + step / 2 * k2, t + step / 2)
        k4 = rate(x + step * k3, t + step)
        x = x + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = t + step
    return x


def reference_stalls(model: RobotModel, until: float, stall_speed: float,
                     step: float) -> list[Stall]:
    """The spans of [0, until] where the robot's reference's world speed |c| is below the
    stall speed (sampled every `step` s)."""
    cx, cy = model.world_velocity()
    t = np.arange(0.0, until + step / 2, step)
    speed = np.array(ca.Function("speed", [TIME], [ca.sqrt(cx**2 + cy**2)])
                     .map(t.size)(ca.DM(t).T)).ravel()
    slow = np.concatenate(([False], speed < stall_speed, [False]))
    edges = np.flatnonzero(np.diff(slow.astype(int)))
    stalls = []
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        k = a + int(np.argmin(speed[a:b]))
        stalls.append(Stall(model.name, float(t[a]), float(t[b - 1]), float(speed[k]),
                            float(t[k])))
    return stalls


def robot_model(spec: Spec, robot: Observed) -> RobotModel:
    """The model of one observed robot of the spec, relative to the observer."""
    obs = spec.observer
    xi_names = speed_names(obs.kind, obs.holonomic)
    reach = spec.controller.formulation == "reach"   # "paper": the paper's reference exactly
    axes = ("x", "y", "z") if robot.kind == "aerial" else ("x", "y")
    return RobotModel(
        name=robot.name,
        kind=robot.kind,
        holonomic=robot.holonomic,
        states=state_names(robot.kind),
        speeds=speed_names(robot.kind, robot.holonomic),
        observer_speeds=xi_names,
        measurements=measurement_names(robot.kind),
        dt=spec.dt,
        integrator=spec.solver.integrator,
        reference_exprs=tuple(parse_time_expression(robot.reference[a], TIME) for a in axes),
        observer_exprs=tuple(parse_time_expression(obs.speeds.get(n, 0.0), TIME)
                             for n in xi_names),
        heading_expr=(parse_time_expression(robot.reference["phi"], TIME)
                      if "phi" in robot.reference else None),
        stall_speed=spec.controller.stall_speed if reach else 0.0,
        turn_limit=max(abs(w) for w in robot.limits["wz"]) if reach else 0.0,
    )


def team_models(spec: Spec) -> list[RobotModel]:
    """The models of the spec's observed robots, in the spec's order."""
    return [robot_model(spec, r) for r in spec.observed]




@dataclass(frozen=True)
class TeamLayout(StateIndices):
    """How team arrays hold robots of different kinds: states in the team's state space (the
    robots' states united, x y [z] phi: a ground robot's z is 0, the plane it drives in), speeds
    and measurements each robot's own first, padded with zeros to the widest. A team of one kind
    has no padding."""

    states: tuple[str, ...]
    slots: tuple[tuple[int, ...], ...]   # per robot: where its own states sit in the team's
    nu: tuple[int, ...]
    ny: tuple[int, ...]

    @property
    def nu_max(self) -> int:
        """The most speeds a robot has: the width of the team's speed rows."""
        return max(self.nu)

    @property
    def ny_max(self) -> int:
        """The most measurements a robot has: the width of the team's measurement rows."""
        return max(self.ny)


    def own(self, i: int, x_team: np.ndarray) -> np.ndarray:
        """Robot i's own states from its team-space row (the last axis)."""
        return np.asarray(x_team)[..., list(self.slots[i])]

    def lift(self, i: int, x_own: npt.ArrayLike) -> np.ndarray:
        """Robot i's own states (last axis) into the team space, absent states 0."""
        x_own = np.asarray(x_own, dtype=float)
        out = np.zeros(x_own.shape[:-1] + (self.nx,))
        out[..., list(self.slots[i])] = x_own
        return out



def pad_rows(rows: Sequence[npt.ArrayLike], width: int) -> np.ndarray:
    """Per-robot vectors of their own lengths -> (M, width), zeros after each."""
    out = np.zeros((len(rows), width))
    for i, row in enumerate(rows):
        row = np.asarray(row, dtype=float).ravel()
        out[i, :row.size] = row
    return out


def team_layout(models: list[RobotModel]) -> TeamLayout:
    """The team's state space and row widths of these models."""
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
    """Every pair (a, b), a < b, of m robots: the collision rows' order."""
    return [(a, b) for a in range(m) for b in range(a + 1, m)]


def pair_constraint(p_a: ca.SX, p_b: ca.SX, radius: float) -> ca.SX:
    """Eq. 11: <= 0 when robots a and b (discs of radius rc) do not overlap."""
    d = p_a - p_b
    return 1 - ca.dot(d, d) / (4 * radius**2)


def observer_constraint(p: ca.SX, robot_radius: float, observer_radius: float) -> ca.SX:
    """Eq. 12: <= 0 when the robot keeps rc + rp from the observing robot at the origin."""
    return 1 - ca.dot(p, p) / (robot_radius + observer_radius) ** 2
