"""Hostile input to the generated EKF and MHE of one robot: every defect of the issue reproduced
(the status, the workspace byte for byte unchanged, recovery on valid data after), the innovation
gate, the Huber loss against the quadratic one, missing odometry held."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from conftest import SMALL_GROUND, write_spec
from test_runtime_mhe import ground_data

STEPS = 30
SANE_M = 0.15  # an estimate this close to the truth after recovery is sane (window of 10)


def _package(tmp_path_factory, name, **estimator):
    from mrsgen.runtime import build

    data = copy.deepcopy(SMALL_GROUND)
    data["estimator"] = {"kind": "mhe", "horizon": 10, **estimator}
    return build(write_spec(tmp_path_factory.mktemp(name) / "tiny.yaml", data))


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    return _package(tmp_path_factory, "huber", robust_loss="huber")


@pytest.fixture(scope="module")
def quadratic_package(tmp_path_factory):
    return _package(tmp_path_factory, "quadratic", robust_loss="quadratic")


@pytest.fixture(scope="module")
def data(package):
    p = package.problems["tiny_A_mhe"]
    return ground_data(np.random.default_rng(7), STEPS, package.spec.dt,
                       np.array(p.measurement_sigma), np.array(p.odometry_sigma))


def snapshot(solver) -> bytes:
    return bytes(solver._ffi.buffer(solver._ws, solver._fn("sizeof")()))


def mhe_steps(mhe, data, first, last, replace=None):
    """Samples first..last-1 (RTI); replace: {sample: y} measurements to use instead."""
    xs, ys, odo = data
    nu = mhe.nu
    for k in range(first, last):
        assert mhe.preparation() == mhe.status_codes.OK
        y = (replace or {}).get(k, ys[k])
        assert mhe.feedback(y, odo[k - 1][:nu], odo[k - 1][nu:]) == mhe.status_codes.OK
    return np.linalg.norm(mhe.x[:2] - xs[last - 1][:2])


def started_mhe(package, data, samples=15):
    mhe = package.mhe("A")
    assert mhe.start(data[1][0]) == mhe.status_codes.OK
    mhe_steps(mhe, data, 1, samples)
    return mhe


def ekf_steps(ekf, data, first, last, replace=None):
    xs, ys, odo = data
    for k in range(first, last):
        assert ekf.predict(odo[k - 1][:ekf.nu], odo[k - 1][ekf.nu:]) == ekf.status_codes.OK
        assert ekf.update((replace or {}).get(k, ys[k])) == ekf.status_codes.OK
    return np.linalg.norm(ekf.x[:2] - xs[last - 1][:2])


def started_ekf(package, data, samples=15):
    ekf = package.ekf("A")
    assert ekf.start(data[1][0]) == ekf.status_codes.OK
    ekf_steps(ekf, data, 1, samples)
    return ekf


BAD_RANGES = [(100.0, "OUT_OF_RANGE"), (1e300, "OUT_OF_RANGE"), (0.0, "OUT_OF_RANGE"),
              (-1.0, "OUT_OF_RANGE"), (np.nan, "NOT_FINITE"), (np.inf, "NOT_FINITE"),
              # below the sensor's floor (min_range, 0.01 m): the Jacobian of h breaks down
              (1e-310, "OUT_OF_RANGE"), (1e-8, "OUT_OF_RANGE"), (0.0099, "OUT_OF_RANGE")]


# ---- MHE ----

@pytest.mark.parametrize("bad,status", BAD_RANGES)
def test_mhe_refuses_a_bad_range_and_recovers(package, data, bad, status):
    """100 m glitch (diverged to 3e13 m), 1e300 (NOT_POSITIVE_DEFINITE forever), range <= 0
    (accepted)."""
    mhe = started_mhe(package, data)
    assert mhe.preparation() == mhe.status_codes.OK
    before = snapshot(mhe)
    y = data[1][15].copy()
    y[0] = bad
    assert mhe.feedback(y, data[2][14][:2], data[2][14][2:]) == getattr(mhe.status_codes, status)
    assert snapshot(mhe) == before
    xs, ys, odo = data
    assert mhe.feedback(ys[15], odo[14][:2], odo[14][2:]) == mhe.status_codes.OK
    assert mhe_steps(mhe, data, 16, 26) < SANE_M


def test_mhe_refuses_huge_odometry(package, data):
    """A speed of 1e300 was stored and poisoned the arrival cost ~20 samples later."""
    mhe = started_mhe(package, data)
    assert mhe.preparation() == mhe.status_codes.OK
    before = snapshot(mhe)
    u = data[2][14].copy()
    u[0] = 1e300
    assert mhe.feedback(data[1][15], u[:2], u[2:]) == mhe.status_codes.OUT_OF_RANGE
    u[0] = 10.0 * 0.6 + 0.01  # just past ODOMETRY_SPEED_FACTOR times the limit
    assert mhe.feedback(data[1][15], u[:2], u[2:]) == mhe.status_codes.OUT_OF_RANGE
    assert snapshot(mhe) == before
    assert mhe.feedback(data[1][15], data[2][14][:2], data[2][14][2:]) == mhe.status_codes.OK
    assert mhe_steps(mhe, data, 16, STEPS + 1) < SANE_M  # past a whole window (arrival cost)


def test_mhe_start_from_range_zero_is_refused(package, data):
    """It failed but stayed 'started', failing forever."""
    mhe = package.mhe("A")
    before = snapshot(mhe)
    assert mhe.start([0.0, 0.3]) == mhe.status_codes.OUT_OF_RANGE
    assert snapshot(mhe) == before
    assert mhe.preparation() == mhe.status_codes.NOT_STARTED
    assert mhe.start(data[1][0]) == mhe.status_codes.OK
    assert mhe_steps(mhe, data, 1, 20) < SANE_M


@pytest.mark.parametrize("tiny", [1e-310, 1e-100, 1e-8])
def test_a_start_below_the_range_floor_is_refused(package, data, tiny):
    """A start from a range of 1e-310 .. 1e-8 was taken: the EKF's updates failed for good
    afterwards, the MHE's covariance came out with a negative variance."""
    for solver in (package.mhe("A"), package.ekf("A")):
        before = snapshot(solver)
        assert solver.start([tiny, 0.3]) == solver.status_codes.OUT_OF_RANGE
        assert snapshot(solver) == before
        assert solver.start(data[1][0]) == solver.status_codes.OK
        assert np.all(np.diag(solver.P) > 0.0)


