"""The generated MHE: converged windows against an independent CasADi+IPOPT NLP, window filling,
arrival cost consistency (NEES), heading hypotheses, bounds, status codes, strict C."""

from __future__ import annotations

import subprocess

import casadi as ca
import numpy as np
import pytest
from conftest import EXAMPLES, write_spec

CHI2_4_95 = 9.487729036781154  # 95% quantile of chi^2 with 4 degrees of freedom
CHI2_3_95 = 7.814727903251178


# ---- the model, written out independently of mrsgen.model / mrsgen.problems ----

def kinematics(x, u, xi, dt, kind):
    """Euler step of eq. 1-3: aerial nonholonomic u = [vx, vz, wz], xi = [vbx, vbz, wbz];
    ground nonholonomic u = [vx, wz], xi = [vbx, wbz]."""
    if kind == "aerial":
        px, py, pz, phi = x[0], x[1], x[2], x[3]
        vx, vz, wz = u[0], u[1], u[2]
        vbx, vbz, wbz = xi[0], xi[1], xi[2]
        return ca.vertcat(px + dt * (vx * ca.cos(phi) - vbx + py * wbz),
                          py + dt * (vx * ca.sin(phi) - px * wbz),
                          pz + dt * (vz - vbz), phi + dt * (wz - wbz))
    px, py, phi = x[0], x[1], x[2]
    vx, wz = u[0], u[1]
    vbx, wbz = xi[0], xi[1]
    return ca.vertcat(px + dt * (vx * ca.cos(phi) - vbx + py * wbz),
                      py + dt * (vx * ca.sin(phi) - px * wbz), phi + dt * (wz - wbz))


def residual(y, x, kind):
    if kind == "aerial":
        rho = ca.sqrt(x[0] ** 2 + x[1] ** 2)
        h = ca.vertcat(ca.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2), ca.atan2(x[1], x[0]),
                       ca.atan2(x[2], rho))
    else:
        h = ca.vertcat(ca.sqrt(x[0] ** 2 + x[1] ** 2), ca.atan2(x[1], x[0]))
    e = y - h
    return ca.vertcat(e[0], *[ca.atan2(ca.sin(e[i]), ca.cos(e[i])) for i in range(1, e.shape[0])])


def reference_nlp(window, kind, dt, V, W, nu, lower, upper, x_lower=None, x_upper=None,
                  missing=(), huber=0.0):
    """Independent CasADi+IPOPT solve of one window (tight tolerance); `missing`: the window's
    samples without a measurement; huber > 0: the Huber loss beyond that many sigmas."""
    n = window["n"]
    nx = window["x"].shape[1]
    nw = len(W)
    X = ca.SX.sym("X", nx, n)
    U = ca.SX.sym("U", nw, n - 1)
    A = np.linalg.inv(window["P0"])
    e0 = X[:, 0] - window["xbar"]
    J = ca.mtimes([e0.T, A, e0])
    g = []
    for k in range(n):
        if k in missing:
            continue
        r = residual(window["y"][k], X[:, k], kind)
        z2 = V * r**2
        if huber > 0:
            z2 = ca.if_else(z2 > huber**2, 2 * huber * np.sqrt(V) * ca.fabs(r) - huber**2, z2)
        J += ca.sum1(z2)
    for k in range(n - 1):
        J += ca.sum1(W * (U[:, k] - window["odometry"][k]) ** 2)
        g.append(X[:, k + 1] - kinematics(X[:, k], U[:nu, k], U[nu:, k], dt, kind))
    z = ca.vertcat(ca.vec(X), ca.vec(U))
    solver = ca.nlpsol("ref", "ipopt", {"x": z, "f": J, "g": ca.vertcat(*g)},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                        "ipopt.tol": 1e-12, "ipopt.acceptable_tol": 1e-12,
                        "ipopt.max_iter": 200})
    z0 = np.concatenate([window["x"].ravel(), window["w"].ravel()])
    x_lower = np.full(nx, -np.inf) if x_lower is None else x_lower
    x_upper = np.full(nx, np.inf) if x_upper is None else x_upper
    lbz = np.concatenate([np.tile(x_lower, n), np.tile(lower, n - 1)])
    ubz = np.concatenate([np.tile(x_upper, n), np.tile(upper, n - 1)])
    sol = solver(x0=z0, lbx=lbz, ubx=ubz, lbg=0, ubg=0)
    zs = np.asarray(sol["x"]).ravel()
    return zs[:nx * n].reshape(n, nx), zs[nx * n:].reshape(n - 1, nw), float(sol["f"])


