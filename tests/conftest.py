"""Shared fixtures: small specs, the shipped examples, a package built once per session."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
#: test files whose processes keep real time (a team over DDS, deadlines): `make test` runs
#: them alone after the others, which run on every core
TIMED = ("test_field_",)


def pytest_collection_modifyitems(items):
    for item in items:
        if item.path.name.startswith(TIMED):
            item.add_marker(pytest.mark.timed)

SMALL_GROUND = {
    "name": "tiny",
    "dt": 0.1,
    "duration": 3.0,
    "observer": {"kind": "ground", "holonomic": False, "speeds": {"vx": 0.1, "wz": 0.05}},
    "observed": [{
        "name": "A",
        "kind": "ground",
        "holonomic": False,
        "initial": {"x": 1.0, "y": 1.5, "phi": 0.0},
        "reference": {"x": "2 + sin(0.2*t)", "y": "cos(0.2*t)"},
        "limits": {"vx": [-0.25, 0.6], "wz": [-0.7, 0.7]},
    }],
    "sensors": {"range_sigma": 0.02, "bearing_sigma": 0.02,
                "odometry_sigma": {"vx": 0.01, "wz": 0.05},
                "observer_odometry_sigma": {"vx": 0.01, "wz": 0.05}},
    "estimator": {"kind": "ekf", "horizon": 10},
    "controller": {"horizon": 10, "Q": [10, 10, 0.1], "R": [25, 25], "terminal_scale": 5,
                   "collision": {"robot_radius": 0.3, "observer_radius": 0.2}},
}


def small_mixed() -> dict:
    """Our own mixed team: a ground nonholonomic robot A, a ground holonomic B (its own R) and
    a low-flying aerial C, paths crossing; team-wide weights by name."""
    import copy

    data = copy.deepcopy(SMALL_GROUND)
    data.update(name="trio", duration=8.0)
    data["observed"] += [
        {"name": "B", "kind": "ground", "holonomic": True,
         "initial": {"x": 2.5, "y": -1.0, "phi": 3.0},
         "reference": {"x": "2 + sin(0.2*t + 2)", "y": "-0.3 + cos(0.2*t + 2)"},
         "limits": {"vx": [-0.5, 0.5], "vy": [-0.4, 0.4], "wz": [-0.7, 0.7]},
         "R": [20, 30, 25]},
        {"name": "C", "kind": "aerial", "holonomic": False,
         "initial": {"x": 2.0, "y": 0.8, "z": 0.0, "phi": 1.0},
         "reference": {"x": "2 + sin(0.2*t + 4)", "y": "cos(0.2*t + 4)", "z": "0.2"},
         "limits": {"vx": [-0.25, 0.6], "vz": [-0.3, 0.3], "wz": [-0.7, 0.7]}},
    ]
    data["sensors"].update(elevation_sigma=0.02,
                           odometry_sigma={"vx": 0.01, "vy": 0.01, "vz": 0.01, "wz": 0.05})
    data["estimator"] = {"kind": "mhe", "horizon": 8, "heading_hypotheses": 4}
    data["controller"].update(Q={"x": 10, "y": 10, "z": 10, "phi": 0.1},
                              R={"vx": 25, "vy": 25, "vz": 25, "wz": 25})
    return data


def write_spec(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture
def small_spec_data() -> dict:
    import copy

    return copy.deepcopy(SMALL_GROUND)


@pytest.fixture(scope="session")
def paper_sim_package():
    from mrsgen.runtime import build

    return build(EXAMPLES / "paper_sim.yaml")