def test_mhe_at_its_heading_box_recovers(package, data):
    """A heading set at the box's edge (1e6 rad) froze the estimate: every feedback DIVERGED.
    Now the window that cannot take a valid measurement starts again from it."""
    mhe = started_mhe(package, data)
    s = mhe.status_codes
    assert mhe.set_heading(mhe.problem.state_box[2]) == s.OK
    xs, ys, odo = data
    statuses = []
    for k in range(15, 25):
        assert mhe.preparation() in (s.OK, s.DIVERGED)
        statuses.append(mhe.feedback(ys[k], odo[k - 1][:2], odo[k - 1][2:]))
    assert statuses == [s.OK] * 10
    assert mhe.reacquired >= 1
    assert np.linalg.norm(mhe.x[:2] - xs[24][:2]) < SANE_M


def test_mhe_heading_of_a_still_robot_turns_at_most_half_a_turn_a_sample(package):
    """A still robot (zero odometry) whose measurement jumps by 1.8 m: the heading is not
    observable, and the real-time iteration's full steps turned it by tens of radians a sample
    (17, 77, -26, 66 rad: 2030 rad through the station, whose NMPC then failed). The heading part
    of a step is shortened to half a turn, and the covariance says the heading is unknown."""
    mhe = package.mhe("A")
    s = mhe.status_codes
    assert mhe.start([3.457, 0.0]) == s.OK
    headings = [mhe.x[2]]
    for k in range(30):
        assert mhe.preparation() == s.OK
        y = None if k == 3 else [1.689, 0.286]
        assert mhe.feedback(y, [0.0, 0.0], [0.0, 0.0]) == s.OK
        headings.append(mhe.x[2])
    # half a turn of step, plus the prediction's turn (within the turn rate's box over dt)
    assert np.max(np.abs(np.diff(headings))) <= np.pi + 0.1
    assert np.all(np.isfinite(mhe.P)) and np.all(np.linalg.eigvalsh(mhe.P) > 0.0)
    assert np.sqrt(mhe.P[2, 2]) > 0.3  # honest: nothing measures it
    seen = np.array([1.689 * np.cos(0.286), 1.689 * np.sin(0.286)])
    assert np.linalg.norm(mhe.x[:2] - seen) < 0.3


