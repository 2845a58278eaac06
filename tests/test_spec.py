import copy
import subprocess
import sys

import pytest
from click.testing import CliRunner
from conftest import EXAMPLES, SMALL_GROUND, write_spec

from mrsgen.cli import main
from mrsgen.spec import SpecError, is_mixed, load_spec, parse_spec, robot_weights


def mutate(path: str, value):
    """A copy of the small spec with one field set (value DELETE removes it)."""
    data = copy.deepcopy(SMALL_GROUND)
    *parents, last = path.split(".")
    node = data
    for key in parents:
        node = node[int(key)] if key.isdigit() else node[key]
    if value == "DELETE":
        del node[last]
    else:
        node[int(last) if last.isdigit() else last] = value
    return data


BAD = [
    ("dt", -0.1, "dt"),
    ("dt", 0, "dt"),
    ("dt", float("nan"), "dt"),
    ("duration", float("inf"), "duration"),
    ("dt", "fast", "dt"),
    ("name", "my-team", "name"),
    ("name", "int", "name"),
    ("name", "9lives", "name"),
    ("observed.0.name", "R 1", "observed[0].name"),
    ("observed.0.kind", "boat", "observed[0].kind"),
    ("observed.0.initial", {"x": 1.0, "y": 1.0}, "observed[0].initial.phi"),
    ("observed.0.initial.z", 1.0, "observed[0].initial.z"),
    ("observed.0.reference.x", "__import__('os').system('echo hacked')", "observed[0].reference.x"),
    ("observed.0.reference.y", "cosh(t)", "observed[0].reference.y"),
    ("observed.0.limits.vx", [0.6, -0.25], "observed[0].limits.vx"),
    ("observed.0.limits.vy", [-1, 1], "observed[0].limits.vy"),
    ("observed.0.limits", {"vx": [-1, 1]}, "observed[0].limits.wz"),
    ("observed.0.colour", "red", "observed[0].colour"),
    ("observed", [], "observed"),
    ("sensors.range_sigma", 0.0, "sensors.range_sigma"),
    ("sensors.bearing_sigma", -1.0, "sensors.bearing_sigma"),
    ("sensors.elevation_sigma", 0.01, "sensors.elevation_sigma"),
    ("sensors.odometry_sigma", {"vx": 0.01}, "sensors.odometry_sigma.wz"),
    ("estimator.horizon", 0, "estimator.horizon"),
    ("estimator.horizon", 2.5, "estimator.horizon"),
    ("estimator.kind", "ukf", "estimator.kind"),
    ("estimator.iterations", "fast", "estimator.iterations"),
    ("estimator.iterations", 0, "estimator.iterations"),
    ("estimator.iterations", 2.5, "estimator.iterations"),
    ("estimator.settled_sigmas", 0, "estimator.settled_sigmas"),
    ("estimator.arrival_smoothing_probability", 1.0, "estimator.arrival_smoothing_probability"),
    ("estimator.weights", "explicit", "estimator"),
    ("controller.horizon", -3, "controller.horizon"),
    ("controller.Q", [10, 10], "controller.Q"),
    ("controller.Q", [0, 0, 0], "controller.Q"),
    ("controller.R", [25, 0], "controller.R"),
    ("controller.R", [25, -1], "controller.R"),
    ("controller.collision.robot_radius", 0, "controller.collision.robot_radius"),
    ("controller", "DELETE", "controller"),
    ("sensors", "DELETE", "sensors"),
    ("observer.speeds", {"vz": 0.1}, "observer.speeds.vz"),
    ("observer.speeds", {"vx": "t.__class__"}, "observer.speeds.vx"),
    ("solver", {"integrator": "rk45"}, "solver.integrator"),
    ("estimator.state_bounds", {"z": [0, 3]}, "estimator.state_bounds.z"),
    ("estimator.state_bounds", {"x": [3, -3]}, "estimator.state_bounds.x"),
]