def simulate(kind, steps, dt, rng, x0, meas_sigma, odo_sigma, u_fn, xi_fn):
    f = lambda x, u, xi: np.asarray(kinematics(ca.DM(x), ca.DM(u), ca.DM(xi), dt, kind)).ravel()  # noqa: E731
    xs, ys, odo = [np.asarray(x0, float)], [], []
    for k in range(steps):
        u, xi = np.asarray(u_fn(k), float), np.asarray(xi_fn(k), float)
        xs.append(f(xs[-1], u, xi))
        odo.append(np.concatenate([u, xi]) + odo_sigma * rng.standard_normal(len(odo_sigma)))
    for x in xs:
        y = -np.asarray(residual(ca.DM.zeros(len(meas_sigma)), ca.DM(x), kind)).ravel()
        ys.append(y + meas_sigma * rng.standard_normal(len(meas_sigma)))
    return np.array(xs), np.array(ys), np.array(odo)


# ---- fixtures ----

@pytest.fixture(scope="module")
def sim_package():
    from mrsgen.runtime import build

    return build(EXAMPLES / "paper_sim.yaml")


@pytest.fixture(scope="module")
def sim_nogate_package(tmp_path_factory):
    """Problem S without the innovation gate: odometry far past a bound makes honest innovations
    large enough to gate valid measurements, and these tests are about the bounds."""
    import yaml

    from mrsgen.runtime import build

    data = yaml.safe_load((EXAMPLES / "paper_sim.yaml").read_text())
    data["estimator"]["gate_probability"] = None
    return build(write_spec(tmp_path_factory.mktemp("nogate") / "paper_sim.yaml", data))


@pytest.fixture(scope="module")
def ground_package(tmp_path_factory):
    from conftest import SMALL_GROUND

    from mrsgen.runtime import build

    data = dict(SMALL_GROUND, estimator={"kind": "mhe", "horizon": 12})
    path = write_spec(tmp_path_factory.mktemp("ground") / "tiny.yaml", data)
    return build(path)


def aerial_data(rng, steps, dt, meas_sigma, odo_sigma):
    x0 = np.array([1.0, 2.5, 0.3, 0.4])
    return simulate("aerial", steps, dt, rng, x0, meas_sigma, odo_sigma,
                    lambda k: [0.3 + 0.1 * np.sin(k / 7), 0.05, 0.3 * np.cos(k / 11)],
                    lambda k: [0.1, 0.0, -0.05])


def ground_data(rng, steps, dt, meas_sigma, odo_sigma):
    x0 = np.array([1.0, 1.5, -0.5])
    return simulate("ground", steps, dt, rng, x0, meas_sigma, odo_sigma,
                    lambda k: [0.3, 0.2 * np.cos(k / 9)], lambda k: [0.1, 0.05])


# ---- tests ----

