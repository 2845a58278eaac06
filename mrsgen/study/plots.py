"""The paper's figures of a run, as PNG files."""

from __future__ import annotations

import itertools
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from ..loop import Log  # noqa: E402
from ..model import spec_layout, wrap_angle  # noqa: E402
from ..spec import ALL_SPEEDS, speed_names  # noqa: E402
from .metrics import CHI2_95, errors, nees  # noqa: E402


def _indices(log: Log) -> tuple[list[str], list[int], int]:
    layout = spec_layout(log.spec)
    return list(layout.states), list(layout.position), layout.heading


def _save(fig: Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def avoidance_spans(log: Log) -> list[tuple[float, float]]:
    """Time spans where some pair of robots is within 2 rc plus the largest margin: the
    collision-avoidance episodes (shaded grey, as in the paper's figures)."""
    col = log.spec.controller.collision
    if col is None or log.x_true.shape[1] < 2:
        return []
    _, pos, _ = _indices(log)
    p = log.x_true[..., pos]
    d = np.min([np.linalg.norm(p[:, a] - p[:, b], axis=-1)
                for a, b in itertools.combinations(range(p.shape[1]), 2)], axis=0)
    near = d < 2 * col.robot_radius + max(col.max_margin, 0.1)
    spans, start = [], None
    for k, flag in enumerate(near):
        if flag and start is None:
            start = log.t[k]
        if start is not None and (not flag or k == near.size - 1):
            spans.append((start, log.t[k]))
            start = None
    return spans


def _shade(ax: Axes, spans: list[tuple[float, float]]) -> None:
    for i, (a, b) in enumerate(spans):
        ax.axvspan(a, b, color="0.85", lw=0, zorder=0, label="collision avoidance" if i == 0
                   else None)


def robot_colour(i: int) -> str:
    """Robot i's colour in every figure and on every axis (the cycle restarts per axis and
    skips robots without a speed, so colours are fixed by robot instead)."""
    return f"C{i % 10}"


def plot_paths(log: Log, out: Path) -> Path:
    """Fig. 3-4: true, estimated and reference paths in the observing robot's frame."""
    fig, ax = plt.subplots(figsize=(7, 6))
    for i, r in enumerate(log.spec.observed):
        c = robot_colour(i)
        ax.plot(log.x_ref[:, i, 0], log.x_ref[:, i, 1], "--", color=c, lw=1, label=f"{r.name} ref")
        ax.plot(log.x_true[:, i, 0], log.x_true[:, i, 1], "-", color=c, lw=1.5,
                label=f"{r.name} true")
        if log.estimator != "truth":
            ax.plot(log.x_est[:, i, 0], log.x_est[:, i, 1], ":", color=c, lw=1,
                    label=f"{r.name} {log.estimator}")
        ax.plot(*log.x_true[0, i, :2], "o", color=c)
    ax.plot(0, 0, "k^", ms=10, label="observer")
    ax.set(xlabel="x (m)", ylabel="y (m)", title=f"{log.spec.name}: paths", aspect="equal")
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, out / "paths.png")


def plot_tracking(log: Log, out: Path) -> Path:
    """Fig. 6-7: relative tracking error of position and heading."""
    _, pos, head = _indices(log)
    e_pos, e_head = errors(log.x_true, log.x_ref, pos, head)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    spans = avoidance_spans(log)
    for ax in axes:
        _shade(ax, spans)
    for i, r in enumerate(log.spec.observed):
        axes[0].plot(log.t, e_pos[:, i], label=r.name, color=robot_colour(i))
        axes[1].plot(log.t, e_head[:, i], label=r.name, color=robot_colour(i))
    axes[0].set(xlabel="t (s)", ylabel="position error (m)", title="tracking error")
    axes[1].set(xlabel="t (s)", ylabel="heading error (rad)", title="heading tracking error")
    axes[0].legend()
    return _save(fig, out / "tracking_errors.png")


