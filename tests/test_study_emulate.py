"""Reading the example program's output (mrsgen/study/emulate.py): its figures, its timing
table, instructions from an -icount run; on the host, a real run of a small package."""

from __future__ import annotations

import pytest
from conftest import write_spec

from mrsgen.codegen import generate, write_package
from mrsgen.codegen.compiler import build_target
from mrsgen.codegen.targets import TARGETS
from mrsgen.spec import load_spec
from mrsgen.study.emulate import ExampleRun, figures, run_example

OUTPUT = ("team: closed loop of 650 samples of 0.1 s (65 s), estimator mhe, noise seed 0 "
          "(xoshiro256**)\n") + """times per sample, measured inside C (team_seconds), ms:
part                    median       p99       max
estimator R1            0.1576    1.0985    1.6262
NMPC feedback           0.0807    0.5682    0.9726
total sample            0.6635    2.5929    3.5431
figures (as mrsgen simulate): tracking over t >= 43.3333 s, estimation over t >= 5 s
robot           tracking_m   heading_rad    est_rmse_m  est_rmse_rad
R1                0.023199      0.029505             -             -
min pair distance 1.028614 m (2 rc = 1 m)
min observer distance 0.834065 m (rc + rp = 0.8 m)
final true states: 1.6132257878973884 -1.1441153751993767 -9.7324166926274529
board: RAM 667696 bytes static (.data + .bss: the station 634584), stack 3484 of 262144 bytes used
status: ok
"""


def test_figures_of_the_printed_output():
    f = figures(OUTPUT)
    assert f["samples"] == 650 and f["status"] == "ok"
    assert f["robots"]["R1"][:2] == [0.023199, 0.029505]
    assert f["pair"] == 1.028614 and f["observer"] == 0.834065
    assert f["final"] == [1.6132257878973884, -1.1441153751993767, -9.7324166926274529]
    assert f["times_ms"]["total sample"] == {"median": 0.6635, "p99": 2.5929, "max": 3.5431}


def test_instructions_only_from_an_icount_run():
    run = ExampleRun("cortex-m7", [], 0, OUTPUT, 1.0, icount=True)
    assert run.instructions_per_sample()["total sample"] == {
        "median": 663_500, "p99": 2_592_900, "max": 3_543_100}
    assert "board: RAM" not in "\n".join(run.without_times())
    assert "total sample" in run.without_times()
    with pytest.raises(ValueError):
        ExampleRun("host", [], 0, OUTPUT, 1.0).instructions_per_sample()


def test_run_example_on_the_host(tmp_path, small_spec_data):
    spec = load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data))
    out = tmp_path / "tiny"
    write_package(generate(spec, "tiny.yaml"), out)
    build_target(out, TARGETS["host"])
    run = run_example(TARGETS["host"], str(out / "tiny_example"), ("--steps", "10", "--truth"))
    assert run.returncode == 0 and run.figures["samples"] == 10 and not run.icount
    assert run.figures["robots"]["A"][2] != run.figures["robots"]["A"][2]   # '-': NaN
