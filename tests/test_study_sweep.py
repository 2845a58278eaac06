"""bench --sweep: the points, the fit, the generated team (crossing paths, one hypothesis), the
CSV / PNG / JSON a user gets, and one-line errors."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import yaml
from click.testing import CliRunner
from conftest import EXAMPLES

from mrsgen.cli import main
from mrsgen.spec import parse_spec
from mrsgen.study import sweep


def test_points_vary_one_parameter_at_a_time():
    points = sweep.sweep_points({"robots": [1, 3, 5], "horizon": [10, 20]}, 20)
    assert points == [(1, 20), (3, 20), (5, 20), (3, 10)]


def test_fit_recovers_a_power_law():
    m = np.array([3, 5, 8, 12, 20])
    assert sweep.fit_exponent(m, 0.02 * m ** 1.7) == pytest.approx(1.7)
    assert sweep.fit_exponent([3], [1.0]) is None


@pytest.mark.parametrize("text", ["robots", "robots=", "speed=1,2", "robots=1,x", "horizon=0"])
def test_a_bad_sweep_is_refused(text):
    with pytest.raises(ValueError, match="--sweep"):
        sweep.parse_sweeps((text,))


def test_generated_team_paths_cross_and_the_spec_is_valid():
    data = sweep.generated_team(6, 15)
    spec = parse_spec(yaml.safe_dump(data), "generated")
    assert len(spec.observed) == 6 and spec.controller.horizon == 15
    centres = []
    for robot in data["observed"]:
        ref = robot["reference"]
        centres.append((float(ref["x"].split(" + ")[0]), float(ref["y"].split(" + ")[0])))
    gap = math.dist(centres[0], centres[1])
    assert gap < 2 * sweep.CIRCLE_RADIUS_M  # neighbours' circles intersect


def test_team_from_spec_copies_robots_apart():
    data = yaml.safe_load((EXAMPLES / "paper_sim.yaml").read_text())
    team = sweep.team_from_spec(data, 5, 12)
    names = [r["name"] for r in team["observed"]]
    assert names == ["R1", "R2", "R3", "R1_1", "R2_1"]
    assert team["observed"][3]["initial"]["y"] == pytest.approx(
        data["observed"][0]["initial"]["y"] + sweep.COPY_OFFSET_M)
    spec = parse_spec(yaml.safe_dump(team), "copied")
    assert spec.controller.horizon == 12 and spec.duration <= sweep.DURATION_S


def test_cli_sweep_writes_csv_png_and_json(tmp_path, monkeypatch):
    monkeypatch.setattr(sweep, "DURATION_S", 1.0)  # ten samples a point
    out = tmp_path / "sw"
    result = CliRunner().invoke(main, ["bench", "--sweep", "robots=1,2", "--sweep",
                                       "horizon=4,6", "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert set(report) == {"points", "exponent_robots", "exponent_horizon"}
    assert [(p["robots"], p["horizon"]) for p in report["points"]] == [
        (1, 20), (2, 20), (3, 4), (3, 6)]
    for p in report["points"]:
        assert p["failures"] == 0 and 0 < p["median_ms"] <= p["p99_ms"] <= p["max_ms"]
        assert p["workspace_bytes"] > 0
    # the fits: in M only from M = 3 (none here), in N over the points at M = 3 (two: exact)
    (_, _, n4, n6) = (p["median_ms"] for p in report["points"])
    assert report["exponent_robots"] is None
    assert report["exponent_horizon"] == pytest.approx(math.log(n6 / n4) / math.log(6 / 4))
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == list(sweep.COLUMNS) and len(rows) == 4
    assert (out / "sweep.png").stat().st_size > 1000


def test_cli_sweep_error_is_one_line(tmp_path):
    result = CliRunner().invoke(main, ["bench", "--sweep", "speed=3"])
    assert result.exit_code == 2
    assert "--sweep" in result.output and "Traceback" not in result.output