@pytest.mark.parametrize("field, value, where", BAD, ids=[b[0] + ":" + repr(b[1])[:20]
                                                          for b in BAD])
def test_bad_spec_gives_one_line_and_exit_2(tmp_path, field, value, where):
    path = write_spec(tmp_path / "bad.yaml", mutate(field, value))
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1, result.output
    assert lines[0].startswith(f"{path}: {where}"), lines[0]
    assert "Traceback" not in result.output
    assert "expected" in lines[0]


@pytest.mark.parametrize("text, fragment", [
    ("name: [unclosed", "valid YAML"),
    ("just a string", "mapping"),
    ("\x00\x01binary", ""),
    ("- 1\n- 2\n", "mapping"),
    ("", "mapping"),
])
def test_files_that_are_not_spec_yaml(tmp_path, text, fragment):
    path = tmp_path / "x.yaml"
    path.write_text(text)
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 2
    assert len(result.output.strip().splitlines()) == 1
    assert result.output.startswith(str(path)) and fragment in result.output


def test_missing_file(tmp_path):
    result = CliRunner().invoke(main, ["check", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 2 and len(result.output.strip().splitlines()) == 1


def test_injected_expression_runs_nothing(tmp_path):
    marker = tmp_path / "pwned"
    data = mutate("observed.0.reference.x", f"__import__('os').system('touch {marker}')")
    path = write_spec(tmp_path / "bad.yaml", data)
    result = subprocess.run([sys.executable, "-m", "mrsgen.cli", "check", str(path)],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert not marker.exists()


def test_bad_build_writes_nothing(tmp_path):
    path = write_spec(tmp_path / "bad.yaml", mutate("dt", -1))
    out = tmp_path / "pkg"
    result = CliRunner().invoke(main, ["build", str(path), "-o", str(out)])
    assert result.exit_code == 2 and not out.exists()


@pytest.mark.parametrize("example", sorted(p.name for p in EXAMPLES.glob("*.yaml")))
def test_shipped_examples_check(example):
    result = CliRunner().invoke(main, ["check", str(EXAMPLES / example)])
    assert result.exit_code == 0, result.output
    assert load_spec(EXAMPLES / example).name in result.output


def test_paper_problem_numbers_are_in_the_examples():
    s = load_spec(EXAMPLES / "paper_sim.yaml")
    assert (s.dt, s.steps, s.controller.horizon, s.estimator.horizon) == (0.2, 375, 20, 20)
    assert s.controller.collision.robot_radius == 0.225
    e = load_spec(EXAMPLES / "paper_experiment.yaml")
    assert (e.dt, e.controller.horizon, e.controller.collision.robot_radius) == (0.1, 30, 0.5)
    m = load_spec(EXAMPLES / "mhe_vs_ekf.yaml")
    assert [c.range_sigma for c in m.noise_cases] == [0.0068, 0.0167, 0.1466]


def test_error_names_source():
    with pytest.raises(SpecError) as err:
        parse_spec("dt: 1", "team.yaml")
    assert str(err.value).startswith("team.yaml: ")


def _with_aerial(data: dict, **robot) -> dict:
    """The small ground team plus an aerial robot B (its fields overridden by `robot`)."""
    other = copy.deepcopy(data["observed"][0])
    other.update(name="B", kind="aerial", initial={"x": 1, "y": -1, "z": 0, "phi": 0},
                 reference={"x": "1", "y": "1", "z": "1"},
                 limits={"vx": [-1, 1], "vz": [-1, 1], "wz": [-1, 1]}, **robot)
    data["observed"].append(other)
    data["sensors"]["elevation_sigma"] = 0.01
    data["sensors"]["odometry_sigma"]["vz"] = 0.01
    return data


def test_mixed_team_gives_each_robot_its_own_weights(tmp_path):
    spec = load_spec(EXAMPLES / "mixed_team.yaml")
    kinds = {(r.kind, r.holonomic) for r in spec.observed}
    assert kinds == {("ground", False), ("ground", True), ("aerial", False), ("aerial", True)}
    by_name = {r.name: robot_weights(spec, r) for r in spec.observed}
    assert by_name["G1"] == ((10.0, 10.0, 0.1), (25.0, 25.0))          # the controller's
    assert by_name["G2"][1] == (20.0, 20.0, 10.0)                       # its own R
    assert by_name["A2"][0] == (8.0, 8.0, 12.0, 0.1)                    # its own Q
    assert by_name["A1"] == ((10.0, 10.0, 10.0, 0.1), (25.0, 25.0, 25.0))
    assert is_mixed(spec) and not is_mixed(load_spec(EXAMPLES / "paper_sim.yaml"))


def test_team_weights_that_fit_one_kind_name_the_robot_they_miss(tmp_path):
    """A list of ground weights in a team with an aerial robot: the line names the weights,
    the robot, and what would fit."""
    path = write_spec(tmp_path / "mixed.yaml", _with_aerial(copy.deepcopy(SMALL_GROUND)))
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 2 and len(result.output.splitlines()) == 1
    assert result.output.startswith(f"{path}: controller.Q: expected 4 weights (x, y, z, phi) "
                                    "for B (or a mapping by name, or observed[1].Q), found 3")
    fixed = _with_aerial(copy.deepcopy(SMALL_GROUND), Q=[1, 1, 1, 0.1], R=[2, 2, 2])
    spec = load_spec(write_spec(tmp_path / "fixed.yaml", fixed))
    assert robot_weights(spec, spec.observed[1]) == ((1.0, 1.0, 1.0, 0.1), (2.0, 2.0, 2.0))


@pytest.mark.parametrize("robot, where", [
    ({"Q": {"x": 1, "y": 1, "z": 1, "phi": 1, "w": 1}}, "observed[1].Q.w"),
    ({"Q": {"x": 1, "y": 1, "phi": 1}}, "observed[1].Q.z"),
    ({"Q": [1, 1, 1, 1], "R": [1, 1]}, "observed[1].R"),
    ({"Q": [0, 0, 0, 0], "R": [1, 1, 1]}, "observed[1].Q"),
])
def test_a_robots_own_weights_are_checked_against_its_states_and_speeds(tmp_path, robot, where):
    path = write_spec(tmp_path / "mixed.yaml", _with_aerial(copy.deepcopy(SMALL_GROUND), **robot))
    with pytest.raises(SpecError) as err:
        load_spec(path)
    assert err.value.path == where


def test_mixed_speeds_need_the_structured_qp(tmp_path):
    data = _with_aerial(copy.deepcopy(SMALL_GROUND), Q=[1, 1, 1, 0.1], R=[2, 2, 2])
    data["controller"]["collision"]["mode"] = "soft"
    with pytest.raises(SpecError) as err:
        load_spec(write_spec(tmp_path / "soft.yaml", data))
    assert err.value.path == "controller.collision.mode" and "structured" in str(err.value)


def test_a_ground_robot_seen_from_an_aerial_observer_is_refused(tmp_path):
    data = copy.deepcopy(SMALL_GROUND)
    data["observer"] = {"kind": "aerial", "speeds": {"vx": 0.1}}
    data["sensors"]["observer_odometry_sigma"] = {"vx": 0.01, "vz": 0.01, "wz": 0.01}
    with pytest.raises(SpecError) as err:
        load_spec(write_spec(tmp_path / "s.yaml", data))
    assert err.value.path == "observed[0].kind" and "not modelled" in str(err.value)


def test_range_floor_must_be_below_the_range(tmp_path):
    data = copy.deepcopy(SMALL_GROUND)
    data["sensors"]["min_range"] = 60.0
    with pytest.raises(SpecError) as err:
        load_spec(write_spec(tmp_path / "s.yaml", data))
    message = str(err.value)
    assert "s.yaml" in message and "sensors" in message and "min_range" in message
    assert load_spec(EXAMPLES / "paper_sim.yaml").sensors.min_range == 0.01  # the default
