"""A robot's estimator as the station runs it (c_runtime/mrs_estimator.inc): the MHE's heading
hypotheses, their reduction, the mixture covariance; the EKF path; on seeded runs of Problem M."""

import math

import numpy as np
import pytest
from conftest import EXAMPLES

from mrsgen.loop import open_loop
from mrsgen.model import initial_team_state, team_models
from mrsgen.runtime import build
from mrsgen.study.compare import _case_sigmas
from mrsgen.study.metrics import errors

CHI2_4_95, CHI2_3_95 = 9.4877, 7.8147


@pytest.fixture(scope="module")
def compare_package():
    return build(EXAMPLES / "mhe_vs_ekf.yaml")


def team_run(package, seed, sigma_case=1):
    """Problem M's open loop, robot by robot: true headings drawn uniformly, the case's
    measurement noise (as study.compare draws them)."""
    spec = package.spec
    models = team_models(spec)
    rng = np.random.default_rng(seed)
    x0 = initial_team_state(spec)
    sigma = _case_sigmas(spec)[sigma_case]
    runs = []
    for i, m in enumerate(models):
        x0[i, m.heading] = math.pi - 2 * math.pi * rng.random()
        runs.append(open_loop(spec, m, x0[i], rng, sigma))
    return models, sigma, runs


def run_estimator(est, y, u_odo, xi_odo):
    """Estimates, covariances and the count of failed samples of one robot's estimator."""
    ok = est.status_codes.OK
    xs, Ps, failures = [], [], 0
    assert est.start(y[0]) == ok
    xs.append(est.x)
    Ps.append(est.P)
    for k in range(1, y.shape[0]):
        assert est.preparation() == ok
        failures += est.feedback(y[k], u_odo[k - 1], xi_odo[k - 1]) != ok
        xs.append(est.x)
        Ps.append(est.P)
    return np.array(xs), np.array(Ps), failures


def robot_run(package, robot, seed, kind="mhe"):
    models, sigma, runs = team_run(package, seed)
    i = [m.name for m in models].index(robot)
    run = runs[i]
    x, y, u_odo, xi_odo = run.x, run.y, run.u_odo, run.xi_odo
    p = package.problems[f"{package.spec.name}_{robot}_mhe"]
    est = package.estimator(robot, kind=kind, odometry_sigma=p.odometry_sigma,
                            measurement_sigma=sigma)
    xs, Ps, failures = run_estimator(est, y, u_odo, xi_odo)
    model = models[i]
    return model, x, xs, Ps, failures, errors(xs, x, list(model.position), model.heading)


