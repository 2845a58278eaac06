"""The validation campaign (`mrsgen simulate --seeds N --headings K`) on tiny specs: its files
and keys, the start headings, the summary's arithmetic, the same numbers for any number of
workers, and the refusal of bad counts."""

from __future__ import annotations

import copy
import csv
import json
import math

import numpy as np
import pytest
import yaml
from click.testing import CliRunner
from conftest import SMALL_GROUND, write_spec

from mrsgen.cli import main
from mrsgen.study import campaign as campaign_module
from mrsgen.study.campaign import RUN_KEYS, campaign, start_headings, summarise

SUMMARY_KEYS = {"runs", "tracking_over_0_12", "worst_tracking_m", "min_pair_distance_m",
                "min_observer_distance_m", "solver_failures", "max_sample_ms",
                "capped_samples", "longest_capped_run", "lost_robots"}
TIMING = {"max_sample_ms"}


@pytest.fixture(scope="module")
def pair_spec(tmp_path_factory):
    """Two ground robots, 2 s: a pair distance exists and a run takes a few ms."""
    data = copy.deepcopy(SMALL_GROUND)
    data["duration"] = 2.0
    second = copy.deepcopy(data["observed"][0])
    second.update(name="B", initial={"x": 1.2, "y": -1.5, "phi": 0.0},
                  reference={"x": "2 + sin(0.2*t)", "y": "-1.5 + cos(0.2*t)"})
    data["observed"].append(second)
    return write_spec(tmp_path_factory.mktemp("spec") / "pair.yaml", data)


@pytest.fixture(scope="module")
def two_ways(pair_spec, tmp_path_factory):
    """The same 2 seeds x 2 headings campaign in this process and in 2 workers."""
    out = {}
    for workers in (1, 2):
        d = tmp_path_factory.mktemp(f"w{workers}")
        out[workers] = (campaign(pair_spec, 2, headings=2, workers=workers, estimator="ekf",
                                 out_dir=d, progress=False), d)
    return out


def test_start_headings_are_evenly_spaced_up_to_pi():
    k8 = start_headings(8)
    assert np.allclose(k8, [-3 * math.pi / 4 + j * math.pi / 4 for j in range(8)])
    assert start_headings(2) == pytest.approx([0.0, math.pi])
    assert start_headings(1) == pytest.approx([math.pi])


