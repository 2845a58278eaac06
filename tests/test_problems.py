"""The solver IRs (mrsgen/problems/) built directly from a mixed team of our own (trio: A ground
nonholonomic, B ground holonomic, C aerial nonholonomic): the package's solvers and their
order, the estimators' noise, weights, boxes and gate, the NMPC's team layout, rows, weights and
limits, the station's and the example's numbers, and CasADi functions that are the model's with
exact derivatives."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
import yaml
from conftest import small_mixed

from mrsgen.model import initial_team_state, team_models
from mrsgen.problems import package_problems
from mrsgen.problems.base import HOLD_LIMIT_SHARE, ODOMETRY_SPEED_FACTOR, chi2_quantile
from mrsgen.problems.estimator import hypothesis_headings
from mrsgen.problems.example import SKIP_S, example_problem
from mrsgen.problems.mhe import BOUND_MARGIN_RANGE, BOUND_MARGIN_SIGMAS, NO_BOUND
from mrsgen.spec import parse_spec

X = np.array([1.3, -0.7, 0.4, 0.9])   # a pose: x, y, z (aerial), phi
U = np.array([0.3, -0.2, 0.1])         # a robot's speeds
XI = np.array([0.1, 0.05])             # the observer's vx, wz


@pytest.fixture(scope="module")
def trio():
    spec = parse_spec(yaml.safe_dump(small_mixed()), "trio")
    return spec, team_models(spec), {p.prefix: p for p in package_problems(spec)}


def numeric(f: ca.Function):
    """f on numbers: every result a numpy array."""
    return lambda *args: [r.full() for r in f.call(list(args))]


def function(problem, c_name: str):
    """The IR's CasADi function of that C name, on numbers."""
    return numeric(next(f.function for f in problem.functions if f.c_name == c_name))


def jacobian_fd(f, args: list, k: int, eps: float = 1e-6) -> np.ndarray:
    """Central differences of f's first result in its k-th argument."""
    def at(v):
        return np.ravel(f(*args[:k], v, *args[k + 1:])[0])
    x = np.asarray(args[k], dtype=float)
    return np.array([(at(x + eps * e) - at(x - eps * e)) / (2 * eps) for e in np.eye(x.size)]).T


def test_every_solver_of_the_package_in_its_order(trio):
    spec, _, problems = trio
    robots = [r.name for r in spec.observed]
    assert list(problems) == ([f"trio_{r}_ekf" for r in robots] + [f"trio_{r}_mhe" for r in robots]
                              + [f"trio_{r}_estimator" for r in robots]
                              + ["trio_nmpc", "trio_station"])
    assert [problems[f"trio_{r}_mhe"].nx for r in robots] == [3, 3, 4]
    assert [problems[f"trio_{r}_ekf"].nu for r in robots] == [2, 3, 3]


def test_a_robots_estimator_noise_boxes_and_gate(trio):
    spec, _, problems = trio
    a, c = problems["trio_A_ekf"], problems["trio_C_ekf"]
    assert a.angle_rows == (1,) and c.angle_rows == (1, 2) and c.angle_mask == (0, 1, 1)
    assert a.odometry_sigma == (0.01, 0.05, 0.01, 0.05)     # vx, wz; the observer's vx, wz
    assert a.measurement_sigma == (0.02, 0.02) and len(c.measurement_sigma) == 3
    # odometry beyond ten times the limit magnitude, the observer's beyond a range or half a
    # turn per sample, is refused
    assert a.speed_box == pytest.approx((ODOMETRY_SPEED_FACTOR * 0.6, ODOMETRY_SPEED_FACTOR * 0.7,
                                         spec.sensors.max_range / spec.dt, math.pi / spec.dt))
    assert a.state_box == (2 * spec.sensors.max_range, 2 * spec.sensors.max_range, 1e6)
    assert a.hold_sigma == pytest.approx((HOLD_LIMIT_SHARE * 0.6, HOLD_LIMIT_SHARE * 0.7, 0, 0))
    # the gate: the chi-square quantile (2 dof: -2 ln(1 - p); the series cdf keeps about 8
    # digits of a tail of 1e-8)
    p = spec.estimator.gate_probability
    assert a.gate_threshold == pytest.approx(-2 * math.log(1 - p), rel=1e-8)
    assert c.gate_threshold == pytest.approx(chi2_quantile(p, 3)) and c.gate_threshold > \
        a.gate_threshold
    assert chi2_quantile(0.95, 3) == pytest.approx(7.814728, abs=1e-6)


