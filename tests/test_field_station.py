"""The Python station process's network side: data filed by sample, late data counted and not
used, what a sample waits for, the C station's inputs, its lost robots read as events (the
policy itself is the C's: tests/test_runtime_station_lost.py)."""

import numpy as np
import pytest
import yaml
from conftest import SMALL_GROUND

pytest.importorskip("cyclonedds")

from mrsgen.field import topics  # noqa: E402
from mrsgen.field.station import (  # noqa: E402
    XI,
    Inbox,
    LostEvents,
    U,
    Y,
    expected_keys,
    station_inputs,
)
from mrsgen.model import team_models  # noqa: E402
from mrsgen.spec import parse_spec  # noqa: E402


@pytest.fixture
def pair():
    data = dict(SMALL_GROUND)
    second = {**SMALL_GROUND["observed"][0], "name": "B",
              "initial": {"x": 2.0, "y": -1.5, "phi": 0.0}}
    data["observed"] = [SMALL_GROUND["observed"][0], second]
    spec = parse_spec(yaml.safe_dump(data))
    return spec, team_models(spec)


def rb(t, r, b):
    return topics.RangeBearing(header=topics.header(t, "observer"), range=r, bearing=b)


def odo(t, values):
    return topics.odometry(t, "x/odom", "x/base_link", ("vx", "wz"), values)


def test_the_inbox_files_by_sample_and_counts_what_is_late():
    box = Inbox(0.1, ["a", "b"])
    box.put("a", 0.0, "a0", now=0.01)
    box.put("a", 0.1, "a1", now=0.13)
    box.put("b", 0.1000001, "b1")
    assert box.has("a", 0) and box.has("b", 1) and not box.has("b", 0)
    assert box.take(0) == {"a": "a0", "b": None}
    box.put("b", 0.0, "b0 late")
    assert box.late == {"a": 0, "b": 1} and box.received == {"a": 2, "b": 2}
    assert box.take(1) == {"a": "a1", "b": "b1"}
    assert box.ages["a"] == pytest.approx([0.01, 0.03])
    box.put("a", 0.3, "a3")
    assert box.take(2) == {"a": None, "b": None} and box.take(3)["a"] == "a3"


class FakeStation:
    def __init__(self):
        self.states = [{"lost": False, "last_heard_s": 0.0, "changed_at_s": 0.0, "episodes": 0}]

    def lost(self, i):
        return self.states[i]


def test_the_c_stations_lost_robots_are_read_as_events():
    station, events = FakeStation(), LostEvents(["A"])
    events.update(station, [[1.0, 2.0, 0.0]])
    assert events.events == [] and events.lost == [False]
    station.states[0] = {"lost": True, "last_heard_s": 0.4, "changed_at_s": 0.9, "episodes": 1}
    events.update(station, [[1.0, 2.0, 0.5]])
    events.update(station, [[1.5, 2.0, 0.5]])
    station.states[0] = {"lost": False, "last_heard_s": 1.2, "changed_at_s": 1.2, "episodes": 1}
    events.update(station, [[1.0, 2.0, 0.0]])
    assert events.events == [
        {"robot": "A", "lost_at_s": 0.9, "last_heard_s": 0.4, "last_known": [1.0, 2.0, 0.5]},
        {"robot": "A", "found_at_s": 1.2}]


def test_what_a_sample_waits_for():
    lost = [False, True]
    assert expected_keys(0, ["A", "B"], lost) == [Y + "A"]
    assert expected_keys(3, ["A", "B"], lost) == [Y + "A", U + "A", XI]


def test_the_inputs_of_a_sample(pair):
    spec, models = pair
    data = {Y + "A": rb(0.5, 2.0, 0.1), Y + "B": None, U + "A": odo(0.5, [0.3, 0.1]),
            U + "B": odo(0.5, [0.2, -0.1]), XI: odo(0.5, [0.05, 0.01])}
    y, y_valid, u, valid = station_inputs(data, models)
    assert y[0] == pytest.approx([2.0, 0.1]) and list(y_valid) == [True, False]
    assert u == pytest.approx(np.array([[0.3, 0.1], [0.2, -0.1]])) and valid.all()
    # a robot's own odometry missing: its row is held (invalid)
    y, y_valid, u, valid = station_inputs({**data, U + "B": None}, models)
    assert list(valid) == [True, False] and not u[1].any()
