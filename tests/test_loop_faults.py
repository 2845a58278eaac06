"""Fault injection (mrsgen/loop/faults.py): seeded, counted, of the documented sizes, and a
clean run when every probability is 0; the episodes (gaps, bursts) of the lengths, robots and
seeded starts they claim, in streams of their own; bad values refused."""

import numpy as np
import pytest
from conftest import write_spec

from mrsgen.loop.faults import (
    BIAS_BURST_M,
    COUNTED,
    OUTLIER_ANGLE_RAD,
    OUTLIER_RANGE_M,
    FaultError,
    FaultInjector,
    Faults,
    check_faults,
    gap_samples,
    startup_samples,
)
from mrsgen.model import team_models, wrap_angle
from mrsgen.spec import load_spec


def _models(tmp_path, small_spec_data):
    return team_models(load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data)))


def test_no_fault_changes_nothing(tmp_path, small_spec_data):
    models = _models(tmp_path, small_spec_data)
    injector = FaultInjector(Faults(), models, seed=3)
    y = np.array([[2.0, 0.3]])
    out, y_valid, odo_valid = injector.apply(y)
    assert np.array_equal(out, y) and y_valid.all() and odo_valid.all()
    assert injector.counts == {"outliers": 0, "dropouts": 0, "odometry_dropouts": 0}


def test_faults_are_seeded_counted_and_of_their_size(tmp_path, small_spec_data):
    models = _models(tmp_path, small_spec_data)
    faults = Faults(outliers=0.2, dropouts=0.1, odometry_dropouts=0.3)
    y = np.array([[2.0, 0.3]])
    runs = []
    for _ in range(2):
        injector = FaultInjector(faults, models, seed=(7, 1))
        runs.append([injector.apply(y) for _ in range(4000)])
    for a, b in zip(*runs, strict=True):  # the same seed gives the same faults
        assert all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))
    ys = np.array([r[0][0] for r in runs[0]])
    valid = np.array([r[1][0] for r in runs[0]])
    odo = np.array([r[2][0] for r in runs[0]])
    assert abs(np.mean(~valid) - 0.1) < 0.02 and abs(np.mean(~odo) - 0.3) < 0.03
    changed = np.any(ys != y[0], axis=1)
    assert abs(np.mean(changed) - 0.2) < 0.03
    range_err = np.abs(ys[:, 0] - 2.0)[ys[:, 0] != 2.0]
    angle_err = np.abs(wrap_angle(ys[:, 1] - 0.3))[ys[:, 1] != 0.3]
    assert range_err.min() >= OUTLIER_RANGE_M[0] and range_err.max() <= OUTLIER_RANGE_M[1]
    assert angle_err.min() >= OUTLIER_ANGLE_RAD[0] - 1e-12
    assert angle_err.max() <= OUTLIER_ANGLE_RAD[1] + 1e-12
    assert np.all(ys[:, 0] > 0)  # a range stays positive
    assert injector.counts["dropouts"] == int(np.sum(~valid))
    assert injector.counts["outliers"] == int(np.sum(changed & valid))


def _long_pair(tmp_path, data, duration: float = 20.0):
    """Two robots, long enough for episodes after the start-up (horizon 10: 21 samples)."""
    import copy

    second = copy.deepcopy(data["observed"][0])
    second.update(name="B", initial={"x": 2.0, "y": -1.0, "phi": 0.5})
    data["observed"].append(second)
    data["duration"] = duration
    spec = load_spec(write_spec(tmp_path / "pair.yaml", data))
    return spec, team_models(spec)


def _inject(faults, models, spec, seed, y=((2.0, 0.3), (3.0, -0.4))):
    injector = FaultInjector(faults, models, seed, spec)
    out = [injector.apply(np.array(y)) for _ in range(spec.steps + 1)]
    return injector, np.array([o[0] for o in out]), np.array([o[1] for o in out]), \
        np.array([o[2] for o in out])


def _runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """(first sample, length) of each run of True."""
    edges = np.diff(np.concatenate([[0], flags.astype(int), [0]]))
    return [(int(a), int(b - a)) for a, b in zip(np.flatnonzero(edges == 1),
                                                  np.flatnonzero(edges == -1), strict=True)]


def test_gaps_have_their_lengths_robot_and_seeded_start(tmp_path, small_spec_data):
    """--odometry-gap 1.0 and --measurement-gap 0.55 at dt 0.1: 10 and 6 (ceil) samples from
    the same seeded start after the start-up, ending before the last sample; the odometry of
    one robot, the measurements of all; records say so; the same seed, the same gaps."""
    spec, models = _long_pair(tmp_path, small_spec_data)
    first = startup_samples(spec)
    assert first == 21 and gap_samples(1.0, 0.1) == 10 and gap_samples(0.55, 0.1) == 6
    faults = Faults(odometry_gap=1.0, measurement_gap=0.55)
    starts, robots = set(), set()
    for seed in range(12):
        injector, y, y_valid, odo_valid = _inject(faults, models, spec, seed)
        (robot,) = {i for i in range(2) if not odo_valid[:, i].all()}
        assert odo_valid[:, 1 - robot].all()
        ((start, n),) = _runs(~odo_valid[:, robot])
        assert n == 10 and first <= start and start + n <= spec.steps
        assert _runs(~y_valid[:, 0]) == _runs(~y_valid[:, 1]) == [(start, 6)]
        assert np.all(y == [(2.0, 0.3), (3.0, -0.4)])   # nothing else touched
        rec = injector.records()
        assert rec["odometry_gap"] == {"robot": models[robot].name,
                                       "start_s": pytest.approx(start * 0.1), "samples": 10}
        assert rec["measurement_gap"] == {"robots": ["A", "B"],
                                          "start_s": pytest.approx(start * 0.1), "samples": 6}
        assert rec["bias_burst"] is None and injector.counts == dict.fromkeys(COUNTED, 0)
        again = _inject(faults, models, spec, seed)
        assert np.array_equal(again[3], odo_valid) and np.array_equal(again[2], y_valid)
        starts.add(start)
        robots.add(robot)
    assert len(starts) > 6 and robots == {0, 1}   # seeded: they move with the seed


