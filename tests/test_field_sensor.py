"""The sensor process's parts: a robot's measurement from its true pose, the observer's mean
speeds over a sample."""

import numpy as np
import pytest
import yaml
from conftest import SMALL_GROUND

pytest.importorskip("cyclonedds")

from mrsgen.field import topics  # noqa: E402
from mrsgen.field.sensor import mean_observer_speeds, measurement  # noqa: E402
from mrsgen.loop.sensors import RobotSensors  # noqa: E402
from mrsgen.model import team_models  # noqa: E402
from mrsgen.spec import parse_spec  # noqa: E402


def test_the_measurement_of_a_true_pose():
    spec = parse_spec(yaml.safe_dump(SMALL_GROUND))
    model = team_models(spec)[0]
    sensor = RobotSensors(spec, model, np.random.default_rng(0))
    truth = topics.odometry(2.5, "observer", "A/base_link", model.speeds, [0.0, 0.0],
                            pose=(3.0, 4.0, 0.0, 1.0))
    ys = [measurement(sensor, model, truth) for _ in range(2000)]
    assert all(topics.seconds(m.header.stamp) == pytest.approx(2.5) for m in ys)
    assert ys[0].header.frame_id == topics.OBSERVER
    r = np.array([m.range for m in ys])
    b = np.array([m.bearing for m in ys])
    assert r.mean() == pytest.approx(5.0, abs=3e-3) and r.std() == pytest.approx(0.02, rel=0.1)
    assert b.mean() == pytest.approx(np.arctan2(4.0, 3.0), abs=3e-3)
    assert all(m.elevation == 0.0 for m in ys)  # ground robots: no elevation


def test_the_observer_mean_speeds_over_a_sample():
    data = {**SMALL_GROUND, "observer": {**SMALL_GROUND["observer"],
                                         "speeds": {"vx": "0.1 + 0.2*t", "wz": "sin(t)"}}}
    model = team_models(parse_spec(yaml.safe_dump(data)))[0]
    mean = mean_observer_speeds(model, 1.0, 1.1)
    exact_wz = (np.cos(1.0) - np.cos(1.1)) / 0.1
    assert mean == pytest.approx([0.1 + 0.2 * 1.05, exact_wz], abs=1e-7)
    assert mean_observer_speeds(model, 1.0, 1.0) == pytest.approx([0.3, np.sin(1.0)])
