"""Algorithm 1 as `mrsgen simulate` runs it: Problem S with an MHE per robot and the NMPC."""

import json

import numpy as np
import pytest
from conftest import EXAMPLES

from mrsgen.spec import load_spec
from mrsgen.study.closed_loop import run_closed_loop


@pytest.fixture(scope="module")
def problem_s_with_mhe(tmp_path_factory):
    """The shipped Problem S (noise case 2), the CLI's default seed, MHE in the loop."""
    out = tmp_path_factory.mktemp("problem_s")
    spec = load_spec(EXAMPLES / "paper_sim.yaml")
    result, plots = run_closed_loop(spec, "mhe", "nmpc", seed=0, out=out)
    return spec, result, plots, out


def test_no_failure_and_collision_free(problem_s_with_mhe):
    spec, r, _, _ = problem_s_with_mhe
    col = spec.controller.collision
    assert r["solver_failures"] == 0 and r["estimator_failures"] == 0
    # true distances, while the controller only knows the estimates (1 mm for linearisation)
    assert r["min_pair_distance_m"] >= 2 * col.robot_radius - 1e-3
    assert r["min_observer_distance_m"] >= col.robot_radius + col.observer_radius - 1e-3


def test_estimation_and_tracking_match_the_paper(problem_s_with_mhe):
    """Paper, Sec. 4.2: about 10 cm / 0.18 rad estimation, 12 cm / 0.16 rad tracking."""
    _, r, _, _ = problem_s_with_mhe
    for name, m in r["robots"].items():
        assert m["estimation_rmse_position_m"] <= 0.10, name
        assert m["estimation_rmse_heading_rad"] <= 0.18, name
        assert m["tracking_error_steady_m"] <= 0.12, name
        assert m["heading_error_steady_rad"] <= 0.16, name
    nees = [m["nees_within_95_fraction"] for m in r["robots"].values()]
    assert np.mean(nees) >= 0.9 and min(nees) >= 0.85


def test_results_json_and_figures(problem_s_with_mhe):
    spec, r, plots, out = problem_s_with_mhe
    saved = json.loads((out / "results.json").read_text())
    assert saved == json.loads(json.dumps(r))
    assert saved["steps"] == spec.steps and saved["estimator"] == "mhe"
    t = saved["timing_ms"]
    assert set(t["nmpc"]) >= {"avg", "max", "feedback_avg", "feedback_max"}
    assert set(t["total"]) >= {"avg", "max"}
    assert set(t["mhe"]) == {"R1", "R2", "R3"} and all(v["avg"] > 0 for v in t["mhe"].values())
    assert 0 < t["nmpc"]["feedback_avg"] <= t["nmpc"]["avg"] <= t["nmpc"]["max"]
    assert {p.name for p in plots} == {"paths.png", "tracking_errors.png", "controls.png",
                                       "distances.png", "estimation_errors.png", "nees.png"}


@pytest.mark.parametrize("example", ["paper_sim", "paper_sim_case2", "paper_experiment"])
def test_true_state_feedback_keeps_the_radii(example, tmp_path):
    """`mrsgen simulate SPEC --estimator truth`, RTI: no failure, the radii kept (1 mm for the
    linearisation), steady tracking under 5 cm; the pair constraint is active somewhere."""
    spec = load_spec(EXAMPLES / f"{example}.yaml")
    col = spec.controller.collision
    r, _ = run_closed_loop(spec, "truth", "nmpc", seed=0)
    assert r["solver_failures"] == 0 and r["constraint_relaxations"] == 0
    assert r["min_pair_distance_m"] >= 2 * col.robot_radius - 1e-3
    assert r["min_pair_distance_m"] <= 2 * col.robot_radius + 0.02  # avoidance happened
    assert r["min_observer_distance_m"] >= col.robot_radius + col.observer_radius - 1e-3
    for name, m in r["robots"].items():
        assert m["tracking_error_steady_m"] < 0.05, name
