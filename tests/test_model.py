"""The CasADi models against the paper's equations written out in numpy."""

import copy

import casadi as ca
import numpy as np
import pytest
from conftest import EXAMPLES, SMALL_GROUND

from mrsgen.loop.plant import plant_step_function
from mrsgen.model import (
    TIME,
    initial_team_state,
    lifted_discrete,
    observer_constraint,
    pair_constraint,
    reference_stalls,
    spec_layout,
    team_layout,
    team_models,
)
from mrsgen.spec import Spec, load_spec


def paper_step(x, u, xi, dt):
    """PAPER_PROBLEMS.md, eq. 1-3, Euler; u = [vx, vy, vz, wz], xi = [vbx, vby, vbz, wbz]."""
    px, py, pz, phi = x
    vx, vy, vz, wz = u
    vbx, vby, vbz, wbz = xi
    return np.array([
        px + dt * (vx * np.cos(phi) - vy * np.sin(phi) - vbx + py * wbz),
        py + dt * (vy * np.cos(phi) + vx * np.sin(phi) - vby - px * wbz),
        pz + dt * (vz - vbz),
        phi + dt * (wz - wbz),
    ])


def test_aerial_holonomic_model_is_eq_1_to_3():
    spec = load_spec(EXAMPLES / "mhe_vs_ekf.yaml")  # aerial holonomic robots, ground observer
    m = team_models(spec)[0]
    assert m.speeds == ("vx", "vy", "vz", "wz") and m.observer_speeds == ("vx", "vy", "wz")
    x, u, xi = m.symbols()
    f = ca.Function("f", [x, u, xi], [m.discrete(x, u, xi)])
    rng = np.random.default_rng(1)
    for _ in range(5):
        xv, uv, xiv = rng.normal(size=4), rng.normal(size=4), rng.normal(size=3)
        full_xi = np.array([xiv[0], xiv[1], 0.0, xiv[2]])
        np.testing.assert_allclose(np.array(f(xv, uv, xiv)).ravel(),
                                   paper_step(xv, uv, full_xi, spec.dt), atol=1e-14)


def test_ground_nonholonomic_model_and_measurement():
    spec = load_spec(EXAMPLES / "paper_experiment.yaml")
    m = team_models(spec)[0]
    assert (m.states, m.speeds, m.measurements) == (("x", "y", "phi"), ("vx", "wz"),
                                                    ("r", "theta"))
    x, u, xi = m.symbols()
    f = ca.Function("f", [x, u, xi], [m.discrete(x, u, xi), m.measure(x)])
    xv, uv, xiv = np.array([1.0, -2.0, 0.4]), np.array([0.3, 0.2]), np.array([0.1, -0.05])
    step, y = (np.array(v).ravel() for v in f(xv, uv, xiv))
    full = paper_step([1.0, -2.0, 0.0, 0.4], [0.3, 0, 0, 0.2], [0.1, 0, 0, -0.05], spec.dt)
    np.testing.assert_allclose(step, full[[0, 1, 3]], atol=1e-14)
    np.testing.assert_allclose(y, [np.hypot(1.0, -2.0), np.arctan2(-2.0, 1.0)], atol=1e-14)


@pytest.mark.parametrize("example", ["paper_sim.yaml", "paper_sim_case2.yaml",
                                     "paper_experiment.yaml"])
def test_reference_speeds_reproduce_the_reference_path(example):
    """One sample of the true kinematics with the derived reference speeds, from the reference
    state, lands on the reference (up to the zero-order hold, O(dt^2)): checks phi_r, v_r and
    w_r against the frame's motion."""
    spec = load_spec(EXAMPLES / example)
    for m in team_models(spec):
        plant = plant_step_function(m, "exact")
        worst = 0.0
        for t in np.arange(0.0, 40.0, 0.7):
            x, u = (np.array(v).ravel() for v in m.reference(t))
            xi = np.array(m.observer_speed_function(t)).ravel()
            x = np.array(plant(x, u, xi)).ravel()
            ref = np.array(m.reference(t + spec.dt)[0]).ravel()
            worst = max(worst, np.linalg.norm(x[list(m.position)] - ref[list(m.position)]))
        assert worst < 3e-3, (m.name, worst)


def test_initial_guess_inverts_the_measurement():
    m = team_models(load_spec(EXAMPLES / "paper_sim.yaml"))[0]
    x = ca.SX.sym("x", 4)
    f = ca.Function("g", [x], [m.initial_guess(m.measure(x))])
    xv = np.array([1.2, -0.7, 0.4, 2.0])
    np.testing.assert_allclose(np.array(f(xv)).ravel(), [1.2, -0.7, 0.4, 0.0], atol=1e-14)


def test_collision_constraints_are_safe_exactly_outside_the_radii():
    a, b = ca.DM([0, 0, 0.5]), ca.DM([0.45, 0, 0.5])
    assert abs(float(pair_constraint(a, b, 0.225))) < 1e-14
    assert float(pair_constraint(a, ca.DM([0.3, 0, 0.5]), 0.225)) > 0
    assert float(observer_constraint(ca.DM([0.6, 0, 0]), 0.225, 0.3)) < 0


