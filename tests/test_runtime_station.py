"""The team station (c_runtime/mrs_station.inc): the same outputs from C alone (the package's
example program replaying recorded inputs, built by its Makefile) as through cffi; and its
policy: margins from the covariances, replans, time, reference speeds, a late estimator start."""

import copy
import shutil
import subprocess

import numpy as np
import pytest
from conftest import SMALL_GROUND, small_mixed, write_spec

from mrsgen.codegen import generate, write_package
from mrsgen.codegen.compiler import FAST_FLAGS, STRICT_FLAGS
from mrsgen.loop import simulate
from mrsgen.problems.station import still_after
from mrsgen.runtime import build
from mrsgen.spec import load_spec


def two_ground_robots() -> dict:
    """Two ground robots whose paths cross (pair rows active), MHE with hypotheses."""
    data = copy.deepcopy(SMALL_GROUND)
    data["name"] = "duo"
    data["duration"] = 8.0
    second = copy.deepcopy(data["observed"][0])
    second.update(name="B", initial={"x": 2.5, "y": -1.0, "phi": 3.0},
                  reference={"x": "2 + sin(0.2*t + 2)", "y": "-0.3 + cos(0.2*t + 2)"})
    data["observed"].append(second)
    data["estimator"] = {"kind": "mhe", "horizon": 8, "heading_hypotheses": 4}
    return data


@pytest.fixture(scope="module")
def duo(tmp_path_factory):
    path = write_spec(tmp_path_factory.mktemp("duo") / "duo.yaml", two_ground_robots())
    spec = load_spec(path)
    return spec, build(spec)


def replay_file(path, kind: str, inputs: dict, steps: int) -> None:
    lines = [f"estimate {kind}"]
    for k in range(steps):
        values = [k * 0.1, *inputs["y"][k].ravel(), *np.ones(inputs["y"].shape[1]),
                  *inputs["u_odometry"][k].ravel(), *inputs["xi_odometry"][k].ravel()]
        lines.append(" ".join(repr(float(v)) for v in values))
    path.write_text("\n".join(lines) + "\n")


def cffi_replay(package, kind: str, inputs: dict, steps: int) -> list[list[float]]:
    """What main.c's replay prints, through cffi: statuses, commands, estimates, covariances."""
    station = package.station(estimate=kind)
    rows = []
    for k in range(steps):
        u = station.step(k * 0.1, inputs["y"][k], None, inputs["u_odometry"][k],
                         inputs["xi_odometry"][k])
        x, P = station.estimates()
        statuses = [station.estimator_status(i) for i in range(station.M)]
        rows.append([*statuses, station.control_status, *u.ravel(), *x.ravel(), *P.ravel()])
        station.prepare()
    return rows


@pytest.fixture(scope="module")
def trio(tmp_path_factory):
    """Our own mixed team: ground nonholonomic, ground holonomic and aerial robots."""
    path = write_spec(tmp_path_factory.mktemp("trio") / "trio.yaml", small_mixed())
    spec = load_spec(path)
    return spec, build(spec)


