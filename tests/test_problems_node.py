"""The station node's IR (mrsgen.problems.node): where each robot's speeds sit in a Twist and
each team state in a pose, for teams of mixed kinds; the station's lost-robot numbers."""

import pytest
import yaml
from conftest import SMALL_GROUND, small_mixed

from mrsgen.problems.node import POSE_SLOT, TWIST_SLOT, node_problem
from mrsgen.problems.station import LOST_AFTER
from mrsgen.spec import parse_spec


def test_a_mixed_teams_speeds_and_states_find_their_slots():
    p = node_problem(parse_spec(yaml.safe_dump(small_mixed())))
    assert p.robots == ("A", "B", "C")
    # A ground vx wz, B ground vx vy wz, C aerial vx vz wz: linear x y z, angular z
    assert p.speed_slots == ((0, 5), (0, 1, 5), (0, 2, 5)) and p.nu == 3
    assert p.state_slots == (0, 1, 2, 5)   # the team's x y z phi
    assert p.observer_slots == (0, 5) and p.lost_after == LOST_AFTER
    assert TWIST_SLOT["wz"] == POSE_SLOT["phi"] == 5


def test_a_ground_team():
    p = node_problem(parse_spec(yaml.safe_dump(SMALL_GROUND)))
    assert p.state_slots == (0, 1, 5) and p.steps == 30 and p.dt == pytest.approx(0.1)
    assert p.default_estimate == "ekf" and 0 < p.window < 1