def test_the_mhe_weights_the_inverse_variance_and_widens_the_speed_limits(trio):
    _, _, problems = trio
    m = problems["trio_A_mhe"]
    assert m.weight_power == 2 and m.ne == 8
    assert m.odometry_weight == pytest.approx([1 / s**2 for s in m.odometry_sigma])
    assert m.measurement_weight == pytest.approx([1 / s**2 for s in m.measurement_sigma])
    margin = BOUND_MARGIN_RANGE * 0.85 + BOUND_MARGIN_SIGMAS * 0.01   # vx in [-0.25, 0.6]
    assert m.w_lower[0] == pytest.approx(-0.25 - margin) and m.w_upper[0] == pytest.approx(
        0.6 + margin)
    assert m.w_lower[2:] == (-NO_BOUND, -NO_BOUND) and m.bounded == (1, 1, 0, 0)
    assert not m.state_bounds and m.bounded_states == ()


def test_the_estimators_functions_are_the_model_with_exact_jacobians(trio):
    _, models, problems = trio
    for model in models:
        ekf, mhe = problems[f"trio_{model.name}_ekf"], problems[f"trio_{model.name}_mhe"]
        x, u = X[[0, 1, 3]] if model.nx == 3 else X, U[:model.nu]
        xs, us, xis = model.symbols()
        discrete = numeric(ca.Function("f", [xs, us, xis], [model.discrete(xs, us, xis)]))
        xn, F, G = function(ekf, "ekf_step")(x, u, XI)
        assert np.allclose(xn, discrete(x, u, XI)[0], atol=1e-15)
        assert np.allclose(F, jacobian_fd(discrete, [x, u, XI], 0), atol=1e-8)
        assert np.allclose(G, np.hstack([jacobian_fd(discrete, [x, u, XI], 1),
                                         jacobian_fd(discrete, [x, u, XI], 2)]), atol=1e-8)
        xn_m, F_m, G_m = function(mhe, "mhe_dynamics")(x, np.concatenate([u, XI]))
        assert np.allclose(xn_m, xn) and np.allclose(F_m, F) and np.allclose(G_m, G)
        measure = function(ekf, "ekf_measure")
        h, H = measure(x)
        assert h[0, 0] == pytest.approx(np.linalg.norm(x[:-1]))
        assert np.allclose(H, jacobian_fd(measure, [x], 0), atol=1e-8)
        guess = np.ravel(function(ekf, "ekf_initial_guess")(h))   # eq. 14: position, heading 0
        assert np.allclose(guess[:-1], x[:-1]) and guess[-1] == 0


def test_the_estimators_hypotheses(trio):
    spec, _, problems = trio
    e = problems["trio_B_estimator"]
    assert e.hypothesis_headings == pytest.approx((0, math.pi / 2, math.pi, -math.pi / 2))
    assert hypothesis_headings(3) == pytest.approx((0, 2 * math.pi / 3, -2 * math.pi / 3))
    assert e.keep_until == spec.estimator.horizon + 1        # no hypotheses_samples given
    assert (e.mhe_prefix, e.ekf_prefix) == ("trio_B_mhe", "trio_B_ekf")
    assert e.robot_speed == pytest.approx(math.hypot(0.5, 0.4))   # vx and vy together