def test_mhe_setters_refuse_nonsense(package, data):
    """The setters returned void and took NaN, inf, 0, negatives silently."""
    mhe = started_mhe(package, data)
    s = mhe.status_codes
    p = mhe.problem
    odo, meas = np.array(p.odometry_sigma), np.array(p.measurement_sigma)
    xbar, P0 = mhe.window()["xbar"], mhe.window()["P0"]
    before = snapshot(mhe)
    refused = [
        (mhe.set_noise(np.r_[0.0, odo[1:]], meas), s.BAD_ARGUMENT),
        (mhe.set_noise(odo, -meas), s.BAD_ARGUMENT),
        (mhe.set_noise(odo, np.r_[np.nan, meas[1:]]), s.NOT_FINITE),
        (mhe.set_weights(np.full(4, np.inf), np.ones(2)), s.NOT_FINITE),
        (mhe.set_weights(np.ones(4), np.zeros(2)), s.BAD_ARGUMENT),
        # a weight of 1e-61 (sigma 3e30) made every later arrival update diverge
        (mhe.set_weights(np.r_[1e-61, np.ones(3)], np.ones(2)), s.OUT_OF_RANGE),
        (mhe.set_noise(np.r_[1e9, odo[1:]], meas), s.OUT_OF_RANGE),
        (mhe.set_noise(odo, np.r_[meas[0], 1e-300]), s.OUT_OF_RANGE),
        (mhe.set_prior(xbar, -P0), s.NOT_POSITIVE_DEFINITE),
        (mhe.set_prior(xbar, np.full((3, 3), np.nan)), s.NOT_FINITE),
        (mhe.set_prior(xbar + [1e3, 0, 0], P0), s.OUT_OF_RANGE),
        (mhe.set_heading(np.nan), s.NOT_FINITE),
        (mhe.rotate_heading(np.inf), s.NOT_FINITE),
        (mhe.set_iterations(0), s.BAD_ARGUMENT),
        (mhe.set_iterations(p.max_iterations + 1), s.BAD_ARGUMENT),
        (mhe.iterate(2**31 - 1, 0.0), s.BAD_ARGUMENT),  # never returned
        (mhe.iterate(5, np.nan), s.BAD_ARGUMENT),
        (mhe.iterate(0, 1e-8), s.BAD_ARGUMENT),
    ]
    assert [got for got, _ in refused] == [want for _, want in refused]
    assert snapshot(mhe) == before
    assert mhe_steps(mhe, data, 15, 25) < SANE_M


def test_mhe_null_arguments_are_a_status(package, data):
    mhe = started_mhe(package, data)
    lib, ffi, pre, s = mhe._lib, mhe._ffi, mhe.prefix, mhe.status_codes
    meas = ffi.new("double[]", list(mhe.problem.measurement_sigma))
    before = snapshot(mhe)
    assert getattr(lib, f"{pre}_start")(mhe._ws, ffi.NULL) == s.NULL_ARGUMENT
    assert getattr(lib, f"{pre}_set_noise")(mhe._ws, ffi.NULL, meas) == s.NULL_ARGUMENT
    assert getattr(lib, f"{pre}_set_prior")(mhe._ws, ffi.NULL, ffi.NULL) == s.NULL_ARGUMENT
    assert getattr(lib, f"{pre}_preparation")(ffi.NULL) == s.NULL_ARGUMENT
    assert getattr(lib, f"{pre}_feedback")(ffi.NULL, ffi.NULL, ffi.NULL, ffi.NULL) \
        == s.NULL_ARGUMENT
    assert snapshot(mhe) == before


