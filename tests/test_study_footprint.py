"""The package's footprint per target (bench's "footprint"): the library's code and, in RAM, one
station's workspace; a target whose tools are missing is null with what to install."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner
from conftest import EXAMPLES, write_spec

from mrsgen.cli import main
from mrsgen.codegen.measured import record_path
from mrsgen.codegen.targets import TARGETS, missing_tools
from mrsgen.runtime import build
from mrsgen.spec import load_spec
from mrsgen.study.footprint import footprint, section_sizes


@pytest.fixture(scope="module")
def measured():
    spec = load_spec(EXAMPLES / "paper_experiment.yaml")
    return spec, footprint(spec, EXAMPLES / "paper_experiment.yaml")


def test_every_target_is_measured_or_says_what_to_install(measured):
    spec, result = measured
    assert list(result) == list(TARGETS)
    station = int(build(spec).lib.paper_experiment_station_sizeof())
    for name, f in result.items():
        if missing_tools(TARGETS[name]):
            assert f["code_bytes"] is None and "apt-get install" in f["missing"]
            continue
        # RAM: the station's workspace and the little else of the library (SysTick's reading)
        assert station <= f["ram_bytes"] <= station + 256, (name, f)
        assert 40_000 < f["code_bytes"] < 400_000, (name, f)
    if not missing_tools(TARGETS["cortex-m7"]):
        # issue 20: "about 80 KB of code for Problem E" on the Cortex-M7; doubles in software
        # make the Cortex-M4F's code larger
        m7, m4f = result["cortex-m7"], result["cortex-m4f"]
        assert 60_000 < m7["code_bytes"] < 110_000
        assert m4f["code_bytes"] > m7["code_bytes"]
        # issue 20: Problem E's station in 256 KB of RAM, its code in 256 KB
        assert m7["ram_bytes"] <= 256 * 1024 and m7["code_bytes"] <= 256 * 1024, m7


#: bytes of the team NMPC's workspace at most (sizeof from the compiled library), issue 20's
#: "make the workspaces fit": Problem E's was 299,832 and Problem S's 540,400 with a square Schur
#: factor and H^-1 of the working normals stored (NW x 2 N NU); now 125,112 and 235,360
NMPC_BYTES_AT_MOST = {"paper_experiment": 128 * 1024, "paper_sim": 240 * 1024}


def test_the_nmpc_workspaces_fit(paper_sim_package):
    packages = {"paper_experiment": build(EXAMPLES / "paper_experiment.yaml"),
                "paper_sim": paper_sim_package}
    for name, package in packages.items():
        size = int(getattr(package.lib, f"{name}_nmpc_sizeof")())
        assert size <= NMPC_BYTES_AT_MOST[name], (name, size)


#: issue 20's must-show: a station's workspace (its RAM but for a few bytes) fits a 256 KB part for
#: Problem E and 512 KB for Problem S; they were 634,584 and 1,108,304 bytes (each heading
#: hypothesis a whole MHE), now 245,384 and 427,632
STATION_BYTES_AT_MOST = {"paper_experiment": 256 * 1024, "paper_sim": 512 * 1024}


def test_the_station_workspaces_fit(paper_sim_package):
    packages = {"paper_experiment": build(EXAMPLES / "paper_experiment.yaml"),
                "paper_sim": paper_sim_package}
    for name, package in packages.items():
        lib = package.lib
        size = int(getattr(lib, f"{name}_station_sizeof")())
        assert size <= STATION_BYTES_AT_MOST[name], (name, size)
        # the hypotheses (4 and a spare) share one MHE's scratch: an estimator holds one whole
        # MHE and, of each other, what lasts from a call to the next (under a third of it)
        mhe = int(getattr(lib, f"{name}_R1_mhe_sizeof")())
        estimator = int(getattr(lib, f"{name}_R1_estimator_sizeof")())
        assert mhe < estimator < mhe + 4 * (mhe // 3), (name, mhe, estimator)


def test_missing_tools_are_null_with_the_reason(tmp_path, monkeypatch, small_spec_data):
    monkeypatch.setenv("PATH", str(tmp_path / "no-tools"))
    result = footprint(load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data)))
    assert result["cortex-m7"] == {
        "code_bytes": None, "ram_bytes": None,
        "missing": "target cortex-m7 needs arm-none-eabi-gcc: apt-get install gcc-arm-none-eabi "
                   "libnewlib-arm-none-eabi"}
    assert all(f["code_bytes"] is None for f in result.values())


def test_section_sizes_sum_the_objects_of_an_archive(measured, tmp_path):
    import subprocess

    src = tmp_path / "a.c"
    src.write_text("const double table[4] = {1, 2, 3, 4};\ndouble state[10];\nint x = 3;\n"
                   "double f(int i) { return table[i & 3] + state[i % 10] + x; }\n")
    subprocess.run(["cc", "-std=c99", "-O2", "-c", str(src), "-o", str(tmp_path / "a.o")],
                   check=True)
    subprocess.run(["ar", "rcs", str(tmp_path / "liba.a"), str(tmp_path / "a.o")], check=True)
    sizes = section_sizes("size", tmp_path / "liba.a", tmp_path / "a.o")
    assert sizes[".bss"] == 2 * 80 and sizes[".data"] == 2 * 4
    assert sum(v for k, v in sizes.items() if k.startswith(".rodata")) >= 2 * 32


def test_bench_footprint_json_and_record(tmp_path, small_spec_data):
    spec = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    result = CliRunner().invoke(main, ["bench", str(spec), "--footprint", "--json", "--record"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output[result.output.index("{"):result.output.rindex("}") + 1])
    assert set(data["footprint"]) == set(TARGETS)
    assert json.loads(record_path(spec).read_text())["footprint"] == data["footprint"]
    from mrsgen.codegen import generate

    readme = generate(load_spec(spec), str(spec))["README.md"]
    host = data["footprint"]["host"]
    assert f"| `host` | {host['code_bytes']:,} | {host['ram_bytes']:,} |" in readme