def test_the_nmpc_lays_out_the_team(trio):
    spec, _, problems = trio
    n = problems["trio_nmpc"]
    ctrl = spec.controller
    assert n.states == ("x", "y", "z", "phi") and n.speeds == ("vx", "vy", "vz", "wz")
    assert n.nu_of == (2, 3, 3) and n.u_offsets == (0, 2, 5) and n.mnu == 8
    assert not n.uniform and n.nv == ctrl.horizon * 8 and n.nq == n.nv    # hard rows: no slack
    assert n.block_sizes == tuple(ctrl.horizon * k for k in (2, 3, 3))
    # every pair once, then each robot and the observer; distances 2 rc and rc + rp
    assert (n.row_a, n.row_b, n.row_kind) == ((0, 0, 1, 0, 1, 2), (1, 2, 2, -1, -1, -1),
                                              (0, 0, 0, 1, 1, 1))
    assert n.row_distances == pytest.approx((0.6,) * 3 + (0.5,) * 3)
    assert n.nc == ctrl.horizon * 6
    # weights lifted into the team's states: nothing on a ground robot's z; P = scale * Q
    assert n.Q == (10, 10, 0, 0.1, 10, 10, 0, 0.1, 10, 10, 10, 0.1)
    assert n.P == pytest.approx([ctrl.terminal_scale * q for q in n.Q])
    assert n.R == (25, 25, 20, 30, 25, 25, 25, 25)            # B's own R
    assert n.u_min == (-0.25, -0.7, -0.5, -0.4, -0.7, -0.25, -0.3, -0.7)
    assert n.u_max == (0.6, 0.7, 0.5, 0.4, 0.7, 0.6, 0.3, 0.7)
    # the turn's price for the nonholonomic robots only (reach formulation)
    assert n.turn_price[1] == (0, 0, 0, 0) and all(v > 0 for v in n.turn_price[0])
    assert n.turn_price[0][3] == 0.6                             # U: the forward speed limit


def test_the_nmpc_functions_and_their_structural_nonzeros(trio):
    _, models, problems = trio
    n = problems["trio_nmpc"]
    x = X.copy()
    for i, model in enumerate(models):
        u = U[:model.nu]
        dyn = function(n, f"robot_dynamics_{i}")
        xn, A, B = dyn(x, u, XI)
        assert np.allclose(A, jacobian_fd(dyn, [x, u, XI], 0), atol=1e-8)
        assert np.allclose(B, jacobian_fd(dyn, [x, u, XI], 1), atol=1e-8)
        assert {(r, c) for r, c in zip(*np.nonzero(A), strict=True)} <= set(n.a_nonzeros)
        assert {(r, c) for r, c in zip(*np.nonzero(B), strict=True)} <= set(n.b_nonzeros)
        if model.nx == 3:        # a ground robot's z stays where it is
            assert xn[2, 0] == x[2]
    assert all(c in n.a_rows[r] and r in n.a_cols[c] for r, c in n.a_nonzeros)
    # the collision rows: h >= 0 outside 2 rc, with exact Jacobians
    h, Ja, Jb = function(n, "pair_function")(x, x + np.array([0.6, 0, 0, 0]))
    assert h[0, 0] == pytest.approx(0, abs=1e-12)
    assert np.ravel(Ja)[3] == 0 and np.allclose(np.ravel(Ja), -np.ravel(Jb))


def test_the_station_and_the_example_take_the_nmpcs_numbers(trio):
    spec, models, problems = trio
    n, st = problems["trio_nmpc"], problems["trio_station"]
    assert (st.row_a, st.row_b, st.row_distances) == (n.row_a, n.row_b, n.row_distances)
    assert st.state_slots == ((0, 1, 3), (0, 1, 3), (0, 1, 2, 3)) and st.ny_of == (2, 2, 3)
    assert st.estimators == ("trio_A_estimator", "trio_B_estimator", "trio_C_estimator")
    assert st.startup_robots == min(spec.estimator.startup_robots, 3)
    # a lost robot's speeds: zero, sigma half its largest speed
    assert st.lost_speed_sigmas[1] == pytest.approx((0.25, 0.2, 0.35))
    assert any(str(n.qp_cap) in line for line in st.work_bound)
    ex = example_problem(spec)
    assert ex.initial == tuple(initial_team_state(spec).ravel())
    # each robot's row padded to the team's strides: a ground robot has no elevation
    assert ex.measurement_sigma[2] == 0 and ex.angle_mask == (0, 1, 0, 0, 1, 0, 0, 1, 1)
    assert ex.speed_sigma[:3] == (0.01, 0.05, 0) and ex.skip_limit_s == SKIP_S
    assert (ex.pair_distance, ex.observer_distance) == pytest.approx((0.6, 0.5))
    assert ex.steps == spec.steps and len(ex.observer_sigma) == 2 * len(models)