def test_a_mixed_team_lives_in_the_united_state_space():
    spec = load_spec(EXAMPLES / "mixed_team.yaml")
    models = team_models(spec)
    lay = team_layout(models)
    assert lay.states == ("x", "y", "z", "phi") and lay.heading == 3
    assert lay.slots == ((0, 1, 3), (0, 1, 3), (0, 1, 2, 3), (0, 1, 2, 3))
    assert (lay.nu, lay.ny) == ((2, 3, 3, 4), (2, 2, 3, 3))
    assert spec_layout(spec) == lay
    x0 = initial_team_state(spec)
    assert x0.shape == (4, 4) and x0[0].tolist() == [4.4, -0.4, 0.0, -1.57]
    assert np.allclose(lay.own(0, x0[0]), [4.4, -0.4, -1.57])


@pytest.mark.parametrize("i", range(4))
def test_lifted_step_is_the_robots_own_step_and_keeps_what_it_lacks(i):
    spec = load_spec(EXAMPLES / "mixed_team.yaml")
    models = team_models(spec)
    lay, m = team_layout(models), models[i]
    rng = np.random.default_rng(i)
    x = rng.normal(size=lay.nx)
    u, xi = rng.normal(size=m.nu), rng.normal(size=m.nxi)
    xs, us, xis = m.symbols()
    own = np.array(ca.Function("f", [xs, us, xis], [m.discrete(xs, us, xis)])(
        lay.own(i, x), u, xi)).ravel()
    lifted = np.array(lifted_discrete(m, lay, i)(x, u, xi)).ravel()
    assert np.allclose(lay.own(i, lifted), own, rtol=0, atol=1e-15)
    lacking = [j for j in range(lay.nx) if j not in lay.slots[i]]
    assert np.array_equal(lifted[lacking], x[lacking])


# ---- references that stall in the world, and a heading of a robot's own

def _turning_observer_models():
    spec = load_spec(EXAMPLES / "turning_observer.yaml")
    return spec, {m.name: m for m in team_models(spec)}


def test_stalls_are_found_where_the_world_speed_falls():
    spec, models = _turning_observer_models()
    until = spec.duration + spec.controller.horizon * spec.dt
    stalls = reference_stalls(models["N"], until, 0.05, spec.dt / 4)
    assert [round(s.at_s) for s in stalls] == [15, 46]
    assert all(0.025 < s.min_speed < 0.035 and s.start_s < s.at_s < s.end_s for s in stalls)
    assert reference_stalls(models["G3"], until, 0.05, spec.dt / 4) == []


def test_the_tangent_turns_no_faster_than_the_robot_can_at_a_stall():
    """four_turning's D: at t = 37 s its path's world speed falls to 0.012 m/s and the tangent
    turns far faster than the 0.7 rad/s limit; the reference's turn rate (minus the observer's)
    stays within it, and within 1.5 % of the tangent's rate where that is below half the limit.
    The paper's formulation keeps the tangent's rate."""
    spec = load_spec(EXAMPLES / "four_turning.yaml")
    d = team_models(spec)[3]
    cx, cy = d.world_velocity()
    tangent = ca.Function("rate", [TIME], [ca.jacobian(ca.atan2(cy, cx), TIME)])
    worst, ordinary = 0.0, 0.0
    for t in np.arange(34.0, 40.0, 0.01):
        rate = float(tangent(t))
        wz = float(d.reference(t)[1][2]) - float(d.observer_speed_function(t)[2])
        worst = max(worst, abs(rate))
        assert abs(wz) <= 0.7 + 1e-12
        if abs(rate) < 0.35:
            ordinary = max(ordinary, abs(wz - rate) / max(abs(rate), 1e-9))
    assert worst > 2.0 and ordinary < 0.015
    paper = team_models(Spec.model_validate(
        {**spec.model_dump(), "controller": {**spec.controller.model_dump(),
                                             "formulation": "paper"}}))[3]
    t = 37.0
    assert float(paper.reference(t)[1][2]) - float(paper.observer_speed_function(t)[2]) == \
        pytest.approx(float(tangent(t)))


def test_a_holonomic_robot_takes_a_heading_of_its_own():
    """reference.phi: that heading, its rate (plus the observer's) as wz, and the path's world
    velocity in the robot's own axes as vx, vy."""
    data = copy.deepcopy(SMALL_GROUND)
    robot = data["observed"][0]
    robot.update(holonomic=True, limits={"vx": [-0.5, 0.5], "vy": [-0.5, 0.5], "wz": [-1, 1]})
    robot["reference"]["phi"] = "0.3*sin(0.5*t)"
    data["sensors"]["odometry_sigma"]["vy"] = 0.01
    m = team_models(Spec.model_validate(data))[0]
    c = ca.Function("c", [TIME], [ca.vertcat(*m.world_velocity())])
    for t in (0.0, 1.3, 4.0):
        x, u = (np.array(v).ravel() for v in m.reference(t))
        phi = 0.3 * np.sin(0.5 * t)
        assert x[2] == pytest.approx(phi)
        rot = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
        np.testing.assert_allclose(rot @ u[:2], np.array(c(t)).ravel(), atol=1e-12)
        assert u[2] == pytest.approx(0.15 * np.cos(0.5 * t) + 0.05)