def test_mhe_gated_outlier_does_not_move_the_estimate(package, data):
    """A 5 m range instead of ~1.9 m moved the estimate by 0.14 m, 5 samples later 0.25 m."""
    clean, hit = started_mhe(package, data), started_mhe(package, data)
    y = data[1][15].copy()
    y[0] = 5.0
    mhe_steps(clean, data, 15, 16)
    mhe_steps(hit, data, 15, 16, replace={15: y})
    assert hit.gated == 1 and clean.gated == 0
    assert np.linalg.norm(hit.x[:2] - clean.x[:2]) < 0.01
    mhe_steps(clean, data, 16, 21)
    mhe_steps(hit, data, 16, 21)
    assert np.linalg.norm(hit.x[:2] - clean.x[:2]) < 0.01


def test_huber_beats_quadratic_on_an_outlier_inside_the_gate(package, quadratic_package, data):
    sigma = package.problems["tiny_A_mhe"].measurement_sigma[0]
    y = data[1][15].copy()
    y[0] += 6.0 * sigma  # about 4 standardised innovations: passes the gate (18.4)
    moved = {}
    for name, pkg in (("huber", package), ("quadratic", quadratic_package)):
        clean, hit = started_mhe(pkg, data), started_mhe(pkg, data)
        mhe_steps(clean, data, 15, 18)
        mhe_steps(hit, data, 15, 18, replace={15: y})
        assert hit.gated == 0
        moved[name] = np.linalg.norm(hit.x[:2] - clean.x[:2])
    assert moved["huber"] < 0.9 * moved["quadratic"]


def test_quadratic_loss_without_outliers_is_the_huber_one(package, quadratic_package, data):
    """Clean data within the threshold: the two losses give the same estimate."""
    a, b = started_mhe(package, data, 12), started_mhe(quadratic_package, data, 12)
    assert np.linalg.norm(a.x - b.x) < 1e-3


def test_mhe_missing_odometry_is_held(package, data):
    mhe = started_mhe(package, data)
    xs, ys, odo = data
    for k in range(15, 20):
        assert mhe.preparation() == mhe.status_codes.OK
        u = None if k % 2 else odo[k - 1][:2]
        xi = None if k == 16 else odo[k - 1][2:]
        assert mhe.feedback(ys[k], u, xi) == mhe.status_codes.OK
    assert mhe.held == 4  # u at 15, 17, 19; xi at 16
    assert np.linalg.norm(mhe.x[:2] - xs[19][:2]) < SANE_M


def test_mhe_failed_step_recovers_without_restart(package, data):
    """Weights that would blow the covariances up are refused (1e-300: a sigma of 1e150); the
    widest accepted (a sigma of the whole speed box) leave the arrival covariance capped at the
    state box: whatever the step returns, the next samples with sane weights succeed."""
    mhe = started_mhe(package, data)
    p = mhe.problem
    s = mhe.status_codes
    before = snapshot(mhe)
    assert mhe.set_weights(np.full(4, 1e-300), p.measurement_weight) == s.OUT_OF_RANGE
    assert snapshot(mhe) == before
    widest = 1.0 / np.array(p.speed_box) ** 2
    assert mhe.set_weights(widest, p.measurement_weight) == s.OK
    for _ in range(3):
        assert mhe.preparation() in (s.OK, s.DIVERGED)  # capped: never NOT_POSITIVE_DEFINITE
        assert np.all(np.diag(mhe.window()["P0"]) <= np.array(p.state_box) ** 2 * (1 + 1e-12))
        mhe.feedback(data[1][15], data[2][14][:2], data[2][14][2:])
    mhe.feedback(data[1][15], data[2][14][:2], data[2][14][2:])
    assert np.all(np.isfinite(mhe.x))
    assert mhe.set_weights(p.odometry_weight, p.measurement_weight) == mhe.status_codes.OK
    assert mhe_steps(mhe, data, 16, 26) < SANE_M


