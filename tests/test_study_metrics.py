"""Figures of a run (mrsgen/study/metrics.py) on logs made by hand: how long a robot was off
its path outside its collision-avoidance spans (a lost robot), and the longest run."""

from __future__ import annotations

import copy

import numpy as np
from conftest import SMALL_GROUND, write_spec

from mrsgen.loop import Log
from mrsgen.spec import load_spec
from mrsgen.study.metrics import LOST_S, OFF_PATH_M, longest_run, off_path_s


def _log(tmp_path, x_true: np.ndarray, x_ref: np.ndarray) -> Log:
    data = copy.deepcopy(SMALL_GROUND)
    second = copy.deepcopy(data["observed"][0])
    second["name"] = "B"
    data["observed"].append(second)
    spec = load_spec(write_spec(tmp_path / "two.yaml", data))
    steps = x_true.shape[0] - 1
    t = np.arange(steps + 1) * spec.dt
    return Log(spec, "truth", "nmpc", "model", t, x_true=x_true, x_est=x_true,
               P_est=np.zeros(x_true.shape + (3,)), x_ref=x_ref, u=np.zeros((steps, 2, 2)))


def test_longest_run():
    assert longest_run([0, 1, 1, 0, 1, 1, 1, 0]) == 3
    assert longest_run([]) == 0 and longest_run([0, 0]) == 0


def test_a_robot_off_its_path_far_from_the_others_is_lost(tmp_path):
    """Robot A 1 m off its path for 12 s is lost; B, on its path, is not. The same 1 m next to
    another robot is an avoidance: it does not count."""
    n = 200   # 20 s at 0.1 s
    ref = np.zeros((n + 1, 2, 3))
    ref[:, 0, :2] = [3.0, 0.0]
    ref[:, 1, :2] = [-3.0, 0.0]
    true = ref.copy()
    true[40:160, 0, 0] += 1.0        # 12 s, 1 m off
    off = off_path_s(_log(tmp_path, true, ref))
    assert off[0] == 12.0 and off[1] == 0.0 and off[0] > LOST_S and OFF_PATH_M < 1.0
    near = true.copy()
    near[:, 1, :2] = near[:, 0, :2] + [0.6, 0.0]   # B beside A the whole time
    ref_near = ref.copy()
    ref_near[:, 1] = near[:, 1]
    assert off_path_s(_log(tmp_path, near, ref_near))[0] == 0.0


def test_a_far_start_is_an_approach_until_its_least_time(tmp_path):
    """A starts 6 m from its path (top speed 0.6 m/s: 10 s at least): reaching it in 11 s is
    an approach (1 s counted); staying off it 12 s past its approach is lost."""
    n = 300
    ref = np.zeros((n + 1, 2, 3))
    ref[:, 0, :2] = [3.0, 0.0]
    ref[:, 1, :2] = [-3.0, 0.0]
    true = ref.copy()
    true[:111, 0, 1] = np.linspace(6.0, 0.0, 111)   # on its path after 11 s
    off = off_path_s(_log(tmp_path, true, ref))
    assert off[0] < 2.0 and off[1] == 0.0
    stuck = true.copy()
    stuck[:221, 0, 1] = 6.0                          # 22 s at its start
    assert off_path_s(_log(tmp_path, stuck, ref))[0] > LOST_S
