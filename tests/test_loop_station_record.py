"""The station's per-sample record (mrsgen/loop/station_record.py), which simulate and the field
station share: what it reads after a step and after the prepare, on a station made by hand, and
in simulate the plan of each sample as its feedback left it (before the prepare's shift)."""

from __future__ import annotations

import numpy as np
from conftest import write_spec

from mrsgen.loop import StationRecord, data_counts, plans_by_robot, simulate
from mrsgen.runtime import build
from mrsgen.spec import load_spec

PREPARED = 7   # the NMPC's status the hand-made station's prepare leaves


class Nmpc:
    def __init__(self):
        self.states = np.zeros((3, 4))


class FakeStation:
    """Two robots of two states, N = 2; every status and time says when it was read."""

    def __init__(self):
        self.nmpc, self.prepared = Nmpc(), 0
        self.control_status, self.control_time, self.nmpc_preparation_time = 0, 0.5, 0.25
        self.step_time, self.prepare_time = 1.0, 2.0

    def estimates(self):
        return np.full((2, 2), 7.0), np.full((2, 2, 2), 0.1)

    def estimator_status(self, i):
        return 10 * self.prepared + i

    def estimator_time(self, i):
        return 0.01 * (i + 1)

    def prepare(self):
        self.prepared += 1
        self.nmpc.states = self.nmpc.states + 1.0   # the shift: the recorded plan is before it
        self.control_status = PREPARED

    def data_counts(self, i):
        return (i, 2 * i, 3 * i)


def test_a_sample_is_read_after_its_step_and_after_its_prepare():
    station, record = FakeStation(), StationRecord(1, 2, 2, 3, 2)
    record.stepped(0, station, np.ones((2, 3)))
    assert record.estimator_status[0].tolist() == [0, 1]       # after the step
    record.prepare(0, station)
    assert station.prepared == 1 and record.estimator_status[0].tolist() == [10, 11]
    assert record.controller_status[0] == PREPARED and np.all(record.plans[0] == 0.0)
    assert record.timing_s["total"][0] == 3.0 and record.timing_s["feedback"][0] == 0.5
    assert record.timing_s["estimator"][0].tolist() == [0.01, 0.02]
    assert np.all(record.x_est[0] == 7.0) and np.all(record.u[0] == 1.0)
    record.stepped(1, station, None, x_true=np.full((2, 2), 3.0))   # the last: only estimated
    assert np.all(record.x_est[1] == 3.0) and np.all(record.P_est[1] == 0.0)
    station.prepared = 0
    record.prepare(0, station, estimated=False)
    assert record.timing_s["estimator"][0].tolist() == [0.0, 0.0]
    assert data_counts(station, ["A", "B"]) == {"gated": {"A": 0, "B": 1},
                                                "held": {"A": 0, "B": 2},
                                                "reacquired": {"A": 0, "B": 3}}


def test_plans_by_robot_splits_the_team_state():
    plans = np.arange(2 * 3 * 4, dtype=float).reshape(2, 3, 4)    # 2 samples, N = 2, M = 2
    split = plans_by_robot(plans, 2)
    assert split.shape == (2, 2, 3, 2)
    assert split[1, 1, 2].tolist() == plans[1, 2, 2:].tolist()


def test_simulate_records_each_plan_from_its_sample(tmp_path, small_spec_data):
    """With the true states the plan's stage 0 is the state the sample was given."""
    small_spec_data["duration"] = 1.0
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    log = simulate(spec, build(spec), estimator="truth", seed=0)
    assert log.plans.shape == (spec.steps, 1, spec.controller.horizon + 1, 3)
    np.testing.assert_allclose(log.plans[:, :, 0], log.x_true[:-1], atol=1e-12)
    assert np.all(log.timing_s["estimator"] == 0.0) and np.all(log.timing_s["total"] > 0)
