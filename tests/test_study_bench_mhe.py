"""The MHE's timing against IPOPT (mrsgen/study/bench_mhe.py) on a small two-robot spec: only
full windows are timed, the step is preparation plus feedback sample by sample, IPOPT solves
every stride-th of those same windows, the speed-up is the ratio of the medians."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from conftest import SMALL_GROUND, write_spec

from mrsgen.peers.ipopt_mhe import IpoptMhe
from mrsgen.study import bench_mhe as module

NE, STEPS, RUNS, STRIDE = 5, 20, 2, 4


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    """One bench_mhe call with what it timed, what it gave IPOPT and the runs it drew."""
    data = copy.deepcopy(SMALL_GROUND)
    data.update(duration=STEPS * data["dt"], estimator={"kind": "mhe", "horizon": NE})
    second = copy.deepcopy(data["observed"][0])
    second.update(name="B", initial={"x": 1.2, "y": -1.5, "phi": 0.0},
                  reference={"x": "2 + sin(0.2*t)", "y": "-1.5 + cos(0.2*t)"})
    data["observed"].append(second)
    spec = write_spec(tmp_path_factory.mktemp("spec") / "pair.yaml", data)
    summaries, windows, runs = [], [], []
    mp = pytest.MonkeyPatch()
    real_summary, real_solve, real_open_loop = module.summary_ms, IpoptMhe.solve, module.open_loop

    def summary(seconds):
        summaries.append(np.asarray(seconds, dtype=float))
        return real_summary(seconds)

    def solve(self, window, *args, **kwargs):
        windows.append(copy.deepcopy(window))
        return real_solve(self, window, *args, **kwargs)

    def open_loop(*args, **kwargs):
        runs.append(real_open_loop(*args, **kwargs))
        return runs[-1]

    mp.setattr(module, "summary_ms", summary)
    mp.setattr(module, "open_loop", open_loop)
    mp.setattr(IpoptMhe, "solve", solve)
    try:
        out = module.bench_mhe(str(spec), runs=RUNS, ipopt_stride=STRIDE, repeats=2)
    finally:
        mp.undo()
    return out, summaries, windows, runs


def test_only_full_windows_are_timed_and_a_step_is_preparation_plus_feedback(measured):
    out, summaries, _, _ = measured
    assert set(out["mhe"]) == {"A", "B"}
    assert out["config"]["horizon"] == NE and out["config"]["steps_per_run"] == STEPS
    full = STEPS - NE + 1               # samples NE..STEPS: the window holds NE + 1 samples
    for robot in range(2):   # per robot: step, preparation, feedback
        step, prep, fb = summaries[3 * robot: 3 * robot + 3]
        assert step.size == prep.size == fb.size == RUNS * full
        assert np.array_equal(step, prep + fb) and np.all(prep > 0) and np.all(fb > 0)
        name = "AB"[robot]
        assert out["mhe"][name]["step_ms"]["median"] == pytest.approx(np.median(step) * 1e3)
        assert out["mhe"][name]["feedback_ms"]["max"] == pytest.approx(fb.max() * 1e3)


def test_ipopt_solves_every_stride_th_full_window_of_the_same_data(measured):
    out, summaries, windows, runs = measured
    full = STEPS - NE + 1
    per_run = math.ceil(full / STRIDE)  # the 1st, (1 + STRIDE)th, ... full window
    assert len(windows) == 2 * RUNS * per_run and len(runs) == 2 * RUNS
    for j, window in enumerate(windows):
        y = runs[j // per_run].y
        k = NE + STRIDE * (j % per_run)     # the sample whose feedback completed the window
        assert window["n"] == NE + 1 and np.array_equal(window["y"], y[k - NE:k + 1])
    ipopt, mhe_all = summaries[6], summaries[7]
    assert ipopt.size == len(windows) and np.all(ipopt > 0)
    assert out["speedup_vs_ipopt_mhe"] == pytest.approx(np.median(ipopt) / np.median(mhe_all))
    assert np.array_equal(mhe_all, np.concatenate([summaries[0], summaries[3]]))
