"""The station process's policy on what the network brings: data filed by sample, late data
counted and not used, missing data told to the C station, lost robots."""

import numpy as np
import pytest
import yaml
from conftest import SMALL_GROUND

pytest.importorskip("cyclonedds")

from mrsgen.field import topics  # noqa: E402
from mrsgen.field.station import (  # noqa: E402
    XI,
    Inbox,
    LostWatch,
    U,
    Y,
    expected_keys,
    lost_speed_sigmas,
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
    assert box.heard("b") == 1 and box.heard("a") == 1 and box.newest["b"] == (1, "b1")
    assert box.ages["a"] == pytest.approx([0.01, 0.03])
    box.put("a", 0.3, "a3")
    assert box.take(2) == {"a": None, "b": None} and box.take(3)["a"] == "a3"


def test_a_robot_not_heard_for_the_timeout_is_lost_then_found():
    watch = LostWatch(["A", "B"], timeout=0.5)
    assert watch.update(0.4, {"A": 0.4, "B": 0.0}) == ([], [])
    assert watch.update(0.5, {"A": 0.5, "B": 0.0}) == (["B"], [])
    assert watch.lost == {"A": False, "B": True}
    assert watch.update(0.6, {"A": 0.6, "B": 0.0}) == ([], [])
    assert watch.update(0.7, {"A": 0.7, "B": 0.7}) == ([], ["B"])
    assert watch.events == [{"robot": "B", "lost_at_s": 0.5, "last_heard_s": 0.0},
                            {"robot": "B", "found_at_s": 0.7}]


def test_what_a_sample_waits_for():
    lost = {"A": False, "B": True}
    assert expected_keys(0, ["A", "B"], lost) == [Y + "A"]
    assert expected_keys(3, ["A", "B"], lost) == [Y + "A", U + "A", XI]


def test_the_inputs_of_a_sample(pair):
    spec, models = pair
    lost = {"A": False, "B": False}
    data = {Y + "A": rb(0.5, 2.0, 0.1), Y + "B": None, U + "A": odo(0.5, [0.3, 0.1]),
            U + "B": odo(0.5, [0.2, -0.1]), XI: odo(0.5, [0.05, 0.01])}
    y, y_valid, u, xi, valid = station_inputs(5, data, models, lost)
    assert y[0] == pytest.approx([2.0, 0.1]) and list(y_valid) == [True, False]
    assert u == pytest.approx(np.array([[0.3, 0.1], [0.2, -0.1]]))
    assert xi == pytest.approx(np.array([[0.05, 0.01]] * 2)) and valid.all()
    # a robot's own odometry missing: its row is held (invalid)
    y, y_valid, u, xi, valid = station_inputs(5, {**data, U + "B": None}, models, lost)
    assert list(valid) == [True, False]
    # the observer's missing: the newest that came serves
    newest = odo(0.3, [0.04, 0.0])
    _, _, _, xi, valid = station_inputs(5, {**data, XI: None}, models, lost, newest)
    assert xi[0] == pytest.approx([0.04, 0.0]) and valid.all()
    _, _, _, _, valid = station_inputs(5, {**data, XI: None}, models, lost, None)
    assert not valid.any()
    # a lost robot stands still, moved only by the observer's planned speeds
    lost = {"A": False, "B": True}
    _, _, u, xi, valid = station_inputs(5, data, models, lost, None, np.array([0.1, 0.0]))
    assert u[1] == pytest.approx([0.0, 0.0]) and xi[1] == pytest.approx([0.1, 0.0])
    assert xi[0] == pytest.approx([0.05, 0.01]) and valid.all()
    # the first sample: no odometry yet
    y, y_valid, u, xi, valid = station_inputs(0, {Y + "A": rb(0, 1, 0)}, models, lost)
    assert not u.any() and not xi.any() and valid.all() and list(y_valid) == [True, False]


def test_a_lost_robot_is_assumed_to_stand_still_with_its_whole_speed_range(pair):
    spec, _ = pair
    assert lost_speed_sigmas(spec.observed[0]) == pytest.approx([0.3, 0.35])
