"""A robot's body in team time: the kinematics integrated between events, commands held, the
watchdog, the odometry's mean speeds."""

import numpy as np
import pytest
import yaml
from conftest import SMALL_GROUND

from mrsgen.field.robot import DeadReckoning, RobotBody, flow_function
from mrsgen.loop.plant import plant_step_function
from mrsgen.model import team_models
from mrsgen.spec import parse_spec


def model_of(observer_speeds):
    data = {**SMALL_GROUND, "observer": {**SMALL_GROUND["observer"], "speeds": observer_speeds}}
    return team_models(parse_spec(yaml.safe_dump(data)))[0]


@pytest.fixture
def still():
    return model_of({"vx": 0.0, "wz": 0.0})


def body(model, x0=(1.0, 0.0, 0.0), timeout=0.5):
    return RobotBody(model, x0, [-0.25, -0.7], [0.6, 0.7], timeout)


def test_the_flow_is_the_exact_plant_over_a_sample():
    m = model_of({"vx": 0.1, "wz": 0.05})
    x0, u = np.array([1.0, 1.5, 0.3]), np.array([0.4, -0.2])
    flow = np.array(flow_function(m)(x0, u, 0.0, m.dt)).ravel()
    exact = np.array(plant_step_function(m, "exact")(x0, u, [0.1, 0.05])).ravel()
    assert flow == pytest.approx(exact, abs=1e-12)


def test_the_observer_speeds_vary_within_an_interval():
    m = model_of({"vx": "0.2*sin(t)", "wz": "0.1*cos(t)"})
    x0, u = np.array([1.0, 1.5, 0.3]), np.array([0.4, -0.2])
    coarse = np.array(flow_function(m)(x0, u, 2.0, 0.1)).ravel()
    fine = x0
    for j in range(20):
        fine = np.array(flow_function(m, 10)(fine, u, 2.0 + j * 0.005, 0.005)).ravel()
    assert coarse == pytest.approx(fine, abs=1e-10)


def test_a_command_is_held_and_the_watchdog_stops_the_robot(still):
    b = body(still)
    b.advance(1.0)
    assert b.x == pytest.approx([1.0, 0.0, 0.0])  # no command yet: at rest
    assert b.command(1.0, [0.3, 0.0])
    b.advance(1.3)
    assert b.x == pytest.approx([1.09, 0.0, 0.0])
    b.advance(3.0)  # the watchdog stops it 0.5 s after its last command
    assert b.x == pytest.approx([1.15, 0.0, 0.0]) and b.watchdog_stops == 1
    assert not np.any(b.u)
    assert b.command(3.0, [0.3, 0.0])
    b.advance(3.2)
    assert b.x == pytest.approx([1.21, 0.0, 0.0]) and b.watchdog_stops == 1


def test_commands_are_clipped_to_the_limits_and_bad_ones_ignored(still):
    b = body(still)
    assert b.command(0.0, [2.0, -3.0])
    assert b.u == pytest.approx([0.6, -0.7])
    assert not b.command(0.1, [np.nan, 0.0]) and not b.command(0.1, [1.0])
    assert b.u == pytest.approx([0.6, -0.7])


def test_the_odometry_is_the_mean_speed_of_the_sample(still):
    b = body(still, timeout=10.0)
    b.command(0.0, [0.2, 0.1])
    b.command(0.03, [0.4, 0.1])
    b.advance(0.1)
    assert b.mean_speeds() == pytest.approx([0.2 * 0.3 + 0.4 * 0.7, 0.1])
    b.advance(0.2)
    assert b.mean_speeds() == pytest.approx([0.4, 0.1])


def test_dead_reckoning():
    d = DeadReckoning(("vx", "wz"))
    d.add([1.0, 0.0], 1.0)
    assert d.add([0.0, np.pi / 2], 1.0) == pytest.approx((1.0, 0.0, 0.0, np.pi / 2))
    assert d.add([1.0, 0.0], 2.0) == pytest.approx((1.0, 2.0, 0.0, np.pi / 2))
