"""The CLI as a user runs it."""

import json
import subprocess
import sys

import pytest
from click.testing import CliRunner
from conftest import write_spec

from mrsgen.cli import main


def test_build_writes_and_compiles(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "gen"
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert f"wrote {out / 'tiny_A_ekf.c'}" in result.output and "compiled" in result.output
    for name in ("Makefile", "CMakeLists.txt", "main.c", "tiny_A_ekf.h", "tiny_linalg.h",
                 "tiny_status.h", "tiny_ekf.inc"):
        assert (out / name).exists(), name


def test_simulate_with_the_ekf_and_reference_speeds(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "res"
    result = CliRunner().invoke(main, ["simulate", str(spec), "--out", str(out), "--seed", "3",
                                       "--estimator", "ekf", "--controller", "reference"])
    assert result.exit_code == 0, result.output
    data = json.loads((out / "results.json").read_text())
    assert data["seed"] == 3 and "A" in data["robots"]
    assert f"results: {out / 'results.json'}" in result.output


def test_console_script_reports_bad_usage_without_traceback(tmp_path):
    result = subprocess.run([sys.executable, "-m", "mrsgen.cli", "check",
                             str(tmp_path / "missing.yaml")], capture_output=True, text=True)
    assert result.returncode == 2 and "Traceback" not in result.stderr


def test_every_command_refuses_a_bad_spec_in_one_line(tmp_path, small_spec_data):
    from click.testing import CliRunner

    small_spec_data["dt"] = -1
    spec = write_spec(tmp_path / "bad.yaml", small_spec_data)
    out = tmp_path / "out"
    for args in (["simulate", str(spec), "--out", str(out)], ["bench", str(spec)],
                 ["compare", str(spec), "--out", str(out)], ["build", str(spec), "-o", str(out)]):
        result = CliRunner().invoke(main, args)
        assert result.exit_code == 2, (args, result.output)
        assert result.output.strip() == f"{spec}: dt: expected greater than 0, found -1"
        assert not out.exists()


def test_check_warns_where_a_path_stalls_and_still_succeeds():
    from conftest import EXAMPLES

    result = CliRunner().invoke(main, ["check", str(EXAMPLES / "turning_observer.yaml")])
    assert result.exit_code == 0, result.output
    warnings = [line for line in result.output.splitlines() if line.startswith("warning:")]
    assert [w.split()[1] for w in warnings] == ["H:", "N:"]   # one line per robot
    assert "t = 27.0 s" in warnings[0] and "58.4" in warnings[0]
    assert "t = 14.6 s" in warnings[1] and "reference.phi" in warnings[0]
    quiet = CliRunner().invoke(main, ["check", str(EXAMPLES / "paper_sim.yaml")])
    assert quiet.exit_code == 0 and "warning" not in quiet.output


def test_a_heading_of_its_own_is_only_for_a_holonomic_robot(tmp_path, small_spec_data):
    small_spec_data["observed"][0]["reference"]["phi"] = "0.2"
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["check", str(spec)])
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == [
        f"{spec}: observed[0].reference.phi: expected no heading reference for a nonholonomic "
        "robot (it faces along its path), found one"]


def test_build_for_a_target_builds_the_library_and_the_example(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "gen"
    result = CliRunner().invoke(main, ["build", str(spec), "--target", "host", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert f"built {out / 'libtiny.a'} and {out / 'tiny_example'} for host" in result.output
    run = subprocess.run([str(out / "tiny_example"), "--steps", "5"], capture_output=True,
                         text=True)
    assert run.returncode == 0 and "closed loop of 5 samples" in run.stdout, run.stdout
    # the figures' windows from the run's end (0.5 s), as simulate takes them from its log
    assert "tracking over t >= 0.333333 s, estimation over t >= 0.25 s" in run.stdout


def test_build_refuses_an_unknown_target_in_one_line(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "gen"
    result = CliRunner().invoke(main, ["build", str(spec), "--target", "cortex-m9", "-o",
                                       str(out)])
    assert result.exit_code == 2
    assert result.output.strip() == ("mrsgen build: --target: expected one of host, "
                                     "aarch64-linux, cortex-m7, cortex-m4f, found 'cortex-m9'")
    assert not out.exists()


def test_build_for_a_target_without_its_compiler_names_the_package(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "gen"
    result = CliRunner().invoke(main, ["build", str(spec), "--target", "cortex-m7", "-o",
                                       str(out)], env={"PATH": str(tmp_path / "no-tools")})
    assert result.exit_code == 1
    assert result.output.strip() == ("mrsgen build: target cortex-m7 needs arm-none-eabi-gcc: "
                                     "apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi")
    assert not out.exists()


def test_a_failed_target_build_leaves_nothing_written(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "gen"
    result = CliRunner().invoke(main, ["build", str(spec), "--target", "host", "-o", str(out)],
                                env={"CC": "false"})   # the package's Makefile takes $CC
    assert result.exit_code == 1, result.output
    assert result.output.startswith("mrsgen: make TARGET=host failed") and "\n" == \
        result.output[-1] and result.output.count("\n") == 1
    assert not out.exists() and not list(tmp_path.glob(".gen*"))


def test_simulate_injects_gaps_and_bursts(tmp_path, small_spec_data):
    small_spec_data["duration"] = 4.0   # 40 samples, the start-up 21
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "res"
    result = CliRunner().invoke(main, ["simulate", str(spec), "--out", str(out), "--estimator",
                                       "ekf", "--controller", "reference", "--odometry-gap",
                                       "0.5", "--measurement-gap", "0.2", "--bias-burst", "3"])
    assert result.exit_code == 0, result.output
    faults = json.loads((out / "results.json").read_text())["faults"]
    assert faults["odometry_gap"]["samples"] == 5 and faults["odometry_gap"]["robot"] == "A"
    assert faults["measurement_gap"]["samples"] == 2
    assert faults["bias_burst"]["samples"] == 3 and 2.0 <= abs(faults["bias_burst"]["bias_m"])


@pytest.mark.parametrize("command", ["simulate", "campaign", "compare"])
@pytest.mark.parametrize("option, value", [
    ("--odometry-gap", "nan"), ("--measurement-gap", "-1"), ("--bias-burst", "2.5"),
    ("--odometry-gap", "2.5"),   # 4 s less the start-up (2.1 s) leaves 1.9 s
    ("--bias-burst", "20"), ("--outliers", "nan")])
def test_bad_fault_values_are_refused_in_one_line(tmp_path, small_spec_data, command, option,
                                                  value):
    small_spec_data["duration"] = 4.0
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    out = tmp_path / "out"
    args = {"simulate": ["simulate"], "campaign": ["simulate", "--seeds", "2"],
            "compare": ["compare"]}[command]
    result = CliRunner().invoke(main, [*args, str(spec), "--out", str(out), option, value])
    assert result.exit_code == 2, result.output
    errors = [line for line in result.output.splitlines() if line.startswith("Error:")]
    assert len(errors) == 1 and option in errors[0] and value in errors[0], result.output
    assert "Traceback" not in result.output and not out.exists()


def test_faults_need_sensors(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["simulate", str(spec), "--estimator", "truth",
                                       "--dropouts", "0.1", "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "--estimator truth" in result.output


@pytest.mark.parametrize("module, extra, args", [
    ("cyclonedds", "field", ["field", "SPEC"]),
    ("rosbags", "bag", ["simulate", "SPEC", "--bag", "BAG"]),
    ("rosbags", "bag", ["field", "SPEC", "--bag", "BAG"]),
    ("distributed", "cluster", ["compare", "SPEC", "--scheduler", "tcp://127.0.0.1:9"]),
    ("distributed", "cluster", ["simulate", "SPEC", "--seeds", "2", "--scheduler",
                                "tcp://127.0.0.1:9"]),
])
def test_a_missing_extra_is_one_line_naming_it(tmp_path, small_spec_data, monkeypatch, module,
                                               extra, args):
    """The import hidden (as after `pip install mrsgen` without the extra): one line, exit 2,
    nothing written."""
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    monkeypatch.setitem(sys.modules, module, None)
    argv = [str(spec) if a == "SPEC" else str(tmp_path / "bag") if a == "BAG" else a
            for a in args]
    result = CliRunner().invoke(main, [*argv, "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and f"pip install 'mrsgen[{extra}]'" in lines[0], result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "out").exists() and not (tmp_path / "bag").exists()


def test_field_without_cyclone_dds_c_is_one_line(tmp_path, small_spec_data, monkeypatch):
    pytest.importorskip("cyclonedds")
    from mrsgen.field import node

    def missing(*_):
        raise node.NodeUnavailableError("tiny_node needs Eclipse Cyclone DDS's C library and "
                                        "idlc (apt-get install cyclonedds-dev cyclonedds-tools)")

    monkeypatch.setattr(node, "build_node", missing)
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["field", str(spec), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "apt-get install cyclonedds-dev" in lines[0]


def test_a_bag_directory_that_exists_is_refused(tmp_path, small_spec_data):
    pytest.importorskip("rosbags")
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    (tmp_path / "bag").mkdir()
    result = CliRunner().invoke(main, ["simulate", str(spec), "--bag", str(tmp_path / "bag"),
                                       "--out", str(tmp_path / "out")])
    assert result.exit_code == 2 and "exists" in result.output
    assert not (tmp_path / "out").exists()
