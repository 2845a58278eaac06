"""Timing of the generated MHE (C-measured, per phase) against CasADi+IPOPT on the same windows.

Per robot: an open-loop run of the spec (truth from the spec's initial poses with the reference
speeds, noisy sensors and odometry as in study.compare), one generated MHE in its real-time
iteration (spec.estimator.iterations GN steps per sample), timed inside C. Only samples with a
full window (NE + 1 samples) count: those are the steady, most expensive steps. IPOPT
(mrsgen.peers.ipopt_mhe, the same NLP, exact Hessian, tol 1e-8) solves every
`ipopt_stride`-th of those same windows, warm-started from the same shifted guess the MHE
starts from; its time is CasADi's t_wall_total of the solve. The process is pinned to one
core while timing, where the OS allows.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ..loop import open_loop
from ..model import initial_team_state, spec_layout, team_models
from ..peers.ipopt_mhe import IpoptMhe
from ..problems.base import measurement_sigmas
from ..runtime import build
from ..runtime.mhe import Mhe
from ..spec import Spec, load_spec
from .timing import one_core, summary_ms

if TYPE_CHECKING:
    from pathlib import Path


def bench_mhe(spec: Spec | str | Path, runs: int = 1, ipopt_stride: int = 5, seed: int = 0,
              repeats: int = 1) -> dict[str, Any]:
    """{"mhe": {robot: {step_ms, preparation_ms, feedback_ms}}, "peers": {"ipopt_mhe":
    {step_ms}}, "speedup_vs_ipopt_mhe": median IPOPT / median MHE step} (ms stats: median, avg,
    p99, max). runs: open-loop runs per robot; repeats > 1 repeats each run's C timing and keeps
    the fastest repeat of each step (against the noise of a shared machine; IPOPT is timed once)."""
    if not isinstance(spec, Spec):
        spec = load_spec(spec)
    package = build(spec)
    out: dict[str, Any]
    out = {"mhe": {}, "peers": {"ipopt_mhe": {}}, "config": {
        "spec": spec.name, "horizon": spec.estimator.horizon, "runs": runs,
        "iterations": spec.estimator.iterations, "ipopt_stride": ipopt_stride,
        "repeats": repeats, "steps_per_run": spec.steps}}
    models = team_models(spec)
    layout = spec_layout(spec)
    x0 = initial_team_state(spec)
    all_mhe, all_ipopt = [], []
    with one_core() as cpu:
        out["config"]["cpu"] = cpu
        for i, model in enumerate(models):
            prefix = f"{spec.name}_{model.name}_mhe"
            p = package.problems[prefix]
            ipopt = IpoptMhe(spec, model.name)
            V = np.array(p.measurement_weight)
            W = np.array(p.odometry_weight)
            prep_s: list[float]
            prep_s, fb_s, ip_s = [], [], []
            sigma = measurement_sigmas(spec.sensors, model.kind)
            x0_i = layout.own(i, x0[i])   # the robot's own states
            for run in range(runs):
                rng = np.random.default_rng(np.random.SeedSequence([seed, run, len(prep_s)]))
                traj = open_loop(spec, model, x0_i, rng, sigma)
                best_prep: np.ndarray | None
                best_fb: np.ndarray | None
                best_prep = best_fb = None
                for rep in range(repeats):
                    mhe = Mhe(package, prefix)
                    mhe.start(traj.y[0])
                    mhe.set_heading(x0_i[model.heading])
                    preps, fbs = [], []
                    for k in range(1, traj.y.shape[0]):
                        mhe.preparation()
                        full = mhe.n == p.ne + 1
                        guess = mhe.window() if (rep == 0 and full) else None
                        mhe.feedback(traj.y[k], traj.u_odo[k - 1], traj.xi_odo[k - 1])
                        if full:
                            preps.append(mhe.preparation_time)
                            fbs.append(mhe.feedback_time)
                            if guess is not None and len(preps) % ipopt_stride == 1:
                                data = mhe.window()
                                window = dict(data, x=guess["x"], w=guess["w"])
                                sol = ipopt.solve(window, W, V)
                                ip_s.append(sol["time_s"])
                    if best_prep is None:
                        best_prep, best_fb = np.array(preps), np.array(fbs)
                    else:
                        assert best_fb is not None
                        best_prep = np.minimum(best_prep, preps)
                        best_fb = np.minimum(best_fb, fbs)
                assert best_prep is not None and best_fb is not None   # repeats >= 1
                prep_s += list(best_prep)
                fb_s += list(best_fb)
            step = np.array(prep_s) + np.array(fb_s)
            out["mhe"][model.name] = {"step_ms": summary_ms(step),
                                      "preparation_ms": summary_ms(prep_s),
                                      "feedback_ms": summary_ms(fb_s)}
            all_mhe += list(step)
            all_ipopt += ip_s
    out["peers"]["ipopt_mhe"] = {"step_ms": summary_ms(all_ipopt)}
    med_mhe = float(np.median(all_mhe))
    out["mhe_all_robots"] = {"step_ms": summary_ms(all_mhe)}
    out["speedup_vs_ipopt_mhe"] = (float(np.median(all_ipopt)) / med_mhe
                                   if med_mhe > 0 else math.inf)
    return out
