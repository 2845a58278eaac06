"""Algorithm 1 in simulation (mrsgen/loop): seeded, the station fed the sensors, what it was
given recorded; the EKF with the reference speeds, the results.json figures."""

import numpy as np
from conftest import EXAMPLES, write_spec

from mrsgen.loop import simulate
from mrsgen.loop.sensors import TeamSensors
from mrsgen.model import team_models
from mrsgen.runtime import build
from mrsgen.spec import load_spec
from mrsgen.study.closed_loop import run_closed_loop
from mrsgen.study.metrics import results, settle_time


def run(spec, seed, **options):
    return simulate(spec, build(spec), estimator="ekf", controller="reference", seed=seed,
                    **options)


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


def test_the_station_gets_what_the_sensors_report(tmp_path, small_spec_data):
    """Reference speeds without feedback: the commands are the reference speeds, the recorded
    measurements are the truth's plus noise of the spec's size, the odometry the commands'."""
    small_spec_data["observed"].append({**small_spec_data["observed"][0], "name": "B",
                                        "initial": {"x": 2.0, "y": -1.0, "phi": 0.5}})
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    log = run(spec, 3)
    models = team_models(spec)
    for k in range(0, spec.steps, 7):
        ref = np.array([np.asarray(m.reference(log.t[k])[1]).ravel() for m in models])
        np.testing.assert_allclose(log.u[k], ref, rtol=0, atol=1e-12)
    y = log.inputs["y"]
    r_true = np.linalg.norm(log.x_true[..., :2], axis=-1)
    range_sigma = spec.sensors.range_sigma
    assert abs(np.std(y[..., 0] - r_true) - range_sigma) < 0.3 * range_sigma
    odo = log.inputs["u_odometry"][1:] - log.u
    sigma = spec.sensors.odometry_sigma["vx"]
    assert abs(np.std(odo[..., 0]) - sigma) < 0.3 * sigma
    assert np.all(log.inputs["u_odometry"][0] == 0.0)  # the estimators start at the first sample


def test_each_robot_draws_its_own_odometry(small_spec_data, tmp_path):
    """Robot by robot: its measurement, its speeds and the observer's speeds as its estimator
    gets them (a draw of its own), seeded."""
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    models = team_models(spec) * 2
    x = np.array([[1.0, 1.5, 0.0], [2.0, -1.0, 0.3]])
    a = TeamSensors(spec, models, np.random.default_rng(0)).sample(x, np.zeros((2, 2)),
                                                                    np.array([0.1, 0.05]))
    b = TeamSensors(spec, models, np.random.default_rng(0)).sample(x, np.zeros((2, 2)),
                                                                    np.array([0.1, 0.05]))
    for ai, bi in zip(a, b, strict=True):
        np.testing.assert_array_equal(ai, bi)
    y, u_odo, xi_odo = a
    assert y.shape == (2, 2) and u_odo.shape == (2, 2) and xi_odo.shape == (2, 2)
    assert not np.array_equal(xi_odo[0], xi_odo[1])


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
    assert result["timing_ms"]["total"]["max"] >= result["timing_ms"]["estimator"]["A"]["max"]


def test_settle_time_finds_when_the_error_stays_small():
    t = np.arange(200) * 0.1
    err = np.where(t < 6.0, 1.0, 0.01)
    assert 6.0 <= settle_time(err, t, 0.1) <= 8.1


def test_faults_reach_the_station_and_are_counted(tmp_path, small_spec_data):
    """--dropouts: the station is told which measurements are missing (the valid flags it was
    given are recorded), results.json counts them; no fault: the clean run."""
    from mrsgen.loop.faults import Faults

    small_spec_data["duration"] = 6.0
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    clean, none = run(spec, 3), run(spec, 3, faults=Faults())
    np.testing.assert_array_equal(clean.x_est, none.x_est)
    log = run(spec, 3, faults=Faults(dropouts=0.3))
    missing = int(np.sum(~log.inputs["y_valid"]))
    assert missing > 0 and results(log)["faults"]["dropouts"] == missing
    injected = {"outliers": 0, "dropouts": 0, "odometry_dropouts": 0, "odometry_gap": None,
                "measurement_gap": None, "bias_burst": None}
    assert {k: results(clean)["faults"][k] for k in injected} == injected
    assert not np.array_equal(log.x_est, clean.x_est) and np.all(np.isfinite(log.x_est))


