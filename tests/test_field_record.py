"""A field run's record: the links' counts merged from both ends, the lost robots' episodes."""

import numpy as np
import pytest
import yaml
from conftest import SMALL_GROUND

from mrsgen.field.record import link_counts, lost_robots
from mrsgen.loop import Log
from mrsgen.spec import parse_spec


def test_link_counts_from_sender_and_receiver():
    parts = {
        "station": {"links": {"A/cmd_vel": {"sent": 10, "dropped": 1, "late": 2},
                              "A/odom": {"received": 8, "late": 1, "ages_s": [0.01, 0.03]}}},
        "robot A": {"links": {"A/odom": {"sent": 11, "dropped": 2, "late": 0},
                              "A/cmd_vel": {"received": 7, "ignored_silent": 2}}},
    }
    links = link_counts(parts)
    assert links["A/cmd_vel"] == {"sent": 10, "dropped": 1, "received": 7, "late": 2,
                                  "ignored_silent": 2, "lost": 3}
    odom = links["A/odom"]
    assert (odom["sent"], odom["dropped"], odom["received"], odom["late"], odom["lost"]) == \
        (11, 2, 8, 1, 3)
    assert odom["age_ms"]["max"] == pytest.approx(30.0)


def test_a_lost_episode_and_how_close_the_others_came():
    data = dict(SMALL_GROUND)
    data["observed"] = [SMALL_GROUND["observed"][0],
                        {**SMALL_GROUND["observed"][0], "name": "B"}]
    spec = parse_spec(yaml.safe_dump(data))
    t = np.arange(spec.steps + 1) * spec.dt
    x = np.zeros((t.size, 2, 3))
    x[:, 0, 0] = 1.0 + 0.1 * t  # A passes B, which stands at (2, 0.5) from sample 10 on
    x[:, 1] = [2.0, 0.5, 0.0]
    log = Log(spec, "ekf", "nmpc", "field", t, x_true=x, x_est=x.copy(),
              P_est=np.zeros((t.size, 2, 3, 3)), x_ref=x.copy(), u=np.zeros((t.size - 1, 2, 2)))
    station = {"lost_events": [{"robot": "B", "lost_at_s": 1.0, "last_heard_s": 0.5,
                                "last_known": [2.0, 0.6, 0.0]}]}
    episode = lost_robots(spec, station, log)["B"][0]
    assert episode["found_at_s"] is None and episode["last_known"] == [2.0, 0.6, 0.0]
    assert episode["others_min_distance_m"] == pytest.approx(np.hypot(2.0 - 1.3, 0.5))
    assert episode["others_min_distance_to_last_known_m"] == pytest.approx(np.hypot(0.7, 0.6))