def test_the_jump_gate_takes_the_noise_it_is_told(compare_package):
    """Noise case 3 (sigmas 9x the spec's range, 6x its angles), told by set_noise: the jump
    gate refuses next to nothing (it refused three in four measurements while it kept the
    spec's sigmas), and the estimate stays within its noise; then, told the spec's sigmas again,
    a 2 m jump in range is refused."""
    spec = compare_package.spec
    for robot, seed in (("R1", 11), ("R2", 12), ("R3", 13)):
        models, sigma, runs = team_run(compare_package, seed, 2)
        i = [m.name for m in models].index(robot)
        run, p = runs[i], compare_package.problems[f"{spec.name}_{robot}_mhe"]
        told = compare_package.estimator(robot, odometry_sigma=p.odometry_sigma,
                                         measurement_sigma=sigma)
        xs, _, failures = run_estimator(told, run.y, run.u_odo, run.xi_odo)
        e_pos, _ = errors(xs, run.x, list(models[i].position), models[i].heading)
        assert failures == 0 and told.gated <= 0.02 * run.y.shape[0], robot
        assert np.sqrt(np.mean(e_pos[run.y.shape[0] // 2:] ** 2)) < 0.5, robot
    models, sigma, runs = team_run(compare_package, 14)   # case 2: the spec's own sigmas
    est = compare_package.estimator("R1")   # the spec's sigmas
    y, jump = runs[0].y, 2.0 * np.eye(runs[0].y.shape[1])[0]
    assert est.start(y[0]) == est.status_codes.OK
    for k in range(1, 40):
        if k == 30:
            assert est.gated == 0
        biased = y[k] + jump if k >= 30 else y[k]
        est.preparation()
        est.feedback(biased, runs[0].u_odo[k - 1], runs[0].xi_odo[k - 1])
    assert est.gated == 10   # 10 samples: less than 2 m at the robot's top speed


@pytest.mark.parametrize("robot,seed", [("R1", 1), ("R2", 2), ("R3", 3)])
def test_nees_with_arrival_cost_updates(compare_package, robot, seed):
    """Seeded noise case 2 runs of Problem M: the MHE's covariance of x_q is consistent."""
    model, truth, xs, Ps, failures, _ = robot_run(compare_package, robot, seed)
    assert failures == 0
    e = xs - truth
    e[:, model.heading] = np.arctan2(np.sin(e[:, model.heading]), np.cos(e[:, model.heading]))
    nees = np.array([ek @ np.linalg.solve(P, ek) for ek, P in zip(e, Ps, strict=True)])
    assert np.mean(nees <= CHI2_4_95) >= 0.9
    # position NEES alone (the heading's is loose in the first samples)
    pos = list(model.position)
    nees_p = np.array([ek[pos] @ np.linalg.solve(P[np.ix_(pos, pos)], ek[pos])
                       for ek, P in zip(e, Ps, strict=True)])
    assert np.mean(nees_p <= CHI2_3_95) >= 0.9


@pytest.mark.parametrize("seed", [4, 5, 6])
def test_heading_hypotheses_find_the_heading(compare_package, seed):
    *_, (e_pos, e_head) = robot_run(compare_package, "R1", seed)
    k5 = int(round(5.0 / compare_package.spec.dt))
    assert np.all(e_head[k5:] < 0.2)
    assert np.sqrt(np.mean(e_pos[k5:] ** 2)) < 0.1


def test_hypotheses_run_side_by_side_then_reduce_in_bounded_steps(compare_package):
    """Four hypotheses until the window is full; then their reduction (convergence, restarts)
    at most startup_iterations Gauss-Newton iterations a sample, until one MHE is left."""
    spec = compare_package.spec
    p = compare_package.problems[f"{spec.name}_R1_estimator"]
    assert p.hypothesis_headings == pytest.approx((0.0, math.pi / 2, math.pi, -math.pi / 2))
    models, sigma, runs = team_run(compare_package, 9)
    y, u_odo, xi_odo = runs[0].y, runs[0].u_odo, runs[0].xi_odo
    est = compare_package.estimator("R1")
    ok = est.status_codes.OK
    assert est.start(y[0]) == ok and est.hypotheses == 4
    spent, done_at = [], None
    for k in range(1, 120):
        before = est.reduction_iterations
        assert est.preparation() == ok
        assert est.feedback(y[k], u_odo[k - 1], xi_odo[k - 1]) == ok
        spent.append(est.reduction_iterations - before)
        assert est.x.shape == (4,) and np.all(np.linalg.eigvalsh(est.P) > 0)
        if k + 1 < p.keep_until:
            assert est.hypotheses == 4 and spent[-1] == 0
        if est.reductions and done_at is None:
            done_at = k
    assert max(spent) <= p.startup_iterations
    assert done_at is not None and est.hypotheses == 1 and est.reductions == 1
    # the work of the old all-at-once reduction, spread over several samples
    assert est.reduction_iterations > 3 * p.startup_iterations
    assert done_at - (p.keep_until - 1) >= est.reduction_iterations // p.startup_iterations - 1


def test_hypotheses_and_mixture_against_a_numpy_reference(compare_package):
    """The C policy against the same policy built here from four plain MHEs: eq. 14 at each
    heading with a flat heading prior, the lowest cost reported, the covariance of the Gaussian
    mixture (weights exp(-(J - J_min) / 2), the hypotheses' spread added)."""
    spec = compare_package.spec
    p = compare_package.problems[f"{spec.name}_R2_estimator"]
    models, sigma, runs = team_run(compare_package, 11)
    y, u_odo, xi_odo = runs[1].y, runs[1].u_odo, runs[1].xi_odo
    est = compare_package.estimator("R2")
    mhes = [compare_package.mhe("R2") for _ in p.hypothesis_headings]
    h = p.heading
    est.start(y[0])
    for m, phi in zip(mhes, p.hypothesis_headings, strict=True):
        m.start(y[0])
        m.set_heading(phi)
        w = m.window()
        P0 = w["P0"].copy()
        P0[h, :] = P0[:, h] = 0.0
        P0[h, h] = p.flat_heading_sigma**2
        m.set_prior(w["xbar"], P0)
    for k in range(1, 6):
        est.preparation()
        est.feedback(y[k], u_odo[k - 1], xi_odo[k - 1])
        costs = []
        for m in mhes:
            m.preparation()
            m.feedback(y[k], u_odo[k - 1], xi_odo[k - 1])
            costs.append(m.cost)
        best = int(np.argmin(costs))
        weights = np.exp(-0.5 * (np.array(costs) - min(costs)))
        weights /= weights.sum()
        P = np.zeros((4, 4))
        for wi, m in zip(weights, mhes, strict=True):
            d = m.x - mhes[best].x
            d[h] = np.arctan2(np.sin(d[h]), np.cos(d[h]))
            P += wi * (m.P + np.outer(d, d))
        np.testing.assert_allclose(est.x, mhes[best].x, rtol=0, atol=1e-12)
        np.testing.assert_allclose(est.P, 0.5 * (P + P.T), rtol=1e-9, atol=1e-12)
        assert est.cost == pytest.approx(costs[best], rel=1e-12)


def test_ekf_kind_and_missing_measurements(compare_package):
    """The EKF path predicts without a measurement; the MHE skips it in its window; both
    stay finite and close to the truth over a dropout of a few samples."""
    models, sigma, runs = team_run(compare_package, 5)
    x, y, u_odo, xi_odo = runs[2].x, runs[2].y, runs[2].u_odo, runs[2].xi_odo
    for kind in ("ekf", "mhe"):
        est = compare_package.estimator("R3", kind=kind, measurement_sigma=sigma)
        ok = est.status_codes.OK
        est.start(y[0])
        for k in range(1, 80):
            est.preparation()
            yk = None if 60 <= k < 64 else y[k]
            assert est.feedback(yk, u_odo[k - 1], xi_odo[k - 1]) == ok
            if k == 63:  # after four samples without a measurement: predicted, wider
                assert np.trace(est.P[:3, :3]) > 0
        assert np.linalg.norm(est.x[:3] - x[79, :3]) < 0.3, kind


def test_set_kind_refuses_unknown_kinds(compare_package):
    est = compare_package.estimator("R1")
    codes = compare_package.status
    assert est._call("set_kind", 99) == codes.BAD_ARGUMENT


@pytest.mark.parametrize("kind", ["mhe", "ekf"])
def test_an_outlier_first_is_no_anchor(compare_package, kind):
    """The first measurement 4 m off in range: the next (true) one disagrees with it before any
    has agreed, so the estimate starts again from it (counted as reacquired) and tracks; it was
    held off the truth for the whole run, every true measurement refused as a jump."""
    models, sigma, runs = team_run(compare_package, 21)
    run, p = runs[0], compare_package.problems[f"{compare_package.spec.name}_R1_mhe"]
    y = run.y.copy()
    y[0, 0] += 4.0
    est = compare_package.estimator("R1", kind=kind, odometry_sigma=p.odometry_sigma,
                                    measurement_sigma=sigma)
    xs, _, failures = run_estimator(est, y[:60], run.u_odo, run.xi_odo)
    e_pos, _ = errors(xs, run.x[:60], list(models[0].position), models[0].heading)
    assert e_pos[0] > 3.0 and failures == 0
    assert est.reacquired == 1 and est.gated == 0
    assert np.all(e_pos[1:] < 0.2)