@pytest.mark.parametrize("which", ["aerial", "ground"])
def test_converged_windows_match_independent_ipopt(sim_package, ground_package, which):
    package = sim_package if which == "aerial" else ground_package
    robot = "R1" if which == "aerial" else "A"
    mhe = package.mhe(robot)
    p = mhe.problem
    dt = package.spec.dt
    rng = np.random.default_rng(11)
    # noise other than the spec's: set_noise must recompute V and W (inverse variance)
    meas_sigma = np.array(p.measurement_sigma) * 1.5
    odo_sigma = np.array(p.odometry_sigma) * 0.8
    mhe.set_noise(odo_sigma, meas_sigma)
    V, W = 1 / meas_sigma**2, 1 / odo_sigma**2
    data = aerial_data if which == "aerial" else ground_data
    steps = p.ne + 12
    xs, ys, odo = data(rng, steps, dt, meas_sigma, odo_sigma)
    lower = np.where(np.array(p.bounded) == 1, p.w_lower, -np.inf)
    upper = np.where(np.array(p.bounded) == 1, p.w_upper, np.inf)
    assert mhe.start(ys[0]) == mhe.status_codes.OK
    checked = 0
    for k in range(1, steps + 1):
        assert mhe.preparation() == mhe.status_codes.OK
        assert mhe.feedback(ys[k], odo[k - 1][:p.nu], odo[k - 1][p.nu:]) == mhe.status_codes.OK
        if k in (3, p.ne, p.ne + 1, steps):  # filling, just full, shifted (arrival cost), later
            window = mhe.window()
            x_ref, w_ref, cost_ref = reference_nlp(window, which, dt, V, W, p.nu, lower, upper,
                                                   huber=p.huber)
            assert mhe.iterate(60, 1e-13) == mhe.status_codes.OK
            got = mhe.window()
            assert got["n"] == min(k + 1, p.ne + 1)
            np.testing.assert_allclose(got["x"], x_ref, rtol=0, atol=1e-5)
            np.testing.assert_allclose(got["w"], w_ref, rtol=0, atol=1e-5)
            assert mhe.cost == pytest.approx(cost_ref, rel=1e-6)
            checked += 1
    assert checked == 4


def test_missing_measurements_match_ipopt_without_them(sim_package):
    """Samples without a measurement (y NULL) leave their term out of the window's cost, also
    the newest sample's and, once shifted to the front, the arrival cost's update."""
    mhe = sim_package.mhe("R2")
    p = mhe.problem
    dt = sim_package.spec.dt
    rng = np.random.default_rng(17)
    meas_sigma, odo_sigma = np.array(p.measurement_sigma), np.array(p.odometry_sigma)
    V, W = 1 / meas_sigma**2, 1 / odo_sigma**2
    steps = p.ne + 10
    xs, ys, odo = aerial_data(rng, steps, dt, meas_sigma, odo_sigma)
    lower = np.where(np.array(p.bounded) == 1, p.w_lower, -np.inf)
    upper = np.where(np.array(p.bounded) == 1, p.w_upper, np.inf)
    dropped = {4, 5, 9, p.ne + 2, steps}
    ok = sim_package.status.OK
    assert mhe.start(ys[0]) == ok
    for k in range(1, steps + 1):
        assert mhe.preparation() == ok
        y = None if k in dropped else ys[k]
        assert mhe.feedback(y, odo[k - 1][:p.nu], odo[k - 1][p.nu:]) == ok
        if k in (6, p.ne + 2, steps):
            window = mhe.window()
            first = k - window["n"] + 1
            missing = {d - first for d in dropped if first <= d <= k}
            x_ref, w_ref, cost_ref = reference_nlp(window, "aerial", dt, V, W, p.nu, lower,
                                                   upper, missing=missing, huber=p.huber)
            assert mhe.iterate(60, 1e-13) == ok
            got = mhe.window()
            np.testing.assert_allclose(got["x"], x_ref, rtol=0, atol=1e-5)
            np.testing.assert_allclose(got["w"], w_ref, rtol=0, atol=1e-5)
            assert mhe.cost == pytest.approx(cost_ref, rel=1e-6)
            assert np.linalg.norm(mhe.x[:3] - xs[k, :3]) < 0.15