# ---- EKF ----

@pytest.mark.parametrize("bad,status", BAD_RANGES)
def test_ekf_refuses_a_bad_range_and_recovers(package, data, bad, status):
    """A range of 1e300 gave status 0, then 10/11 forever."""
    ekf = started_ekf(package, data)
    assert ekf.predict(data[2][14][:2], data[2][14][2:]) == ekf.status_codes.OK
    before = snapshot(ekf)
    y = data[1][15].copy()
    y[0] = bad
    assert ekf.update(y) == getattr(ekf.status_codes, status)
    assert snapshot(ekf) == before
    assert ekf.update(data[1][15]) == ekf.status_codes.OK
    assert ekf_steps(ekf, data, 16, 26) < SANE_M


def test_ekf_start_from_range_zero_is_refused(package, data):
    """It gave status 0 with x = 0, then every update failed."""
    ekf = package.ekf("A")
    before = snapshot(ekf)
    assert ekf.start([0.0, 0.3]) == ekf.status_codes.OUT_OF_RANGE
    assert snapshot(ekf) == before
    assert ekf.predict([0.1, 0.0], [0.1, 0.0]) == ekf.status_codes.NOT_STARTED
    assert ekf.start(data[1][0]) == ekf.status_codes.OK
    assert ekf_steps(ekf, data, 1, 25) < SANE_M


def test_ekf_setters_refuse_nonsense(package, data):
    """set_noise(0) made every update fail after ~10 samples."""
    ekf = started_ekf(package, data)
    s, p = ekf.status_codes, ekf.problem
    odo, meas = np.array(p.odometry_sigma), np.array(p.measurement_sigma)
    before = snapshot(ekf)
    assert ekf.set_noise(odo, np.zeros(2)) == s.BAD_ARGUMENT
    assert ekf.set_noise(np.r_[np.nan, odo[1:]], meas) == s.NOT_FINITE
    assert ekf.set_noise(np.r_[1e9, odo[1:]], meas) == s.OUT_OF_RANGE  # wider than any speed
    assert ekf.set_state(ekf.x, -np.eye(3)) == s.NOT_POSITIVE_DEFINITE
    assert ekf.set_state(ekf.x, np.array([[1, 2, 0], [0, 1, 0], [0, 0, 1.0]])) == s.BAD_ARGUMENT
    assert ekf.set_state([np.inf, 0, 0], np.eye(3)) == s.NOT_FINITE
    assert ekf.set_state([1e3, 0, 0], np.eye(3)) == s.OUT_OF_RANGE
    u = data[2][14].copy()
    u[1] = 1e300
    assert ekf.predict(u[:2], u[2:]) == s.OUT_OF_RANGE
    assert snapshot(ekf) == before
    lib, ffi = ekf._lib, ekf._ffi
    assert getattr(lib, f"{ekf.prefix}_set_noise")(ekf._ws, ffi.NULL, ffi.NULL) == s.NULL_ARGUMENT
    assert getattr(lib, f"{ekf.prefix}_predict")(ffi.NULL, ffi.NULL, ffi.NULL) == s.NULL_ARGUMENT
    assert snapshot(ekf) == before
    assert ekf_steps(ekf, data, 15, 25) < SANE_M


