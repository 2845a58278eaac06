"""The figures of a run (mrsgen/study/plots.py) on a log made by hand: in controls.png of a
mixed team each robot keeps one colour on every axis, and the one legend names every robot."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from conftest import EXAMPLES
from matplotlib.colors import to_hex

from mrsgen.loop import Log
from mrsgen.model import spec_layout
from mrsgen.spec import load_spec, speed_names
from mrsgen.study.plots import controls_figure, robot_colour


def test_controls_of_a_mixed_team_keep_one_colour_per_robot_on_every_axis():
    """mixed_team: G1 (vx, wz), G2 (vx, vy, wz), A1 (vx, vz, wz), A2 (all four): the vy axis
    draws G2 and A2 only, the vz axis A1 and A2, each in its colour on the vx axis."""
    spec = load_spec(EXAMPLES / "mixed_team.yaml")
    robots = spec.observed
    steps, M, nx = 10, len(robots), len(spec_layout(spec).states)
    x = np.zeros((steps + 1, M, nx))
    x[:, :, 0] = 10.0 * np.arange(M)          # far apart: no avoidance span
    u = np.arange(steps * M * 4, dtype=float).reshape(steps, M, 4)
    log = Log(spec, "truth", "nmpc", "model", np.arange(steps + 1) * spec.dt, x_true=x,
              x_est=x, P_est=np.zeros((steps + 1, M, nx, nx)), x_ref=x, u=u)
    fig = controls_figure(log)
    try:
        names = {r.name: i for i, r in enumerate(robots)}
        drawn = {}
        for ax in fig.axes:
            speed = ax.get_ylabel()
            lines = [ln for ln in ax.get_lines() if ln.get_label() in names]
            drawn[speed] = [ln.get_label() for ln in lines]
            for ln in lines:
                i = names[ln.get_label()]
                assert to_hex(ln.get_color()) == to_hex(robot_colour(i)), (speed, ln.get_label())
                own = speed_names(robots[i].kind, robots[i].holonomic)
                assert np.array_equal(ln.get_ydata()[:steps], u[:, i, own.index(speed)])
        assert drawn == {"vx": ["G1", "G2", "A1", "A2"], "vy": ["G2", "A2"],
                         "vz": ["A1", "A2"], "wz": ["G1", "G2", "A1", "A2"]}
        legend = fig.axes[0].get_legend()
        assert [t.get_text() for t in legend.get_texts()] == ["G1", "G2", "A1", "A2"]
        assert [to_hex(h.get_color()) for h in legend.legend_handles] == \
            [to_hex(robot_colour(i)) for i in range(M)]
    finally:
        plt.close(fig)