def test_active_speed_bound_matches_ipopt(sim_nogate_package):
    """An odometry reading far past a speed bound: the clamped solve is the bounded NLP's."""
    mhe = sim_nogate_package.mhe("R1")
    p = mhe.problem
    dt = sim_nogate_package.spec.dt
    rng = np.random.default_rng(5)
    meas_sigma, odo_sigma = np.array(p.measurement_sigma), np.array(p.odometry_sigma)
    xs, ys, odo = aerial_data(rng, 12, dt, meas_sigma, odo_sigma)
    odo[6, 0] = p.w_upper[0] + 0.5  # vx reading far above the widened bound
    mhe.start(ys[0])
    for k in range(1, 13):
        mhe.preparation()
        assert mhe.feedback(ys[k], odo[k - 1][:p.nu], odo[k - 1][p.nu:]) == mhe.status_codes.OK
    assert mhe.iterate(60, 1e-13) == mhe.status_codes.OK
    assert mhe.active_bounds >= 1
    got = mhe.window()
    assert got["w"][6, 0] == pytest.approx(p.w_upper[0], abs=1e-12)
    lower = np.where(np.array(p.bounded) == 1, p.w_lower, -np.inf)
    upper = np.where(np.array(p.bounded) == 1, p.w_upper, np.inf)
    x_ref, w_ref, _ = reference_nlp(got, "aerial", dt, 1 / meas_sigma**2, 1 / odo_sigma**2,
                                    p.nu, lower, upper, huber=p.huber)
    np.testing.assert_allclose(got["x"], x_ref, atol=1e-5, rtol=0)
    np.testing.assert_allclose(got["w"], w_ref, atol=1e-5, rtol=0)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_several_bounds_match_ipopt(sim_nogate_package, seed):
    """Readings past and near the bounds of vx and wz in neighbouring intervals."""
    sim_package = sim_nogate_package
    mhe = sim_package.mhe("R2")
    p = mhe.problem
    dt = sim_package.spec.dt
    rng = np.random.default_rng(seed)
    meas_sigma, odo_sigma = np.array(p.measurement_sigma), np.array(p.odometry_sigma)
    xs, ys, odo = aerial_data(rng, 16, dt, meas_sigma, odo_sigma)
    for k in range(4, 12):
        i = 0 if k % 2 else 2
        odo[k, i] = p.w_upper[i] + rng.uniform(-0.02, 0.15) if rng.random() < 0.7 \
            else p.w_lower[i] - rng.uniform(-0.02, 0.15)
    mhe.start(ys[0])
    for k in range(1, 17):
        mhe.preparation()
        assert mhe.feedback(ys[k], odo[k - 1][:p.nu], odo[k - 1][p.nu:]) == mhe.status_codes.OK
    # outliers make this a large-residual problem: Gauss-Newton converges only linearly here
    status = sim_package.status
    assert mhe.iterate(300, 1e-12) in (status.OK, status.NOT_CONVERGED)
    assert mhe.active_bounds >= 1
    got = mhe.window()
    lower = np.where(np.array(p.bounded) == 1, p.w_lower, -np.inf)
    upper = np.where(np.array(p.bounded) == 1, p.w_upper, np.inf)
    assert np.all(got["w"] <= upper + 1e-12) and np.all(got["w"] >= lower - 1e-12)
    x_ref, w_ref, cost_ref = reference_nlp(got, "aerial", dt, 1 / meas_sigma**2,
                                           1 / odo_sigma**2, p.nu, lower, upper, huber=p.huber)
    np.testing.assert_allclose(got["x"], x_ref, atol=1e-5, rtol=0)
    np.testing.assert_allclose(got["w"], w_ref, atol=1e-5, rtol=0)
    assert mhe.cost == pytest.approx(cost_ref, rel=1e-6)


