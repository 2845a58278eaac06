"""The Monte-Carlo study of Problem M on a short run: outputs, determinism, MHE beats the EKF."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import yaml
from conftest import EXAMPLES, write_spec

SUMMARY_KEYS = {"position_rmse_avg", "heading_rmse_avg", "position_rmse_final",
                "heading_rmse_final", "position_steps_to_1_5x_final",
                "heading_steps_to_1_5x_final", "heading_success", "position_rmse",
                "heading_rmse", "failures", "nees_avg"}


@pytest.fixture(scope="module")
def short_spec(tmp_path_factory):
    data = yaml.safe_load((EXAMPLES / "mhe_vs_ekf.yaml").read_text())
    data["duration"] = 8.0
    return write_spec(tmp_path_factory.mktemp("spec") / "mhe_vs_ekf_short.yaml", data)


@pytest.fixture(scope="module")
def study(short_spec, tmp_path_factory):
    from mrsgen.study.compare import compare

    out = tmp_path_factory.mktemp("compare")
    return compare(short_spec, runs=3, workers=2, seed=7, out_dir=out, progress=False), out


def test_outputs_have_the_expected_keys(study):
    report, out = study
    for name in ("compare.json", "compare.csv", "compare.png"):
        assert (out / name).stat().st_size > 0
    saved = json.loads((out / "compare.json").read_text())
    assert saved["cases"] == report["cases"]
    assert {"spec", "runs", "robots", "seed", "dt", "steps", "cases", "elapsed_s"} <= set(saved)
    assert len(report["cases"]) == 3
    for case in report["cases"]:
        assert case["trajectories"] == 9
        for name in ("mhe", "ekf", "mhe_converged"):
            assert SUMMARY_KEYS <= set(case[name])
            assert len(case[name]["position_rmse"]) == report["steps"] + 1
            assert case[name]["failures"] == 0
    with open(out / "compare.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert set(rows[0]) == {"case", "estimator", "step", "t", "position_rmse", "heading_rmse"}
    assert len(rows) == 3 * 3 * (report["steps"] + 1)
    assert open(out / "compare.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_mhe_beats_the_ekf(study):
    report, _ = study
    for case in report["cases"]:
        assert case["mhe"]["position_rmse_avg"] < case["ekf"]["position_rmse_avg"]
        assert case["mhe"]["heading_rmse_avg"] < case["ekf"]["heading_rmse_avg"]
    for case in report["cases"][:2]:
        assert case["mhe"]["heading_success"] >= 0.85


def test_the_gap_to_the_converged_mhe_is_reported_and_small(study):
    """Per case the MHE's distance to the converged MHE on the same data, as the ratio of their
    average RMSEs: in compare.json and the table, and within 10 % (position) and 20 % (heading)
    either way (a converged reference worse than the real-time MHE is a broken reference: its
    restarts once turned the single window they meant to copy)."""
    from mrsgen.study.tables import compare_table

    report, out = study
    saved = json.loads((out / "compare.json").read_text())
    table = compare_table(saved)
    for case in saved["cases"]:
        g, mhe, ref = case["gap_to_converged"], case["mhe"], case["mhe_converged"]
        assert g["position_rmse_avg"] == pytest.approx(
            mhe["position_rmse_avg"] / ref["position_rmse_avg"] - 1.0)
        assert abs(g["position_rmse_avg"]) <= 0.10, case["case"]
        assert abs(g["heading_rmse_avg"]) <= 0.20, case["case"]
        assert f"case {case['case']}: MHE - converged MHE: position" in table
        assert f"{case['case']:<6}CONV" in table


def test_the_converged_reference_iterates_and_the_budget_spares_a_settled_robot(short_spec):
    """Work counts on case 1's data: the converged station iterates beyond the real-time step on
    most samples; the budget's at most its cap a sample and, its window settled, on hardly any
    (a settled robot costs what the real-time iteration costs); neither while the hypotheses
    are solved side by side."""
    from mrsgen.runtime import build
    from mrsgen.spec import load_spec
    from mrsgen.study import compare as cmp
    from mrsgen.study.compare import converged_spec

    spec = load_spec(short_spec)
    sigma = cmp._case_sigmas(spec)[0]
    budget = spec.model_copy(update={"name": "budget_short", "estimator":
                                     spec.estimator.model_copy(update={"iterations": "budget"})})
    models = cmp.team_models(spec)
    rng = np.random.default_rng(3)
    x0 = cmp.initial_team_state(spec)
    trajectories = [cmp.open_loop(spec, m, x0[i], rng, sigma) for i, m in enumerate(models)]
    inputs = cmp.station_inputs(trajectories, cmp.FaultInjector(cmp.Faults(), models, (0, 0, 0),
                                                                spec))
    counts = {}
    for name, s in (("converged", converged_spec(spec)), ("budget", budget)):
        package = build(s)
        cap = package.problems[f"{s.name}_R1_estimator"].sample_iterations
        station = package.station(estimate="mhe")
        for i, m in enumerate(models):
            station.set_noise(i, package.problems[f"{s.name}_{m.name}_mhe"].odometry_sigma, sigma)
        per_sample = []
        for y, y_valid, u_odo, xi_odo, odo_valid in inputs:
            before = station.sample_iterations(0)
            station.estimate(y, y_valid, u_odo, xi_odo, odometry_valid=odo_valid)
            station.prepare()
            per_sample.append(station.sample_iterations(0) - before)
        counts[name] = (np.array(per_sample), cap)
    keep = spec.estimator.horizon + 1        # hypotheses side by side until then
    conv, _ = counts["converged"]
    spent, cap = counts["budget"]
    assert 1 < cap <= 20 and not spent[:keep].any() and not conv[:keep].any()
    assert np.count_nonzero(conv[keep:]) > 0.5 * conv[keep:].size
    assert spent.max() <= cap - 1
    assert spent.sum() < conv.sum()
    assert np.count_nonzero(spent[keep:]) <= 0.05 * spent[keep:].size


def test_same_seed_same_numbers(short_spec, study, tmp_path):
    from mrsgen.study.compare import compare

    report, _ = study
    again = compare(short_spec, runs=3, workers=1, seed=7, out_dir=tmp_path, progress=False)
    assert again["cases"] == report["cases"]
    other = compare(short_spec, runs=1, workers=1, seed=8, out_dir=tmp_path, progress=False)
    assert other["cases"][0]["mhe"]["position_rmse"] != report["cases"][0]["mhe"]["position_rmse"]


def test_settle_steps_and_summary():
    from mrsgen.study.compare import settle_steps, summarise

    rmse = np.concatenate([np.linspace(1.0, 0.1, 10), np.full(30, 0.1)])
    k = settle_steps(rmse)
    assert rmse[k] <= 0.15 and rmse[k - 1] > 0.15
    e_head = np.zeros((2, 101))
    e_head[1, 70] = 0.3  # one trajectory leaves the 0.2 rad band after 5 s
    s = summarise(np.zeros((2, 101)), e_head, 0.1)
    assert s["heading_success"] == 0.5


def test_compare_command_prints_the_table(tmp_path):
    from click.testing import CliRunner

    from mrsgen.cli import main

    path = tmp_path / "m.yaml"
    path.write_text((EXAMPLES / "mhe_vs_ekf.yaml").read_text().replace("duration: 20.0",
                                                                        "duration: 4.0"))
    out = tmp_path / "cmp"
    result = CliRunner().invoke(main, ["compare", str(path), "--runs", "1", "--workers", "1",
                                       "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "pos RMSE" in result.output and "MHE" in result.output and "EKF" in result.output
    for name in ("compare.json", "compare.csv", "compare.png"):
        assert (out / name).exists() and f"results: {out / name}" in result.output


def test_full_study_of_problem_m(tmp_path):
    """The shipped study as `mrsgen compare examples/mhe_vs_ekf.yaml` runs it (15 runs x 3
    robots per case, headings drawn uniformly, neither estimator told them): paper Fig. 2."""
    from mrsgen.study.compare import compare

    report = compare(EXAMPLES / "mhe_vs_ekf.yaml", runs=15, workers=2, seed=0,
                     out_dir=tmp_path, progress=False)
    assert [c["trajectories"] for c in report["cases"]] == [45, 45, 45]
    for case in report["cases"]:
        mhe, ekf = case["mhe"], case["ekf"]
        assert mhe["position_rmse_avg"] < ekf["position_rmse_avg"], case["case"]
        assert mhe["heading_rmse_avg"] < 0.7 * ekf["heading_rmse_avg"], case["case"]
    for case in report["cases"][:2]:  # noise cases 1 and 2
        assert case["mhe"]["heading_success"] >= 0.9, case["case"]
        steps = "position_steps_to_1_5x_final"
        assert case["mhe"][steps] < case["ekf"][steps], case["case"]


def test_compare_injects_the_episodes_and_lists_them(tmp_path):
    """`compare --odometry-gap --bias-burst` on a tiny team: compare.json lists the options
    and, per case, each run's episodes (both estimators got the same data)."""
    from click.testing import CliRunner
    from conftest import SMALL_GROUND

    from mrsgen.cli import main

    data = {**SMALL_GROUND, "duration": 4.0}   # 40 samples, the start-up 21
    path = write_spec(tmp_path / "tiny.yaml", data)
    out = tmp_path / "cmp"
    result = CliRunner().invoke(main, ["compare", str(path), "--runs", "2", "--workers", "1",
                                       "--out", str(out), "--odometry-gap", "0.5",
                                       "--bias-burst", "4"])
    assert result.exit_code == 0, result.output
    report = json.loads((out / "compare.json").read_text())
    assert report["faults"]["odometry_gap"] == 0.5 and report["faults"]["bias_burst"] == 4
    (case,) = report["cases"]
    assert [g["run"] for g in case["faults"]["odometry_gap"]] == [0, 1]
    assert all(g["samples"] == 5 and g["robot"] == "A" for g in case["faults"]["odometry_gap"])
    assert [b["samples"] for b in case["faults"]["bias_burst"]] == [4, 4]
    assert case["faults"]["measurement_gap"] == [] and case["faults"]["outliers"] == 0
