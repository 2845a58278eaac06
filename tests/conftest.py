"""Shared fixtures: small specs, the shipped examples, a package built once per session."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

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