def controls_figure(log: Log) -> Figure:
    """Fig. 8-9: the controls sent, one axis per speed any robot has, against their limits;
    one legend of every robot for all axes."""
    robots = log.spec.observed
    own = [speed_names(r.kind, r.holonomic) for r in robots]
    names = [n for n in ALL_SPEEDS if any(n in o for o in own)]
    fig, axes = plt.subplots(len(names), 1, figsize=(9, 2.4 * len(names)), sharex=True)
    axes = np.atleast_1d(axes)
    spans = avoidance_spans(log)
    for j, name in enumerate(names):
        for i, r in enumerate(robots):
            if name in own[i]:
                axes[j].step(log.t[:-1], log.u[:, i, own[i].index(name)], where="post",
                             label=r.name, lw=1, color=robot_colour(i))
        for v in sorted({x for r in robots if name in r.limits for x in r.limits[name]}):
            axes[j].axhline(v, color="k", ls="--", lw=0.8)
        axes[j].set(ylabel=name)
        _shade(axes[j], spans)
    handles = [Line2D([], [], color=robot_colour(i), lw=1, label=r.name)
               for i, r in enumerate(robots)]
    axes[0].legend(handles=handles, fontsize=8, ncol=len(robots))
    axes[-1].set(xlabel="t (s)")
    return fig


def plot_controls(log: Log, out: Path) -> Path:
    """Fig. 8-9: controls.png (controls_figure)."""
    return _save(controls_figure(log), out / "controls.png")


def plot_distances(log: Log, out: Path) -> Path:
    """Fig. 10: inter-robot and observer distances against their margins."""
    _, pos, _ = _indices(log)
    col = log.spec.controller.collision
    p = log.x_true[..., pos]
    fig, ax = plt.subplots(figsize=(9, 4))
    _shade(ax, avoidance_spans(log))
    for a, b in itertools.combinations(range(p.shape[1]), 2):
        names = f"{log.spec.observed[a].name}-{log.spec.observed[b].name}"
        ax.plot(log.t, np.linalg.norm(p[:, a] - p[:, b], axis=-1), label=names)
    for i, r in enumerate(log.spec.observed):
        ax.plot(log.t, np.linalg.norm(p[:, i], axis=-1), ":", label=f"{r.name}-observer")
    if col is not None:
        ax.axhline(2 * col.robot_radius, color="r", ls="--", lw=1, label="2 rc")
        ax.axhline(col.robot_radius + col.observer_radius, color="m", ls="--", lw=1,
                   label="rc + rp")
    ax.set(xlabel="t (s)", ylabel="distance (m)", title="distances", ylim=(0, None))
    ax.legend(fontsize=7, ncol=3)
    return _save(fig, out / "distances.png")


def plot_estimation(log: Log, out: Path) -> Path:
    """Fig. 5: estimation errors of each state with their 3-sigma bounds."""
    names, _, head = _indices(log)
    robots = log.spec.observed
    fig, axes = plt.subplots(len(names), len(robots), figsize=(4 * len(robots), 2.2 * len(names)),
                             sharex=True, squeeze=False)
    for i, j in itertools.product(range(len(robots)), range(len(names))):
        e = log.x_est[:, i, j] - log.x_true[:, i, j]
        if j == head:
            e = wrap_angle(e)
        s3 = 3 * np.sqrt(np.maximum(log.P_est[:, i, j, j], 0))
        ax = axes[j, i]
        ax.plot(log.t, e, lw=1)
        ax.fill_between(log.t, -s3, s3, color="gray", alpha=0.3, lw=0)
        ax.set(ylabel=f"{names[j]} error", ylim=(-4 * np.median(s3) - 1e-3, 4 * np.median(s3)
                                                 + 1e-3))
        if j == 0:
            ax.set_title(f"{robots[i].name} ({log.estimator}, ±3σ)")
    for ax in axes[-1]:
        ax.set(xlabel="t (s)")
    return _save(fig, out / "estimation_errors.png")


def plot_nees(log: Log, out: Path) -> Path:
    """Fig. 14: NEES against the 95% chi-square bound."""
    n = nees(log)
    fig, ax = plt.subplots(figsize=(9, 4))
    for i, r in enumerate(log.spec.observed):
        ax.semilogy(log.t[1:], n[1:, i], lw=1, label=r.name, color=robot_colour(i))
    for dof in sorted({len(s) for s in spec_layout(log.spec).slots}):
        ax.axhline(CHI2_95[dof], color="k", ls="--", label=f"95% χ² bound ({dof} states)")
    ax.set(xlabel="t (s)", ylabel="NEES", title="normalised estimation error squared")
    ax.legend()
    return _save(fig, out / "nees.png")


def plot_run(log: Log, out: Path) -> list[Path]:
    """Every figure of a run into out; returns the files."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [plot_paths(log, out), plot_tracking(log, out), plot_controls(log, out)]
    if log.spec.controller.collision is not None:
        paths.append(plot_distances(log, out))
    if log.estimator != "truth":
        paths += [plot_estimation(log, out), plot_nees(log, out)]
    return paths
