"""The station's lost-robot policy and stale-data rule (c_runtime/mrs_station_lost.inc) through
its public calls: a robot unheard for LOST_AFTER samples is lost (its estimator told it stands
still, with a widened speed noise: the margins kept from it grow), found when heard again; late
messages count as heard; the newest observer odometry stands in for a missing one."""

import numpy as np
import pytest
from test_runtime_station import duo  # noqa: F401  (the fixture)

from mrsgen.loop import simulate
from mrsgen.problems.station import LOST_AFTER, lost_speed_sigmas


@pytest.fixture(scope="module")
def inputs(duo):  # noqa: F811
    spec, package = duo
    return simulate(spec, package, estimator="mhe", seed=3).inputs


def run(station, inputs, steps, silent=(), xi=True, heard_late=None):
    """Steps 0..steps-1 with robot B silent at the samples in `silent` (no measurement, no
    odometry); returns the row distances after each prepare."""
    dt = 0.1
    rows = []
    for k in range(steps):
        gone = k in silent
        valid = [True, not gone]
        if heard_late is not None and k in heard_late:
            station.heard(1, (k - 1) * dt)   # a late message of B, stamped a sample ago
        xo = inputs["xi_odometry"][k][0] if xi else None   # one odometer: row 0 for all
        if not xi:
            station.observer_odometry(k * dt, inputs["xi_odometry"][k][0])
        station.step(k * dt, inputs["y"][k], valid, inputs["u_odometry"][k], xo,
                     odometry_valid=valid)
        station.prepare()
        rows.append(station.row_distances.copy())
    return np.array(rows)


def test_a_robot_unheard_for_the_timeout_is_lost_then_found(duo, inputs):  # noqa: F811
    spec, package = duo
    station = package.station(estimate="mhe")
    silent = range(20, 40)
    for k in range(20):
        run_from(station, inputs, k, silent)
    assert station.lost(1) == {"lost": False, "last_heard_s": pytest.approx(1.9),
                               "changed_at_s": 0.0, "episodes": 0}
    _, P0 = station.estimates()
    for k in range(20, 20 + LOST_AFTER - 1):
        run_from(station, inputs, k, silent)
        assert not station.lost(1)["lost"], k
    run_from(station, inputs, 19 + LOST_AFTER, silent)
    state = station.lost(1)
    assert state["lost"] and state["changed_at_s"] == pytest.approx(1.9 + LOST_AFTER * 0.1)
    assert state["last_heard_s"] == pytest.approx(1.9) and state["episodes"] == 1
    for k in range(20 + LOST_AFTER, 40):
        rows = run_from(station, inputs, k, silent)
    _, P = station.estimates()
    assert P[1, 0, 0] > 20 * P0[1, 0, 0]   # standing still with the whole speed range
    col = spec.controller.collision
    # the pair row keeps the lost robot's whole uncertainty (beyond max_margin: held still)
    assert rows[0] > 2 * col.robot_radius + col.max_margin and station.held_still(1)
    assert station.estimator_failures == 0
    run_from(station, inputs, 40, silent)   # heard again
    state = station.lost(1)
    assert not state["lost"] and state["changed_at_s"] == pytest.approx(4.0)
    for k in range(41, 50):
        run_from(station, inputs, k, silent)
    _, P2 = station.estimates()
    assert P2[1, 0, 0] < 0.2 * P[1, 0, 0]   # its own noise again, measured again
    assert not station.lost(0)["lost"] and station.lost(0)["episodes"] == 0


def run_from(station, inputs, k, silent):
    gone = k in silent
    valid = [True, not gone]
    station.step(k * 0.1, inputs["y"][k], valid, inputs["u_odometry"][k],
                 inputs["xi_odometry"][k], odometry_valid=valid)
    station.prepare()
    return station.row_distances.copy()


def test_late_messages_count_as_heard_and_the_policy_can_be_switched_off(duo, inputs):  # noqa: F811
    _, package = duo
    station = package.station(estimate="mhe")
    run(station, inputs, 30, silent=range(10, 30), heard_late=range(11, 30))
    assert not station.lost(1)["lost"] and station.lost(1)["last_heard_s"] == pytest.approx(2.8)
    off = package.station(estimate="mhe")
    off.set_lost_after(0)
    run(off, inputs, 30, silent=range(5, 30))
    assert off.lost(1) == {"lost": False, "last_heard_s": pytest.approx(0.4),
                           "changed_at_s": 0.0, "episodes": 0}


def test_the_newest_observer_odometry_stands_in(duo, inputs):  # noqa: F811
    """xi_odometry None: the rows are the newest observer odometry told; bit for bit the same
    as given in the step (one odometer: every robot's row the same)."""
    _, package = duo
    given, told = package.station(estimate="mhe"), package.station(estimate="mhe")
    run(given, inputs, 15)
    run(told, inputs, 15, xi=False)
    assert np.array_equal(given.estimates()[0], told.estimates()[0])
    assert np.array_equal(given.estimates()[1], told.estimates()[1])
    # an older one is ignored; without any, the odometry is missing (held)
    told.observer_odometry(0.5, [9.0, 9.0])
    none = package.station(estimate="mhe")
    none.step(0.0, inputs["y"][0], None, inputs["u_odometry"][0], None)
    none.prepare()
    none.step(0.1, inputs["y"][1], None, inputs["u_odometry"][1], None)
    assert none.data_counts(0)[1] == 1 and none.data_counts(1)[1] == 1


def test_bad_calls_are_refused_with_nothing_changed(duo):  # noqa: F811
    _, package = duo
    codes = package.status
    station = package.station(estimate="mhe")
    snapshot = bytes(station._ffi.buffer(station._memory))
    null = station._ffi.NULL
    assert station._call("heard", 2, 0.0) == codes.BAD_ARGUMENT
    assert station._call("heard", -1, 0.0) == codes.BAD_ARGUMENT
    assert station._call("heard", 0, float("nan")) == codes.NOT_FINITE
    assert station._call("set_lost_after", -1) == codes.BAD_ARGUMENT
    assert station._call("observer_odometry", 0.0, null) == codes.NULL_ARGUMENT
    bad = station._ffi.new("double[]", [0.1, float("inf")])
    assert station._call("observer_odometry", 0.0, bad) == codes.NOT_FINITE
    assert station._call("lost", 5, null, null, null, null) == codes.BAD_ARGUMENT
    assert bytes(station._ffi.buffer(station._memory)) == snapshot
    fn = package.lib.duo_station_heard
    assert fn(null, 0, 0.0) == codes.NULL_ARGUMENT


def test_the_lost_noise_is_half_the_limits(duo):  # noqa: F811
    spec, _ = duo
    assert lost_speed_sigmas(spec.observed[0]) == pytest.approx((0.3, 0.35))