def test_files_keys_and_counts(two_ways):
    report, out = two_ways[2]
    saved = json.loads((out / "campaign.json").read_text())
    assert saved["runs"] == report["runs"] and saved["summary"] == report["summary"]
    assert len(saved["runs"]) == 4 and saved["summary"]["runs"] == 4
    assert SUMMARY_KEYS <= set(saved["summary"])
    for run in saved["runs"]:
        assert set(RUN_KEYS) <= set(run)
        assert run["min_pair_distance_m"] > 0 and run["solver_failures"] == 0
        assert run["capped_samples"] == 0 and run["lost_robots"] == 0
    assert [r["seed"] for r in saved["runs"]] == [0, 0, 1, 1]
    assert [r["heading"] for r in saved["runs"]] == pytest.approx([0.0, math.pi] * 2)
    assert saved["estimator"] == "ekf" and saved["headings"] == 2 and saved["seeds"] == 2
    with open(out / "campaign.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 and list(rows[0]) == list(saved["runs"][0])
    assert float(rows[1]["worst_tracking_m"]) == pytest.approx(
        saved["runs"][1]["worst_tracking_m"])
    assert (out / "campaign.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_seeds_give_the_same_numbers_with_any_number_of_workers(two_ways):
    (one, _), (two, _) = two_ways[1], two_ways[2]
    assert one["workers"] == 1 and two["workers"] == 2
    strip = [{k: v for k, v in r.items() if k not in TIMING} for r in one["runs"]]
    assert strip == [{k: v for k, v in r.items() if k not in TIMING} for r in two["runs"]]
    assert ({k: v for k, v in one["summary"].items() if k not in TIMING}
            == {k: v for k, v in two["summary"].items() if k not in TIMING})


def test_the_summary_is_computed_from_the_runs(two_ways):
    report, _ = two_ways[2]
    assert report["summary"] == summarise(report["runs"])


def test_the_summary_sums_capped_samples_keeps_the_longest_run_and_counts_lost_runs():
    base = {"worst_tracking_m": 0.05, "min_pair_distance_m": 0.5, "min_observer_distance_m": 1.0,
            "solver_failures": 0, "max_sample_ms": 0.3}
    runs = [{**base, "capped_samples": 3, "longest_capped_run": 2, "lost_robots": 0},
            {**base, "capped_samples": 7, "longest_capped_run": 5, "lost_robots": 2},
            {**base, "capped_samples": 0, "longest_capped_run": 0, "lost_robots": 1}]
    s = summarise(runs)
    assert (s["capped_samples"], s["longest_capped_run"], s["lost_robots"]) == (10, 5, 2)


def test_headings_replace_only_the_start_heading(pair_spec, tmp_path, monkeypatch):
    logs = []
    real = campaign_module.simulate

    def recording(*args, **kwargs):
        logs.append(real(*args, **kwargs))
        return logs[-1]

    monkeypatch.setattr(campaign_module, "simulate", recording)
    report = campaign(pair_spec, 1, headings=2, workers=1, estimator="truth",
                      out_dir=tmp_path, progress=False)
    assert [r["heading"] for r in report["runs"]] == pytest.approx([0.0, math.pi])
    assert [log.estimator for log in logs] == ["truth", "truth"]
    for log, heading in zip(logs, (0.0, math.pi), strict=True):
        start = log.x_true[0]
        assert np.allclose(start[:, 2], heading)                  # phi of every robot
        assert np.allclose(start[:, :2], [[1.0, 1.5], [1.2, -1.5]])  # spec positions kept


def run(seed, heading, tracking, pair, observer, failures, ms):
    return {"seed": seed, "heading": heading, "worst_tracking_m": tracking,
            "min_pair_distance_m": pair, "min_observer_distance_m": observer,
            "solver_failures": failures, "max_sample_ms": ms, "estimator_failures": 1,
            "constraint_relaxations": 2}


def test_summary_arithmetic_on_hand_made_runs():
    runs = [run(0, None, 0.05, 0.61, 1.2, 0, 0.3), run(1, None, 0.12, 0.45, 0.9, 2, 1.5),
            run(2, None, 0.2, 0.7, 0.8, 1, 0.4), run(3, None, 0.13, 0.5, 1.0, 0, 0.2)]
    s = summarise(runs)
    assert s["runs"] == 4
    assert s["tracking_over_0_12"] == 2          # 0.12 itself is not over
    assert s["worst_tracking_m"] == 0.2
    assert s["min_pair_distance_m"] == 0.45 and s["min_observer_distance_m"] == 0.8
    assert s["solver_failures"] == 3 and s["max_sample_ms"] == 1.5
    assert s["estimator_failures"] == 4 and s["constraint_relaxations"] == 8
    # one robot: no pair distance
    alone = summarise([run(0, 0.0, 0.01, None, 1.0, 0, 0.1)])
    assert alone["min_pair_distance_m"] is None and alone["tracking_over_0_12"] == 0
    # a broken run is not hidden by the others
    broken = summarise([run(0, None, float("nan"), 0.5, 1.0, 0, 0.1), *runs])
    assert broken["tracking_over_0_12"] == 3 and math.isnan(broken["worst_tracking_m"])
    assert summarise([])["runs"] == 0


def test_cli_campaign_writes_its_files_and_a_summary_line(pair_spec, tmp_path):
    out = tmp_path / "camp"
    result = CliRunner().invoke(main, ["simulate", str(pair_spec), "--headings", "2",
                                       "--estimator", "truth", "--workers", "1",
                                       "--out", str(out)])
    assert result.exit_code == 0, result.output
    line = result.stdout.splitlines()[0]           # the progress bar is on stderr
    summary = json.loads(line)
    assert SUMMARY_KEYS <= set(summary) and summary["runs"] == 2   # --headings alone: 1 seed
    for name in ("campaign.json", "campaign.csv", "campaign.png"):
        assert (out / name).stat().st_size > 0 and str(out / name) in result.output
    data = json.loads((out / "campaign.json").read_text())
    assert data["estimator"] == "truth" and data["summary"] == {
        k: v for k, v in summary.items() if k not in ("spec", "estimator")}
    assert not (out / "results.json").exists()


def test_cli_campaign_without_headings_logs_null_headings(pair_spec, tmp_path):
    out = tmp_path / "camp"
    result = CliRunner().invoke(main, ["simulate", str(pair_spec), "--seeds", "2",
                                       "--estimator", "truth", "--controller", "reference",
                                       "--workers", "1", "--out", str(out)])
    assert result.exit_code == 0, result.output
    data = json.loads((out / "campaign.json").read_text())
    assert [(r["seed"], r["heading"]) for r in data["runs"]] == [(0, None), (1, None)]
    assert data["controller"] == "reference"


@pytest.mark.parametrize("option", ["--seeds", "--headings", "--workers"])
def test_cli_refuses_counts_below_one(pair_spec, tmp_path, option):
    out = tmp_path / "camp"
    args = ["simulate", str(pair_spec), "--out", str(out), option, "0"]
    if option != "--seeds":
        args += ["--seeds", "1"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2
    errors = [x for x in result.output.splitlines() if x.startswith("Error:")]
    assert len(errors) == 1 and option in errors[0] and "0" in errors[0]
    assert not out.exists()


def test_cli_refuses_a_seed_with_a_campaign(pair_spec, tmp_path):
    result = CliRunner().invoke(main, ["simulate", str(pair_spec), "--seeds", "2", "--seed",
                                       "3", "--out", str(tmp_path / "camp")])
    assert result.exit_code == 2 and "--seed" in result.output
    assert not (tmp_path / "camp").exists()


def test_a_campaign_runs_the_faults_and_lists_them(pair_spec, tmp_path):
    """--odometry-gap and --bias-burst in a campaign: the report lists the options, each run
    its episodes (a seed's headings get the same ones), the CSV holds them as JSON; no fault:
    every run's faults are {}."""
    from mrsgen.loop.faults import Faults

    data = yaml.safe_load(pair_spec.read_text())
    data["duration"] = 3.5   # 35 samples, the start-up 21
    spec = write_spec(tmp_path / "pair.yaml", data)
    faults = Faults(odometry_gap=0.4, bias_burst=3)
    report = campaign(spec, 2, headings=2, workers=1, estimator="ekf", out_dir=tmp_path / "c",
                      progress=False, faults=faults)
    assert report["faults"] == faults.options()
    episodes = [r["faults"] for r in report["runs"]]
    assert all(set(e) == {"odometry_gap", "bias_burst"} for e in episodes)
    assert all(e["odometry_gap"]["samples"] == 4 and e["bias_burst"]["samples"] == 3
               for e in episodes)
    assert episodes[0] == episodes[1] and episodes[2] == episodes[3]   # by seed, not heading
    with open(tmp_path / "c" / "campaign.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [json.loads(r["faults"]) for r in rows] == episodes
    clean = campaign(spec, 1, workers=1, estimator="ekf", out_dir=tmp_path / "d",
                     progress=False)
    assert clean["runs"][0]["faults"] == {} and clean["faults"] == Faults().options()
