"""The CasADi models against the paper's equations written out in numpy."""

import casadi as ca
import numpy as np
import pytest
from conftest import EXAMPLES

from mrsgen.loop.plant import plant_step_function
from mrsgen.model import (
    initial_team_state,
    lifted_discrete,
    observer_constraint,
    pair_constraint,
    spec_layout,
    team_layout,
    team_models,
)
from mrsgen.spec import load_spec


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