@pytest.mark.parametrize("team, kind", [("duo", "mhe"), ("duo", "ekf"), ("trio", "mhe")])
def test_the_station_from_c_alone_equals_the_station_through_cffi(request, tmp_path, team,
                                                                    kind):
    spec, package = request.getfixturevalue(team)
    log = simulate(spec, package, estimator=kind, seed=4)
    steps = spec.steps
    work = tmp_path / team
    write_package(generate(spec, f"{team}.yaml"), work)
    cflags = " ".join(STRICT_FLAGS + FAST_FLAGS)  # the flags of the library cffi loads
    result = subprocess.run(["make", "-s", f"CFLAGS={cflags}"], cwd=work,
                            env={"PATH": "/usr/bin:/bin"}, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    replay_file(tmp_path / "inputs.txt", kind, log.inputs, steps)
    run = subprocess.run([f"./{team}_example", "--replay", str(tmp_path / "inputs.txt")],
                         cwd=work, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    from_c = [[float(v) for v in line.split()] for line in run.stdout.splitlines()]
    through_cffi = cffi_replay(package, kind, log.inputs, steps)
    assert len(from_c) == steps
    assert from_c == through_cffi  # bit for bit (%.17g round-trips)
    # and the simulation itself commanded the same (the station's rows: robot i's own speeds
    # first, zeros after)
    M, nu = log.u.shape[1:]
    np.testing.assert_array_equal(
        np.array([r[M + 1:M + 1 + M * nu] for r in from_c]).reshape(-1, M, nu), log.u[:steps])


def test_margins_follow_the_covariances(duo):
    """Row distances = the spec's + margin_sigmas * sigma along the line (never capped below
    what the covariances need); a robot whose own part exceeds max_margin for STILL_AFTER_S is
    held still (DEGRADED: its plan stands, the others keep its whole margin), and released below
    0.8 of it."""
    spec, package = duo
    station = package.station(estimate="external")
    col = spec.controller.collision
    x = np.array([[1.0, 1.5, 0.0], [2.0, -0.5, 0.3]])

    def expected(P):
        d = x[0, :2] - x[1, :2]
        n = d / np.linalg.norm(d)
        pair = 2 * col.robot_radius + col.margin_sigmas * np.sqrt(
            n @ P[0, :2, :2] @ n + n @ P[1, :2, :2] @ n)
        own = [col.margin_sigmas * np.sqrt(xi[:2] @ p[:2, :2] @ xi[:2] / (xi[:2] @ xi[:2]))
               for xi, p in zip(x, P, strict=True)]
        return [pair, *(col.robot_radius + col.observer_radius + m for m in own)]

    wide = np.array([np.diag([0.01, 0.04, 0.1]), np.diag([0.02, 0.01, 0.1])])   # 4 sigma > 0.3
    after = still_after(spec.dt)   # samples over max_margin before held
    assert after > 1
    for k in range(after):
        assert not station.held_still(0), k    # a lossy link's missing samples pass
        station.step_with_states(k * spec.dt, x, wide)
        station.prepare()
        np.testing.assert_allclose(station.row_distances, expected(wide), rtol=1e-12)
    assert [station.held_still(i) for i in range(2)] == [True, True]
    station.step_with_states(after * spec.dt, x, wide)
    assert station.control_status == package.status.DEGRADED
    np.testing.assert_allclose(station.nmpc.controls[:, :], 0.0)   # both plans stand still
    narrow = wide / 100.0                                             # 4 sigma < 0.24
    station.prepare()
    station.step_with_states((after + 1) * spec.dt, x, narrow)
    station.prepare()
    assert [station.held_still(i) for i in range(2)] == [False, False]
    np.testing.assert_allclose(station.row_distances, expected(narrow), rtol=1e-12)
    assert station.degraded_samples == 2 and station.still_samples(0) == 2   # the last two
    # without covariances (true states): the spec's distances stay
    plain = package.station(estimate="external")
    plain.step_with_states(0.0, x)
    plain.prepare()
    np.testing.assert_allclose(plain.row_distances, [2 * col.robot_radius, *(
        [col.robot_radius + col.observer_radius] * 2)], rtol=0)


def test_a_heading_jump_restarts_the_plan_and_time_keeps_it_in_step(duo):
    spec, package = duo
    station = package.station(estimate="external")
    x = np.array([[1.0, 1.5, 0.0], [2.5, -1.0, 3.0]])
    for k in range(3):
        station.step_with_states(k * spec.dt, x)
        station.prepare()
    assert station.replans == 0
    jumped = x.copy()
    jumped[1, 2] -= 1.0  # the estimate of B's heading moved by 1 rad: more than 0.5
    station.step_with_states(3 * spec.dt, jumped)
    assert station.replans == 0  # the new plan is made in the prepare, off the step's latency
    station.prepare()
    assert station.replans == 1
    # the new plan starts from the jumped estimate: its shifted stage 0 is the model's step
    nmpc = station.nmpc
    u0 = nmpc.controls[0]  # after the shift: stage 1 of the plan made from `jumped`
    assert nmpc.time == pytest.approx(4 * spec.dt)
    turn = 0.7 + 0.05   # B's turn limit and the observer's own turn rate
    assert abs(nmpc.states[0].reshape(2, 3)[1, 2] - jumped[1, 2]) < turn * spec.dt + 1e-9
    assert np.all(np.isfinite(u0))
    # a missed sample: the plan starts again at the new time (not counted as a replan)
    station.step_with_states(6 * spec.dt, jumped)
    assert station.replans == 1 and station.nmpc.time == pytest.approx(6 * spec.dt)
    assert station.control_status == package.status.OK


def test_reference_speeds_without_feedback(duo):
    spec, package = duo
    station = package.station(estimate="external", control="reference")
    x = np.zeros((2, 3))
    u = station.step_with_states(1.3, x)
    _, ur = package.nmpc().reference_at(1.3)
    np.testing.assert_array_equal(u.ravel(), ur)
    assert station.control_time < 1e-3 and station.replans == 0


def test_a_robot_without_a_first_measurement_holds_the_team(duo):
    """The NMPC needs every robot's state: until B's estimator has started, the commands are
    zero and the control status says why; B starts at its first valid measurement."""
    spec, package = duo
    log = simulate(spec, package, estimator="mhe", seed=1)
    station = package.station(estimate="mhe")
    codes = package.status
    inputs = log.inputs
    u = station.step(0.0, inputs["y"][0], [True, False], inputs["u_odometry"][0],
                     inputs["xi_odometry"][0])
    assert station.estimator_status(1) == codes.NOT_STARTED
    assert station.control_status == codes.NOT_STARTED and np.all(u == 0.0)
    station.prepare()
    u = station.step(spec.dt, inputs["y"][1], None, inputs["u_odometry"][1],
                     inputs["xi_odometry"][1])
    assert station.last_status == codes.OK and np.any(u != 0.0)


def test_bad_modes_are_refused(duo):
    _, package = duo
    station = package.station()
    assert station._call("set_modes", 7, 0) == package.status.BAD_ARGUMENT
    assert station._call("set_noise", 5, station._ffi.NULL, station._ffi.NULL) == \
        package.status.BAD_ARGUMENT
    with pytest.raises(ValueError):
        package.station(estimate="particle")


@pytest.mark.skipif(shutil.which("make") is None, reason="no make")
def test_replay_refuses_a_bad_file(duo, tmp_path):
    spec, _ = duo
    work = tmp_path / "pkg"
    write_package(generate(spec, "duo.yaml"), work)
    subprocess.run(["make", "-s"], cwd=work, check=True, capture_output=True)
    (tmp_path / "bad.txt").write_text("estimate nothing\n")
    run = subprocess.run(["./duo_example", "--replay", str(tmp_path / "bad.txt")], cwd=work,
                         capture_output=True, text=True)
    assert run.returncode == 2 and "expected a first line" in run.stderr


def test_at_most_startup_robots_reduce_in_one_sample(tmp_path):
    """Three robots started together: while their MHEs reduce the heading hypotheses, at most
    estimator.startup_robots (2) of them iterate in a sample, each at most startup_iterations;
    the third waits and reduces when one is done."""
    from mrsgen.loop.trajectories import open_loop, team_inputs
    from mrsgen.model import initial_team_state, team_models

    data = two_ground_robots()
    data.update(name="trio", duration=6.0)
    third = copy.deepcopy(data["observed"][0])
    third.update(name="C", initial={"x": 3.0, "y": 1.5, "phi": -2.0},
                 reference={"x": "3 + sin(0.2*t)", "y": "1.5 + cos(0.2*t)"})
    data["observed"].append(third)
    data["estimator"].update(startup_iterations=3, startup_robots=2)
    spec = load_spec(write_spec(tmp_path / "trio.yaml", data))
    station = build(spec).station(estimate="mhe", control="reference")
    rng = np.random.default_rng(0)
    x0 = initial_team_state(spec)
    runs = [open_loop(spec, m, x0[i], rng, (0.02, 0.02)) for i, m in enumerate(team_models(spec))]
    spent, last = [], np.zeros(3, dtype=int)
    for k in range(spec.steps):
        y, u_odo, xi_odo = team_inputs(runs, k)
        station.step(k * spec.dt, y, None, u_odo, xi_odo)
        station.prepare()
        now = np.array([station.reduction_iterations(i) for i in range(3)])
        spent.append(now - last)
        last = now
    spent = np.array(spent)
    assert spent.max() <= 3 and np.all((spent > 0).sum(axis=1) <= 2)
    assert np.all(last > 0)  # every robot reduced in the end
    first = [int(np.argmax(spent[:, i] > 0)) for i in range(3)]
    assert first[2] > max(first[:2])  # the third waited for a slot


def test_a_bad_time_is_refused_with_nothing_changed_and_missing_data_is_held(duo):
    """t NaN or not after the last step's: a status, the workspace byte for byte as it was; the
    next valid step goes on. Missing odometry (a flag, or no odometry at all) and a missing
    measurement vector are what the estimators hold, not failures."""
    spec, package = duo
    codes = package.status
    station = package.station(estimate="mhe")
    inputs = simulate(spec, package, estimator="mhe", seed=2).inputs
    snapshot = lambda: bytes(station._ffi.buffer(station._memory))  # noqa: E731
    for k in range(3):
        station.step(k * spec.dt, inputs["y"][k], None, inputs["u_odometry"][k],
                     inputs["xi_odometry"][k])
        station.prepare()
    before = snapshot()
    for t in (float("nan"), 2 * spec.dt, 1.0 * spec.dt):
        station.step(t, inputs["y"][3], None, inputs["u_odometry"][3], inputs["xi_odometry"][3])
        assert station.last_status == (codes.NOT_FINITE if t != t else codes.BAD_ARGUMENT)
        assert snapshot() == before
    for k in range(3, 8):
        odometry, measured = [k % 2 == 0, True], [True, k % 5 > 0]
        station.step(k * spec.dt, inputs["y"][k], measured, inputs["u_odometry"][k],
                     inputs["xi_odometry"][k], odometry_valid=odometry)
        assert codes.succeeded(station.last_status)
        station.prepare()
    assert station.estimator_failures == 0
    x, _ = station.estimates()
    assert np.all(np.isfinite(x))


@pytest.fixture(scope="module")
def four_small(tmp_path_factory):
    """four_turning's four aerial robots for 20 s with NC = 25 (a QP of 300 variables): the
    team the former fixed cap (8 changes a feedback, 6.5e5 / 300^2) left capped for a run."""
    import yaml
    from conftest import EXAMPLES

    data = yaml.safe_load((EXAMPLES / "four_turning.yaml").read_text())
    data.update(name="four_small", duration=20.0)
    data["estimator"]["horizon"] = 10
    path = write_spec(tmp_path_factory.mktemp("four") / "four_small.yaml", data)
    return load_spec(path), build(path)


def _longest_run(flags) -> int:
    best = run = 0
    for f in flags:
        run = run + 1 if f else 0
        best = max(best, run)
    return best


def test_the_budget_lets_the_qp_finish_where_a_fixed_cap_left_it_capped(four_small,
                                                                         monkeypatch):
    """With the former cap of 8 changes the QP stays capped for the whole run and the robots
    drift; with the budget's (hundreds of changes in a 20 ms budget) it is capped on at most 5
    samples in a row. The station's counters agree with its statuses (a degraded sample's
status hides whether it was capped)."""
    spec, pkg = four_small
    made = pkg.station

    def capped_station(**options):
        station = made(**options)
        station.nmpc.set_options(qp_cap=8)
        return station

    monkeypatch.setattr(pkg, "station", capped_station)
    before = simulate(spec, pkg, estimator="mhe", seed=2)
    monkeypatch.setattr(pkg, "station", made)
    after = simulate(spec, pkg, estimator="mhe", seed=2)
    for log in (before, after):
        # a degraded sample reports DEGRADED whether its QP was capped or not
        capped = log.controller_status == pkg.status.CAPPED
        maybe = capped | (log.controller_status == pkg.status.DEGRADED)
        assert int(capped.sum()) <= log.capped_samples <= int(maybe.sum())
        assert _longest_run(capped) <= log.longest_capped_run <= _longest_run(maybe)
    assert before.longest_capped_run >= 20
    assert after.longest_capped_run <= 5
    drift = np.linalg.norm(before.x_true[-1, :, :3] - before.x_ref[-1, :, :3], axis=-1)
    kept = np.linalg.norm(after.x_true[-1, :, :3] - after.x_ref[-1, :, :3], axis=-1)
    assert drift.max() > 1.0 and kept.max() < 0.3


def test_a_holonomic_robot_tracks_a_heading_of_its_own(tmp_path):
    """reference.phi on a holonomic robot: it turns as told while it tracks its path."""
    from mrsgen.study.metrics import results

    data = copy.deepcopy(SMALL_GROUND)
    data.update(name="own_heading", duration=12.0)
    robot = data["observed"][0]
    robot.update(holonomic=True, limits={"vx": [-0.5, 0.5], "vy": [-0.5, 0.5], "wz": [-1, 1]})
    robot["reference"]["phi"] = "1.5 + 0.5*sin(0.3*t)"
    data["sensors"]["odometry_sigma"]["vy"] = 0.01
    data["controller"].update(Q=[10, 10, 10], R=[25, 25, 25])   # the heading matters here
    spec = load_spec(write_spec(tmp_path / "own.yaml", data))
    log = simulate(spec, build(spec), estimator="truth")
    r = results(log)["robots"]["A"]
    t = log.t[-20:]
    np.testing.assert_allclose(log.x_ref[-20:, 0, 2], 1.5 + 0.5 * np.sin(0.3 * t), atol=1e-12)
    assert r["heading_error_steady_rad"] < 0.05 and r["tracking_error_steady_m"] < 0.05


def test_no_nan_under_an_ok_status_when_a_hypothesis_reduction_meets_bad_data(duo):
    """A 100 m range (beyond the sensor), a NaN bearing and an implausible jump, right when the
    MHE reduces its heading hypotheses: each is a missing measurement (counted as gated), the
    odometry is still taken, and every estimate and covariance published is finite."""
    spec, package = duo
    keep = package.problems["duo_A_estimator"].keep_until
    steps = keep + 12
    log = simulate(spec, package, estimator="mhe", seed=3)
    inputs = {k: v.copy() for k, v in log.inputs.items()}
    inputs["y"][keep - 1, 0, 0] = 100.0
    inputs["y"][keep, 0, 1] = np.nan
    inputs["y"][keep + 1, 0, 0] += 5.0
    station = package.station(estimate="mhe")
    for k in range(steps):
        station.step(k * spec.dt, inputs["y"][k], None, inputs["u_odometry"][k],
                     inputs["xi_odometry"][k])
        x, P = station.estimates()
        if package.status.succeeded(station.last_status):
            assert np.all(np.isfinite(x)) and np.all(np.isfinite(P)), k
        station.prepare()
    assert station.data_counts(0)[0] >= 3        # the three refused as gated
    assert station.estimator_failures == 0
    assert np.linalg.norm(x[0, :2] - log.x_true[steps - 1, 0, :2]) < 0.3