def test_ekf_gated_outlier_and_held_odometry(package, data):
    clean, hit = started_ekf(package, data), started_ekf(package, data)
    y = data[1][15].copy()
    y[0] = 5.0
    ekf_steps(clean, data, 15, 16)
    ekf_steps(hit, data, 15, 16, replace={15: y})
    assert hit.gated == 1
    assert np.linalg.norm(hit.x[:2] - clean.x[:2]) < 0.01
    assert hit.update(None) == hit.status_codes.OK
    assert hit.predict(None, None) == hit.status_codes.OK
    assert hit.held == 1
    assert hit.update(data[1][16]) == hit.status_codes.OK
    assert ekf_steps(hit, data, 17, 25) < SANE_M


@pytest.mark.parametrize("far", [60.0, 99.0])
def test_ekf_far_off_takes_the_measurement_again(package, data, far):
    """An estimate 60-100 m off: once the gate let the measurements through, the full-gain update
    left the box and every update failed (DIVERGED) for good. Now the filter starts again from
    the measurement."""
    ekf = package.ekf("A")
    s = ekf.status_codes
    assert ekf.set_state([far, 0.0, 0.0], 0.01 * np.eye(3)) == s.OK
    xs, ys, odo = data
    for k in range(1, 15):
        assert ekf.predict(odo[k - 1][:2], odo[k - 1][2:]) == s.OK
        assert ekf.update(ys[k]) == s.OK
    assert np.linalg.norm(ekf.x[:2] - xs[14][:2]) < SANE_M


def test_ekf_above_the_observer_takes_the_measurement_again(paper_sim_package):
    """An aerial robot straight above the observer (x = y = 0): its bearing has no Jacobian there
    and every update failed (NOT_POSITIVE_DEFINITE) for good."""
    ekf = paper_sim_package.ekf("R1")
    s = ekf.status_codes
    assert ekf.set_state([0.0, 0.0, 0.46, 0.0], 0.01 * np.eye(4)) == s.OK
    y = [2.0, 0.3, 0.2]
    for _ in range(5):
        assert ekf.predict([0.0] * 3, [0.0] * 3) == s.OK
        assert ekf.update(y) == s.OK
    assert ekf.reacquired == 1
    assert abs(np.linalg.norm(ekf.x[:3]) - y[0]) < 0.05  # where the measurement puts it


def test_ekf_state_nearer_than_the_range_floor_is_refused(package, data):
    """A state 1e-158 m from the observer (libFuzzer, 10-minute run): its update came back OK
    with a negative variance (a Jacobian of 1e158 in the Joseph form). Refused at set_state;
    a filter that gets there anyway starts again from the measurement."""
    ekf = started_ekf(package, data)
    s = ekf.status_codes
    before = snapshot(ekf)
    for near in ([0.0, 0.0, 0.0], [1e-158, 1e-158, 0.0], [0.005, 0.0, 0.0]):
        assert ekf.set_state(near, 0.01 * np.eye(3)) == s.OUT_OF_RANGE
    assert snapshot(ekf) == before
    assert ekf_steps(ekf, data, 15, 25) < SANE_M


def test_ekf_prediction_out_of_its_box_recovers_on_the_next_measurements(package, data):
    """A state at the box's edge with a tiny covariance, driven outward: the prediction is
    refused (DIVERGED, state kept) and the covariance reset, so the measurements bring the
    filter back instead of every later prediction failing."""
    ekf = package.ekf("A")
    s = ekf.status_codes
    edge = ekf.problem.state_box[0]
    assert ekf.set_state([edge, 0.0, 0.0], 1e-12 * np.eye(3)) == s.OK
    assert ekf.predict([0.5, 0.0], [0.0, 0.0]) == s.DIVERGED
    assert np.all(np.diag(ekf.P) > 1e-6)  # the initial covariance, not the tiny one
    xs, ys, odo = data
    statuses = []
    for k in range(1, 15):
        statuses.append(ekf.predict(odo[k - 1][:2], odo[k - 1][2:]))
        statuses.append(ekf.update(ys[k]))
    assert statuses[-6:] == [s.OK] * 6
    assert np.linalg.norm(ekf.x[:2] - xs[14][:2]) < 10 * SANE_M