def test_window_fills_from_the_first_sample(sim_package):
    mhe = sim_package.mhe("R2")
    p = mhe.problem
    rng = np.random.default_rng(2)
    xs, ys, odo = aerial_data(rng, p.ne + 5, sim_package.spec.dt, np.array(p.measurement_sigma),
                              np.array(p.odometry_sigma))
    status = sim_package.status
    assert mhe.preparation() == status.NOT_STARTED
    assert mhe.start(ys[0]) == status.OK
    assert mhe.n == 1
    # eq. 14 then one solve: position near the truth, heading 0, covariance from the solve
    assert np.linalg.norm(mhe.x[:3] - xs[0, :3]) < 0.15
    assert mhe.x[3] == 0.0
    assert mhe.P[3, 3] == pytest.approx(p.initial_sigma[3] ** 2)
    assert mhe.feedback(ys[1], odo[0][:3], odo[0][3:]) == status.NOT_PREPARED
    for k in range(1, p.ne + 5):
        assert mhe.preparation() == status.OK
        assert mhe.feedback(ys[k], odo[k - 1][:3], odo[k - 1][3:]) == status.OK
        assert mhe.n == min(k + 1, p.ne + 1)
        assert np.all(np.isfinite(mhe.x)) and np.all(np.linalg.eigvalsh(mhe.P) > 0)
        assert np.linalg.norm(mhe.x[:3] - xs[k, :3]) < 0.15
        assert mhe.preparation_time > 0 and mhe.feedback_time > 0


def test_rti_tracks_the_converged_solution(sim_package):
    mhe = sim_package.mhe("R1")
    p = mhe.problem
    rng = np.random.default_rng(8)
    xs, ys, odo = aerial_data(rng, 60, sim_package.spec.dt, np.array(p.measurement_sigma),
                              np.array(p.odometry_sigma))
    mhe.start(ys[0])
    mhe.set_heading(0.4)
    for k in range(1, 61):
        mhe.preparation()
        mhe.feedback(ys[k], odo[k - 1][:3], odo[k - 1][3:])
    rti, sd = mhe.x, np.sqrt(np.diag(mhe.P))
    mhe.iterate(50, 1e-12)
    # one Gauss-Newton step per sample stays within a small share of the estimate's sigma
    assert np.all(np.abs(rti - mhe.x) < 0.1 * sd)


def test_strict_c_and_no_heap(sim_package, tmp_path):
    from mrsgen.codegen.compiler import compile_object

    sources = sorted(sim_package.directory.glob("*_mhe.c"))
    assert len(sources) == 3
    for src in sources:
        obj = tmp_path / (src.stem + ".o")
        compile_object(src, obj, ("-O2",))
        symbols = subprocess.run(["nm", str(obj)], capture_output=True, text=True,
                                 check=True).stdout
        undefined = {line.split()[-1] for line in symbols.splitlines() if " U " in line}
        assert not undefined & {"malloc", "calloc", "realloc", "free", "printf", "puts"}
        exported = [line.split()[-1] for line in symbols.splitlines()
                    if line.split()[-2:-1] and line.split()[-2] == "T"]
        assert exported and all(s.startswith(src.stem) for s in exported), exported


