"""`mrsgen bench --json` on a small spec: the keys the timing tables promise, sane numbers."""

import json

from click.testing import CliRunner
from conftest import write_spec

from mrsgen.cli import main

STATS = {"median", "avg", "p99", "p999", "max"}


def test_bench_json_has_every_table(tmp_path, small_spec_data):
    small_spec_data["estimator"] = {"kind": "mhe", "horizon": 10}
    small_spec_data["duration"] = 4.0
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["bench", str(spec), "--json", "--runs", "2"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output[result.output.index("{"):])
    for phase in ("step_ms", "preparation_ms", "feedback_ms"):
        assert STATS <= set(data["nmpc"][phase])
        assert STATS <= set(data["mhe"]["A"][phase])
    nmpc = data["nmpc"]["step_ms"]
    assert 0 < nmpc["median"] <= nmpc["p99"] <= nmpc["p999"] <= nmpc["max"]
    assert STATS <= set(data["total_ms"]) and data["total_ms"]["median"] > 0
    assert STATS <= set(data["peers"]["ipopt"]["step_ms"])
    assert STATS <= set(data["peers"]["ipopt_mhe"]["step_ms"])
    # the generated solvers against IPOPT on the same NLPs, measured in the same process
    assert data["speedup_vs_ipopt"] > 1 and data["speedup_vs_ipopt_mhe"] > 1
    for stats in (data["total_ms"], data["mhe"]["A"]["step_ms"], data["nmpc"]["feedback_ms"]):
        assert stats["p99"] <= stats["p999"] <= stats["max"]
    # total_ms over --runs seeded noisy closed loops (2 here), the solvers' own benches 1 run
    assert data["details"]["total"]["runs"] == 2
    assert data["details"]["total"]["samples"] == 2 * data["details"]["nmpc"]["steps"]
    assert data["details"]["nmpc"]["runs"] == 1
    # the workspace of every solver of the package, as its library reports it
    from mrsgen.runtime import build

    sizes = data["workspace_bytes"]
    assert set(sizes) == set(build(spec).problems)
    assert all(isinstance(n, int) and n > 0 for n in sizes.values())
    assert sizes["tiny_station"] > sizes["tiny_nmpc"]
    assert sizes["tiny_A_mhe"] > sizes["tiny_A_ekf"]
    # the footprint on every target (tests/test_study_footprint.py holds its figures)
    assert set(data["footprint"]) == {"host", "aarch64-linux", "cortex-m7", "cortex-m4f"}
    assert data["footprint"]["host"]["ram_bytes"] >= sizes["tiny_station"]


def test_bench_table_is_readable(tmp_path, small_spec_data):
    small_spec_data["duration"] = 3.0
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["bench", str(spec)])
    assert result.exit_code == 0, result.output
    for word in ("NMPC", "preparation", "feedback", "IPOPT", "speedup", "total", "p99.9",
                 "workspace", "tiny_station", "footprint", "cortex-m7"):
        assert word in result.output


def test_bench_refuses_zero_runs(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["bench", str(spec), "--runs", "0"])
    assert result.exit_code == 2 and "--runs" in result.output