def test_a_bias_burst_is_n_consecutive_ranges_off_by_one_amount(tmp_path, small_spec_data):
    """--bias-burst 7: one robot's range, 7 samples in a row, all off by the same seeded
    2-5 m, marked valid; the bearing and the other robot untouched. A negative bias that would
    make the first range shorter than its size is made positive (ranges of 2 m), kept where
    the range is long enough (ranges of 12 m)."""
    spec, models = _long_pair(tmp_path, small_spec_data)
    signs = {"short": set(), "long": set()}
    for seed in range(10):
        for case, r in (("short", 2.0), ("long", 12.0)):
            y0 = ((r, 0.3), (r + 1.0, -0.4))
            injector, y, y_valid, odo_valid = _inject(Faults(bias_burst=7), models, spec, seed,
                                                      y0)
            assert y_valid.all() and odo_valid.all()
            off = y - np.array(y0)
            assert np.all(off[..., 1] == 0.0)
            (robot,) = {i for i in range(2) if np.any(off[:, i, 0])}
            ((start, n),) = _runs(off[:, robot, 0] != 0)
            bias = off[start, robot, 0]
            assert n == 7 and start >= startup_samples(spec) and start + n <= spec.steps
            np.testing.assert_allclose(off[start:start + n, robot, 0], bias, rtol=0,
                                       atol=1e-12)
            assert BIAS_BURST_M[0] <= abs(bias) <= BIAS_BURST_M[1]
            assert injector.records()["bias_burst"] == {
                "robot": models[robot].name, "start_s": pytest.approx(start * 0.1),
                "samples": 7, "bias_m": pytest.approx(bias)}
            signs[case].add(np.sign(bias))
    assert signs == {"short": {1.0}, "long": {-1.0, 1.0}}


def test_episodes_do_not_move_the_random_faults(tmp_path, small_spec_data):
    """The episodes have streams of their own: with outliers and dropouts, adding a burst and
    gaps changes nothing of the random faults but the samples the episodes take."""
    spec, models = _long_pair(tmp_path, small_spec_data)
    random = Faults(outliers=0.2, dropouts=0.1)
    _, y_a, valid_a, _ = _inject(random, models, spec, 5)
    both = Faults(outliers=0.2, dropouts=0.1, bias_burst=4, measurement_gap=0.3)
    injector, y_b, valid_b, _ = _inject(both, models, spec, 5)
    burst, gap = injector.episodes["bias_burst"], injector.episodes["measurement_gap"]
    k = np.arange(spec.steps + 1)
    in_burst = (k >= burst.start) & (k < burst.start + 4)
    in_gap = (k >= gap.start) & (k < gap.start + 3)
    assert np.array_equal(y_a[~in_burst], y_b[~in_burst])
    assert np.array_equal(valid_a[~in_gap], valid_b[~in_gap]) and not valid_b[in_gap].any()


@pytest.mark.parametrize("values, option", [
    ({"odometry_gap": float("nan")}, "--odometry-gap"),
    ({"measurement_gap": -0.5}, "--measurement-gap"),
    ({"bias_burst": 2.5}, "--bias-burst"),
    ({"bias_burst": -1}, "--bias-burst"),
    ({"outliers": float("nan")}, "--outliers"),
])
def test_bad_values_are_refused(values, option):
    with pytest.raises(FaultError) as err:
        Faults(**values)
    assert err.value.option == option and "expected" in err.value.message


def test_an_episode_longer_than_the_run_after_its_start_up_is_refused(tmp_path,
                                                                     small_spec_data):
    """20 s at dt 0.1: 200 samples, the start-up 21: at most 179 samples (17.9 s)."""
    spec, models = _long_pair(tmp_path, small_spec_data)
    check_faults(Faults(odometry_gap=17.9, bias_burst=179), spec)
    for faults, option in ((Faults(odometry_gap=17.95), "--odometry-gap"),
                           (Faults(measurement_gap=18.0), "--measurement-gap"),
                           (Faults(bias_burst=180), "--bias-burst")):
        with pytest.raises(FaultError) as err:
            FaultInjector(faults, models, 0, spec)
        assert err.value.option == option and "expected at most" in err.value.message
    with pytest.raises(ValueError):
        FaultInjector(Faults(odometry_gap=1.0), models, 0)   # episodes need the spec


def test_a_run_shorter_than_the_start_up_takes_no_episode(tmp_path, small_spec_data):
    """... and runs with the random faults (no episode asked, none checked)."""
    small_spec_data["duration"] = 2.0   # 20 samples, the start-up 21
    spec = load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data))
    check_faults(Faults(outliers=0.1), spec)
    with pytest.raises(FaultError):
        check_faults(Faults(bias_burst=1), spec)
