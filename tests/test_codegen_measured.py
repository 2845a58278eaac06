"""The station's header states its work bound, and quotes the measured worst case of
`mrsgen bench SPEC --record` while the spec is the one measured."""

import json

from click.testing import CliRunner
from conftest import write_spec

from mrsgen.cli import main
from mrsgen.codegen import generate
from mrsgen.codegen.measured import bench_record, record_path, write_record
from mrsgen.spec import load_spec


def _stats(median, top):
    return {"median": median, "avg": median, "p99": top, "p999": top, "max": top}


RESULT = {"total_ms": _stats(0.25, 0.875), "nmpc": {"feedback_ms": _stats(0.006, 0.125),
                                                    "step_ms": _stats(0.12, 0.4)},
          "mhe": {"A": {"step_ms": _stats(0.007, 0.0125)}},
          "budget_ms": 10.0, "budget": {"measured_flop_rate": 4.2e9},
          "quality": {"worst_tracking_m": 0.031, "capped_samples": 0, "solver_failures": 0}}


def _header(spec_path):
    files = generate(load_spec(spec_path), str(spec_path))
    return files["tiny_station.h"]


def test_header_states_the_bound_in_iterations(tmp_path, small_spec_data):
    small_spec_data["solver"] = {"active_set_changes": 7}
    small_spec_data["estimator"] = {"kind": "mhe", "horizon": 10, "startup_iterations": 3}
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    header = _header(spec)
    assert "at most 7 active-set changes over at most 2 QPs" in header
    assert "at most 3 Gauss-Newton iterations a sample" in header.replace("\n *     ", " ")
    assert "`mrsgen bench tiny.yaml --record`" in header.replace("\n *     ", " ")


def test_a_record_is_quoted_while_the_spec_is_unchanged(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    path = write_record(bench_record(RESULT, spec, runs=20), spec)
    assert path == record_path(spec) == tmp_path / "tiny.bench.json"
    assert json.loads(path.read_text())["total_ms"] == {"median": 0.25, "max": 0.875}
    header = _header(spec).replace("\n *     ", " ")
    assert "`mrsgen bench tiny.yaml --runs 20 --record`" in header
    assert "median 0.250 ms, max 0.875 ms" in header and "max 0.125 ms" in header
    assert "at most 0.0125 ms" in header
    assert "the budget 10 ms: the worst sample took 8.8 % of it" in header
    assert "4.2e+09 flop/s" in header and "worst steady tracking 0.031 m, 0 capped" in header
    spec.write_text(spec.read_text() + "\n# changed\n")  # another spec: the record is not its own
    header = _header(spec).replace("\n *     ", " ")
    assert "0.875" not in header and "not measured for this spec yet" in header


def test_bench_record_writes_the_file_the_build_quotes(tmp_path, small_spec_data):
    small_spec_data["duration"] = 3.0
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["bench", str(spec), "--runs", "1", "--record"])
    assert result.exit_code == 0, result.output
    record = json.loads(record_path(spec).read_text())
    assert record["total_ms"]["max"] >= record["total_ms"]["median"] > 0
    assert f"max {record['total_ms']['max']:.3f} ms" in _header(spec).replace("\n *     ", " ")
