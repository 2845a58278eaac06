"""Algorithm 1 with the EKF and the reference speeds; the results.json figures."""

import numpy as np
from conftest import write_spec

from mrsgen.closed_loop import run_closed_loop
from mrsgen.metrics import results, settle_time
from mrsgen.model import team_models
from mrsgen.runtime import build
from mrsgen.sim import EkfEstimator, ReferenceSpeeds, simulate
from mrsgen.spec import load_spec


def run(spec, seed):
    package = build(spec)
    return simulate(spec, lambda m: EkfEstimator(package.ekf(m.name)),
                    ReferenceSpeeds(team_models(spec)), seed=seed, estimator_name="ekf")


def test_ekf_run_is_seeded_and_accurate(tmp_path, small_spec_data):
    small_spec_data["duration"] = 20.0
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    a, b, c = run(spec, 1), run(spec, 1), run(spec, 2)
    np.testing.assert_array_equal(a.x_est, b.x_est)
    assert not np.array_equal(a.x_est, c.x_est)
    r = results(a)["robots"]["A"]
    # 2 cm range noise at ~2 m: the position error is a few cm, well under the 0.1 m prior
    assert r["estimation_rmse_position_m"] < 0.06
    assert r["estimation_rmse_heading_rad"] < 0.3
    # an EKF is somewhat over-confident in heading (linearisation); NEES mostly in bound
    assert 0.6 <= r["nees_within_95_fraction"] <= 1.0
    # the robot follows its reference speeds in open loop: it moves, and the truth is logged
    assert np.linalg.norm(a.x_true[-1, 0, :2] - a.x_true[0, 0, :2]) > 0.5


def test_results_json_and_plots(tmp_path, small_spec_data):
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    result, plots = run_closed_loop(spec, "ekf", "reference", seed=0, out=tmp_path / "out")
    assert (tmp_path / "out" / "results.json").exists()
    assert {p.name for p in plots} >= {"paths.png", "tracking_errors.png", "controls.png",
                                       "distances.png", "estimation_errors.png", "nees.png"}
    assert all(p.stat().st_size > 10_000 for p in plots)
    assert result["spec"] == "tiny" and result["steps"] == spec.steps and result["dt"] == 0.1
    robot = result["robots"]["A"]
    for key in ("estimation_rmse_position_m", "estimation_rmse_heading_rad",
                "estimation_settle_s", "tracking_error_steady_m", "nees_within_95_fraction"):
        assert np.isfinite(robot[key]), key
    assert result["timing_ms"]["estimator"]["A"]["max"] > 0


def test_settle_time_finds_when_the_error_stays_small():
    t = np.arange(200) * 0.1
    err = np.where(t < 6.0, 1.0, 0.01)
    assert 6.0 <= settle_time(err, t, 0.1) <= 8.1
