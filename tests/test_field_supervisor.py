"""The field's process supervisor (mrsgen/field/supervisor.py) on plain Python children, no DDS:
the handshake, a good end, a failing child stops the run with its log's last line, and no
child outlives the supervisor's context."""

from __future__ import annotations

import os
import sys

import pytest

from mrsgen.field.supervisor import FieldError, Processes, child_file

#: a child as the field's are: `ready` on stdout, `start <t0>` on stdin, then its work
CHILD = ("import sys, time; print('ready', flush=True); line = sys.stdin.readline().split(); "
         "assert line[0] == 'start'; {work}")


def child(work: str) -> list[str]:
    return [sys.executable, "-c", CHILD.format(work=work)]


def gone(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def run(procs: Processes, children: dict[str, str]) -> None:
    """Children by label (their work after the start), started, readied, clocked, awaited."""
    for label, work in children.items():
        procs.start(label, child(work))
    procs.wait_ready(timeout=30)
    procs.start_clocks(0.0)
    procs.wait_done(deadline_wall=1e12)


def test_child_files_are_named_by_label(tmp_path):
    assert child_file(tmp_path, "robot A", ".json") == tmp_path / "robot_A.json"
    assert child_file(str(tmp_path), "station", ".log") == tmp_path / "station.log"


def test_children_start_together_and_end_well(tmp_path):
    with Processes(tmp_path) as procs:
        run(procs, {"robot A": "sys.stderr.write('hello\\n')", "sensor": "time.sleep(0.2)"})
        pids = procs.pids
    assert all(gone(pid) for pid in pids)
    assert child_file(tmp_path, "robot A", ".log").read_text() == "hello\n"   # its stderr


def test_a_failing_child_stops_the_run_and_every_other_child(tmp_path):
    with pytest.raises(FieldError, match=r"the sensor process failed \(status 3\): broken"):
        with Processes(tmp_path) as procs:
            run(procs, {"robot A": "time.sleep(600)",
                        "sensor": "sys.stderr.write('broken\\n'); sys.exit(3)"})
    assert all(gone(pid) for pid in procs.pids)


def test_a_child_that_ends_before_it_is_ready_is_reported(tmp_path):
    with pytest.raises(FieldError, match="the station process ended before it was ready"):
        with Processes(tmp_path) as procs:
            procs.start("station", [sys.executable, "-c", "raise SystemExit(2)"])
            procs.wait_ready(timeout=30)