def test_gaps_and_a_burst_reach_the_station_as_recorded(tmp_path, small_spec_data):
    """--odometry-gap, --measurement-gap, --bias-burst in a run: the station is given exactly
    the samples results.json records (its valid flags, the biased ranges), the held odometry
    is counted, and until the first of them the run is the clean one, bit for bit."""
    from mrsgen.loop.faults import Faults

    small_spec_data["duration"] = 4.0   # 40 samples, the start-up 21
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    clean = run(spec, 3)
    log = run(spec, 3, faults=Faults(odometry_gap=0.5, measurement_gap=0.3, bias_burst=4))
    f = results(log)["faults"]
    gap, meas, burst = f["odometry_gap"], f["measurement_gap"], f["bias_burst"]
    assert (gap["robot"], gap["samples"], meas["robots"], meas["samples"]) == ("A", 5, ["A"], 3)
    k_gap, k_burst = round(gap["start_s"] / spec.dt), round(burst["start_s"] / spec.dt)
    assert meas["start_s"] == gap["start_s"] and k_gap >= 21 and k_burst >= 21
    missing_odo = np.flatnonzero(~log.inputs["odometry_valid"][:, 0])
    missing_y = np.flatnonzero(~log.inputs["y_valid"][:, 0])
    assert list(missing_odo) == list(range(k_gap, k_gap + 5)) and f["held"]["A"] == 5
    assert list(missing_y) == list(range(k_gap, k_gap + 3))
    off = log.inputs["y"][:, 0, 0] - clean.inputs["y"][:, 0, 0]
    first = min(k_gap, k_burst)
    np.testing.assert_array_equal(log.x_est[:first], clean.x_est[:first])
    np.testing.assert_array_equal(log.inputs["y"][:first], clean.inputs["y"][:first])
    # the reference speeds move the robots as in the clean run: only the burst's ranges differ
    np.testing.assert_array_equal(log.x_true, clean.x_true)
    assert np.flatnonzero(off).tolist() == list(range(k_burst, k_burst + 4))
    np.testing.assert_allclose(off[k_burst:k_burst + 4], burst["bias_m"], rtol=0, atol=1e-12)
    assert not np.array_equal(log.x_est, clean.x_est) and np.all(np.isfinite(log.x_est))


def test_outliers_are_gated_and_missing_odometry_held(tmp_path, small_spec_data):
    """results.json counts per robot what its estimator gated and held; a gross outlier every
    few samples is gated, each missing odometry sample held; none is a failure."""
    from mrsgen.loop.faults import Faults

    small_spec_data["duration"] = 6.0
    spec = load_spec(write_spec(tmp_path / "s.yaml", small_spec_data))
    log = run(spec, 3, faults=Faults(outliers=0.2, odometry_dropouts=0.2))
    faults = results(log)["faults"]
    names = [r.name for r in spec.observed]
    assert set(faults["gated"]) == set(names) == set(faults["held"]) == set(faults["reacquired"])
    assert sum(faults["reacquired"].values()) == 0  # outliers are gated, never a new start
    assert 0 < sum(faults["gated"].values()) <= faults["outliers"]
    held = int(np.sum(~log.inputs["odometry_valid"][1:]))  # the first sample has no odometry
    assert sum(faults["held"].values()) == held == faults["odometry_dropouts"] - int(
        np.sum(~log.inputs["odometry_valid"][0]))
    assert results(log)["estimator_failures"] == 0


def test_a_mixed_team_closes_the_loop_collision_free_with_the_mhe():
    """examples/mixed_team.yaml: ground nonholonomic and holonomic, aerial nonholonomic and
    holonomic robots, each with its own speeds, crossing paths, one started facing away."""
    spec = load_spec(EXAMPLES / "mixed_team.yaml")
    package = build(spec)
    log = simulate(spec, package, estimator="mhe", seed=0)
    r = results(log)
    col = spec.controller.collision
    assert r["solver_failures"] == 0 and r["estimator_failures"] == 0
    assert r["min_pair_distance_m"] >= 2 * col.robot_radius - 1e-3
    assert r["min_observer_distance_m"] >= col.robot_radius + col.observer_radius - 1e-3
    pos = [0, 1, 2]
    close = np.linalg.norm(log.x_true[-1][:, pos] - log.x_ref[-1][:, pos], axis=-1)
    assert np.all(close < 0.15), close   # every robot on its path, G1 from facing away
    # the pair rows were needed: some pair came within reach of its distance
    assert r["min_pair_distance_m"] < 2 * col.robot_radius + 0.1
    for name, m in r["robots"].items():
        assert m["estimation_rmse_position_m"] < 0.1, name
    # each robot's speeds within its own limits, the ground robots' z stays 0
    for i, robot in enumerate(spec.observed):
        for j, s in enumerate(package.problems[f"{spec.name}_nmpc"].robot_speeds[i]):
            lo, hi = robot.limits[s]
            assert lo - 1e-9 <= log.u[:, i, j].min() and log.u[:, i, j].max() <= hi + 1e-9
        if robot.kind == "ground":
            assert np.all(log.x_true[:, i, 2] == 0.0)
