"""Fault injection (mrsgen/loop/faults.py): seeded, counted, of the documented sizes, and a
clean run when every probability is 0."""

import numpy as np
from conftest import write_spec

from mrsgen.loop.faults import OUTLIER_ANGLE_RAD, OUTLIER_RANGE_M, FaultInjector, Faults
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