def test_settings_between_preparation_and_feedback(sim_package):
    """A second preparation() does not advance the window again; set_noise() after preparation
    gives the same step as set_noise() before it."""
    p = sim_package.problems["paper_sim_R3_mhe"]
    rng = np.random.default_rng(4)
    xs, ys, odo = aerial_data(rng, p.ne + 8, sim_package.spec.dt, np.array(p.measurement_sigma),
                              np.array(p.odometry_sigma))
    a, b = sim_package.mhe("R3"), sim_package.mhe("R3")
    noise = (np.array(p.odometry_sigma) * 2, np.array(p.measurement_sigma) * 3)
    a.set_noise(*noise)
    for m in (a, b):
        m.start(ys[0])
    for k in range(1, p.ne + 8):
        for m in (a, b):
            assert m.preparation() == m.status_codes.OK
        assert b.preparation() == b.status_codes.OK  # again: no second shift
        assert a.n == b.n == min(k + 1, p.ne + 1)
        b.set_noise(*noise)
        for m in (a, b):
            assert m.feedback(ys[k], odo[k - 1][:3], odo[k - 1][3:]) == m.status_codes.OK
        np.testing.assert_allclose(a.x, b.x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(a.P, b.P, rtol=0, atol=1e-12)


# ---- state bounds (spec estimator.state_bounds) ----

STATE_BOUNDED_AERIAL = {
    "name": "sbaer",
    "dt": 0.2,
    "duration": 3.0,
    "observer": {"kind": "aerial", "holonomic": False,
                 "speeds": {"vx": 0.1, "vz": 0.0, "wz": 0.0}},
    "observed": [{
        "name": "R1",
        "kind": "aerial",
        "holonomic": False,
        "initial": {"x": 1.0, "y": 2.5, "z": 0.5, "phi": 0.0},
        "reference": {"x": "4 + 1.5*sin(0.22*t)", "y": "1.5*cos(0.22*t)", "z": "0.5"},
        "limits": {"vx": [-0.25, 0.6], "vz": [-0.25, 0.6], "wz": [-0.7, 0.7]},
    }],
    "sensors": {"range_sigma": 0.0167, "bearing_sigma": 0.0175, "elevation_sigma": 0.0175,
                "odometry_sigma": {"vx": 0.01, "vz": 0.01, "wz": 0.0873},
                "observer_odometry_sigma": {"vx": 0.01, "vz": 0.01, "wz": 0.0873}},
    # z: the robot flies at 0.5 with noisy elevation; x: the upper bound cuts the path (max 1.06)
    "estimator": {"kind": "mhe", "horizon": 12,
                  "state_bounds": {"z": [0.45, 0.55], "x": [-5.0, 1.04]}},
    "controller": {"horizon": 5, "Q": [10, 10, 10, 0.1], "R": [25, 25, 25], "terminal_scale": 5,
                   "collision": {"robot_radius": 0.225, "observer_radius": 0.3}},
}


@pytest.fixture(scope="module")
def state_bounds_package(tmp_path_factory):
    from mrsgen.runtime import build

    path = write_spec(tmp_path_factory.mktemp("sbaer") / "sbaer.yaml", STATE_BOUNDED_AERIAL)
    return build(path)


@pytest.fixture(scope="module")
def ground_state_bounds_package(tmp_path_factory):
    from conftest import SMALL_GROUND

    from mrsgen.runtime import build

    # the heading (not wrapped inside the bound) and y cut through ground_data's path
    data = dict(SMALL_GROUND, name="sbgnd",
                estimator={"kind": "mhe", "horizon": 10,
                           "state_bounds": {"phi": [-0.47, 1.0], "y": [1.2, 5.0]}})
    path = write_spec(tmp_path_factory.mktemp("sbgnd") / "sbgnd.yaml", data)
    return build(path)


def state_bounded_data(rng, steps, dt, meas_sigma, odo_sigma):
    x0 = np.array([1.0, 2.5, 0.5, 0.4])  # z stays at 0.5, x peaks at 1.06
    return simulate("aerial", steps, dt, rng, x0, meas_sigma, odo_sigma,
                    lambda k: [0.3 + 0.1 * np.sin(k / 7), 0.0, 0.3 * np.cos(k / 11)],
                    lambda k: [0.1, 0.0, -0.05])


def _bounds(p):
    def where(flags, values, none):
        return np.where(np.array(flags) == 1, values, none)
    return (where(p.bounded, p.w_lower, -np.inf), where(p.bounded, p.w_upper, np.inf),
            where(p.x_bounded, p.x_lower, -np.inf), where(p.x_bounded, p.x_upper, np.inf))


def test_state_bounds_ir(state_bounds_package, sim_package):
    p = state_bounds_package.problems["sbaer_R1_mhe"]
    assert p.state_bounds and p.bounded_states == ("x", "z")
    assert p.x_bounded == (1, 0, 1, 0)
    assert p.x_lower[0] == -5.0 and p.x_upper[2] == 0.55 and p.x_upper[1] >= 1e20
    q = sim_package.problems["paper_sim_R1_mhe"]
    assert not q.state_bounds and q.x_bounded == (0, 0, 0, 0)
    # no state bounds: their code and fields are compiled out, their data not generated
    plain, bounded = sim_package.directory, state_bounds_package.directory
    assert "#define STATE_BOUNDS 0" in (plain / "paper_sim_R1_mhe.c").read_text()
    assert "#define STATE_BOUNDS 1" in (bounded / "sbaer_R1_mhe.c").read_text()
    assert "x_lower" not in (plain / "paper_sim_R1_mhe_functions.h").read_text()
    assert "x_lower" in (bounded / "sbaer_R1_mhe_functions.h").read_text()


@pytest.mark.parametrize("which,seed", [("aerial", 1), ("aerial", 2), ("aerial", 5),
                                        ("ground", 3)])
def test_state_bounds_match_ipopt(state_bounds_package, ground_state_bounds_package, which,
                                  seed):
    """Windows of recorded data where the state bounds bind: the converged iterate is the bounded
    NLP's optimum (independent CasADi+IPOPT), held states sit on their bounds."""
    package = state_bounds_package if which == "aerial" else ground_state_bounds_package
    robot = "R1" if which == "aerial" else "A"
    mhe = package.mhe(robot)
    p = mhe.problem
    dt = package.spec.dt
    rng = np.random.default_rng(seed)
    meas_sigma = np.array(p.measurement_sigma) * (np.array([1.0, 1.0, 3.0]) if which == "aerial"
                                                  else 1.0)
    odo_sigma = np.array(p.odometry_sigma)
    mhe.set_noise(odo_sigma, meas_sigma)
    V, W = 1 / meas_sigma**2, 1 / odo_sigma**2
    data = state_bounded_data if which == "aerial" else ground_data
    steps = p.ne + 10
    xs, ys, odo = data(rng, steps, dt, meas_sigma, odo_sigma)
    lower, upper, x_lower, x_upper = _bounds(p)
    assert mhe.start(ys[0]) == mhe.status_codes.OK
    active = 0
    for k in range(1, steps + 1):
        assert mhe.preparation() == mhe.status_codes.OK
        assert mhe.feedback(ys[k], odo[k - 1][:p.nu], odo[k - 1][p.nu:]) == mhe.status_codes.OK
        if k in (3, p.ne, p.ne + 1, steps):
            window = mhe.window()
            x_ref, w_ref, cost_ref = reference_nlp(window, which, dt, V, W, p.nu, lower, upper,
                                                   x_lower, x_upper, huber=p.huber)
            assert mhe.iterate(100, 1e-13) == mhe.status_codes.OK
            got = mhe.window()
            assert np.all(got["x"] <= x_upper + 1e-9) and np.all(got["x"] >= x_lower - 1e-9)
            np.testing.assert_allclose(got["x"], x_ref, rtol=0, atol=1e-5)
            np.testing.assert_allclose(got["w"], w_ref, rtol=0, atol=1e-5)
            assert mhe.cost == pytest.approx(cost_ref, rel=1e-6)
            on_bound = np.isclose(got["x"], x_upper, rtol=0, atol=1e-12) | np.isclose(
                got["x"], x_lower, rtol=0, atol=1e-12)
            assert mhe.active_bounds >= np.count_nonzero(on_bound)
            active += mhe.active_bounds
            # without the state bounds the optimum leaves them: they matter here
            if mhe.active_bounds:
                x_free, _, _ = reference_nlp(window, which, dt, V, W, p.nu, lower, upper,
                                             huber=p.huber)
                assert np.any(x_free > x_upper + 1e-4) or np.any(x_free < x_lower - 1e-4)
    assert active > 0


@pytest.mark.parametrize("scale,seed", [(1.0, 7), (8.0, 4)])
def test_state_bounds_rti_loop(state_bounds_package, scale, seed):
    """The real-time iteration with state bounds: status 0 and every estimate within bounds (with
    8 times the noise some samples need more active-set passes than the limit: the states still
    past their bounds are then put on them)."""
    mhe = state_bounds_package.mhe("R1")
    p = mhe.problem
    rng = np.random.default_rng(seed)
    meas_sigma = np.array(p.measurement_sigma) * np.array([1.0, 1.0, 3.0]) * scale
    odo_sigma = np.array(p.odometry_sigma) * scale
    mhe.set_noise(odo_sigma, meas_sigma)
    xs, ys, odo = state_bounded_data(rng, 80, state_bounds_package.spec.dt, meas_sigma, odo_sigma)
    _, _, x_lower, x_upper = _bounds(p)
    assert mhe.start(ys[0]) == mhe.status_codes.OK
    active = 0
    for k in range(1, 81):
        assert mhe.preparation() == mhe.status_codes.OK
        assert mhe.feedback(ys[k], odo[k - 1][:p.nu], odo[k - 1][p.nu:]) == mhe.status_codes.OK
        active += mhe.active_bounds
        assert np.all(mhe.x <= x_upper + 1e-9) and np.all(mhe.x >= x_lower - 1e-9)
        window = mhe.window()["x"]
        assert np.all(window <= x_upper + 1e-9) and np.all(window >= x_lower - 1e-9)
        assert np.all(np.isfinite(mhe.P)) and np.all(np.linalg.eigvalsh(mhe.P) > -1e-12)
        if scale == 1.0:
            assert np.linalg.norm(mhe.x[:3] - xs[k, :3]) < 0.15
    assert active > 0


def test_state_bounds_strict_c(state_bounds_package, ground_state_bounds_package, tmp_path):
    from mrsgen.codegen.compiler import compile_object

    for package in (state_bounds_package, ground_state_bounds_package):
        (src,) = sorted(package.directory.glob("*_mhe.c"))
        compile_object(src, tmp_path / (src.stem + ".o"), ("-O2",))


def test_ipopt_peer_has_the_state_bounds(state_bounds_package):
    from mrsgen.peers.ipopt_mhe import IpoptMhe

    peer = IpoptMhe(state_bounds_package.spec, "R1")
    _, lbz, ubz, _ = peer._solver(3)
    nx = peer.model.nx
    assert np.all(lbz[:3 * nx].reshape(3, nx)[:, 0] == -5.0)
    assert np.all(ubz[:3 * nx].reshape(3, nx)[:, 2] == 0.55)
    assert np.all(np.isinf(ubz[:3 * nx].reshape(3, nx)[:, [1, 3]]))


def _settled_shift(mhe, ys, odo, prior=None):
    """Fills the window, each sample iterated to convergence (settled), optionally sets the
    prior just before the first shift; returns the smoothed x_1 before that shift and the next
    prior's mean after it."""
    p = mhe.problem
    mhe.start(ys[0])
    mhe.set_heading(0.4)
    for k in range(1, p.ne + 1):
        mhe.preparation()
        mhe.feedback(ys[k], odo[k - 1][:3], odo[k - 1][3:])
        mhe.iterate(50, 1e-12)
    if prior is not None:
        mhe.set_prior(*prior)
        mhe.iterate(50, 1e-12)
    before = mhe.window()
    assert before["n"] == p.ne + 1
    mhe.preparation()   # the shift: the arrival update
    return before["x"][1], mhe.window()["xbar"]


def test_a_settled_window_against_its_prior_recentres_the_next_one(sim_package):
    """A window converged on data that contradict its arrival prior (a position 1 m off, held
    to 5 cm) centres the next prior on its smoothed state (mrs_mhe.inc arrival_mean);
    the same data with an honest prior leave the EKF step's mean."""
    rng = np.random.default_rng(5)
    mhe = sim_package.mhe("R1")
    p = mhe.problem
    xs, ys, odo = aerial_data(rng, p.ne + 2, sim_package.spec.dt, np.array(p.measurement_sigma),
                              np.array(p.odometry_sigma))
    honest_x1, honest_xbar = _settled_shift(sim_package.mhe("R1"), ys, odo)
    assert np.max(np.abs(honest_xbar - honest_x1)) > 1e-6
    window = sim_package.mhe("R1")
    wrong = xs[0].copy()
    wrong[:2] += 1.0 / np.sqrt(2.0)
    P0 = np.diag([0.05, 0.05, 0.05, 0.1]) ** 2
    x1, xbar = _settled_shift(window, ys, odo, prior=(wrong, P0))
    np.testing.assert_allclose(xbar, x1, rtol=0, atol=1e-12)
