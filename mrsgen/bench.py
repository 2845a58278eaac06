"""Timing of the generated solvers, measured inside C (clock_gettime), per phase.

bench_nmpc: the team NMPC as a real-time iteration in closed loop with true state feedback (the
plant is the solver's own model), the times of preparation and feedback of every step; and
CasADi + IPOPT (mrsgen.ipopt_nmpc, the same NLP) solving from states along that loop, warm
started from its previous solution shifted.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .spec import Spec, load_spec


def summary_ms(seconds) -> dict:
    """median, avg, p99, max of a list of durations in seconds, in milliseconds."""
    a = np.asarray(seconds, dtype=float) * 1e3
    if a.size == 0:
        return {"median": float("nan"), "avg": float("nan"), "p99": float("nan"),
                "max": float("nan")}
    return {"median": float(np.median(a)), "avg": float(a.mean()),
            "p99": float(np.percentile(a, 99)), "max": float(a.max())}


@contextmanager
def one_core():
    """Pin this process to one CPU while timing (restored afterwards), where the OS allows."""
    if not hasattr(os, "sched_getaffinity"):
        yield None
        return
    before = os.sched_getaffinity(0)
    cpu = max(before)
    try:
        os.sched_setaffinity(0, {cpu})
        yield cpu
    finally:
        os.sched_setaffinity(0, before)


def nmpc_closed_loop(spec: Spec, runs: int = 1, package=None, repeats: int = 1) -> dict:
    """RTI closed loop(s) with true state feedback; per-step C times and the visited states.

    The step of sample k is the preparation done for it (after sample k-1) plus its feedback.
    The loop is deterministic, so with repeats > 1 each run is repeated and the fastest repeat
    of every step is kept (against the noise of a shared machine)."""
    from .model import initial_team_state
    from .runtime import build
    from .runtime_nmpc import NmpcController

    pkg = package or build(spec)
    solver = pkg.nmpc(iterations=1)
    p = solver.problem
    ctl = NmpcController(solver)
    prep, feedback, states, failures, qp_iter = [], [], [], 0, []
    for _ in range(max(1, runs)):
        best_prep = best_fb = None
        for rep in range(max(1, repeats)):
            x = initial_team_state(spec)
            ctl.reset(x, 0.0)
            preps, fbs = [], []
            for k in range(spec.steps):
                t = k * spec.dt
                if rep == 0:
                    states.append((t, x.reshape(-1).copy()))
                preps.append(ctl.last_preparation_s)
                u = ctl.control(x, t)
                fbs.append(ctl.last_feedback_s)
                if rep == 0:
                    qp_iter.append(solver.qp_iterations)
                x = solver.simulate(x.reshape(-1), u.reshape(-1), t).reshape(p.M, p.nx)
            failures += ctl.failures if rep == 0 else 0
            if best_prep is None:
                best_prep, best_fb = np.array(preps), np.array(fbs)
            else:
                best_prep, best_fb = np.minimum(best_prep, preps), np.minimum(best_fb, fbs)
        prep += list(best_prep)
        feedback += list(best_fb)
    prep, feedback = np.array(prep), np.array(feedback)
    return {"preparation_s": prep, "feedback_s": feedback, "step_s": prep + feedback,
            "states": states[:spec.steps], "failures": failures,
            "qp_iterations": np.array(qp_iter)}


def bench_nmpc(spec: Spec | str | Path, runs: int = 1, ipopt_states: int = 25,
               ipopt: bool = True, repeats: int = 1) -> dict:
    """C-measured NMPC times per RTI step (preparation + feedback of one sample) and IPOPT's
    time on every k-th state of the same loop (k chosen to give `ipopt_states` states)."""
    if not isinstance(spec, Spec):
        spec = load_spec(spec)
    with one_core() as cpu:
        out = _bench_nmpc(spec, runs, ipopt_states, ipopt, repeats)
    out["cpu"] = cpu
    return out


def _bench_nmpc(spec: Spec, runs: int, ipopt_states: int, ipopt: bool, repeats: int) -> dict:
    loop = nmpc_closed_loop(spec, runs, repeats=repeats)
    out = {
        "spec": spec.name,
        "steps": int(spec.steps),
        "runs": int(max(1, runs)),
        "repeats": int(max(1, repeats)),
        "plant": "true state feedback (the solver's own model)",
        "nmpc": {"step_ms": summary_ms(loop["step_s"]),
                 "preparation_ms": summary_ms(loop["preparation_s"]),
                 "feedback_ms": summary_ms(loop["feedback_s"]),
                 "qp_iterations": {"median": float(np.median(loop["qp_iterations"])),
                                   "max": int(loop["qp_iterations"].max())},
                 "failures": int(loop["failures"])},
        "peers": {},
        "speedup_vs_ipopt": None,
    }
    if ipopt:
        from .ipopt_nmpc import IpoptNmpc

        peer = IpoptNmpc(spec, print_level=0)
        every = max(1, (spec.steps - 1) // max(1, ipopt_states))
        times, ratios, fails = [], [], 0
        step_s = loop["step_s"]
        for k in list(range(every, spec.steps, every))[:max(1, ipopt_states)]:
            # untimed solve at the previous state, then the timed one warm-started from it
            t, x = loop["states"][k - 1]
            peer.solve(x, t, warm=True, shift=every)
            t, x = loop["states"][k]
            res = peer.solve(x, t, warm=True, shift=1)
            if not res["success"]:
                fails += 1
            times.append(res["time_s"])
            ratios.append(res["time_s"] / max(step_s[k], 1e-9))
        out["peers"]["ipopt"] = {
            "step_ms": summary_ms(times), "states": len(times), "sampled_every": every,
            "failures": fails, "tol": peer.tol,
            "warm_start": "its solution at the previous state of the loop, shifted one stage",
            "time": "CasADi t_wall_total of the solve"}
        out["speedup_vs_ipopt"] = float(np.median(times) / np.median(step_s))
        out["speedup_vs_ipopt_per_state_median"] = float(np.median(ratios))
    return out


def run_bench(spec: Spec | str | Path, spec_path: str | Path | None = None, runs: int = 1,
              repeats: int = 3) -> dict:
    """Everything `mrsgen bench` reports: the NMPC and, when the spec's estimator is the MHE,
    the MHE of each robot (mrsgen.bench_mhe), each against CasADi+IPOPT in the same process,
    and the total per sample of Algorithm 1 (estimators plus NMPC, noisy closed loop)."""
    if not isinstance(spec, Spec):
        spec_path = spec_path or spec
        spec = load_spec(spec)
    nmpc = bench_nmpc(spec, runs=runs, repeats=repeats)
    result = {"spec": spec.name, "source": str(spec_path) if spec_path else None,
              "nmpc": nmpc["nmpc"], "peers": dict(nmpc["peers"]),
              "speedup_vs_ipopt": nmpc["speedup_vs_ipopt"],
              "details": {"nmpc": {k: v for k, v in nmpc.items()
                                   if k not in ("nmpc", "peers", "speedup_vs_ipopt")}}}
    if spec.estimator.kind == "mhe":
        from .bench_mhe import bench_mhe

        mhe = bench_mhe(spec, runs=runs, repeats=repeats)
        result["mhe"] = mhe["mhe"]
        result["peers"]["ipopt_mhe"] = mhe["peers"]["ipopt_mhe"]
        result["speedup_vs_ipopt_mhe"] = mhe["speedup_vs_ipopt_mhe"]
        result["details"]["mhe"] = mhe.get("config", {})
    result["total_ms"] = total_per_sample(spec, runs)
    return result


def total_per_sample(spec: Spec, runs: int = 1) -> dict:
    """C-measured time per sample of Algorithm 1 with the spec's estimator in the loop: every
    robot's estimator step plus the NMPC's preparation and feedback (seeded noisy runs)."""
    from .closed_loop import make_controller, make_estimator_factory
    from .runtime import build
    from .sim import simulate

    package = build(spec)
    totals = []
    with one_core():
        for run in range(runs):
            log = simulate(spec, make_estimator_factory(package, spec.estimator.kind),
                           make_controller(package, "nmpc"), seed=run)
            tm = log.timing_s
            totals.append(tm["estimator"].sum(axis=1) + tm["feedback"] + tm["preparation"])
    return summary_ms(np.concatenate(totals))


def bench_table(result: dict) -> str:
    """Text tables of run_bench's result, as the paper's Tables 3 and 5 (ms)."""
    head = f"{'solver':<10}{'phase':<14}{'median':>9}{'avg':>9}{'p99':>9}{'max':>9}"

    def row(solver: str, phase: str, s: dict) -> str:
        return (f"{solver:<10}{phase:<14}{s['median']:9.4f}{s['avg']:9.4f}{s['p99']:9.4f}"
                f"{s['max']:9.4f}")

    lines = [f"{result['spec']}: times per sample measured inside C, one core (ms)", head]
    for name in ("preparation_ms", "feedback_ms", "step_ms"):
        lines.append(row("NMPC", name[:-3], result["nmpc"][name]))
    for robot, phases in result.get("mhe", {}).items():
        for name in ("preparation_ms", "feedback_ms", "step_ms"):
            lines.append(row(f"MHE {robot}", name[:-3], phases[name]))
    lines.append(row("total", "per sample", result["total_ms"]))
    lines += ["", "peers (same NLP, same process):", head]
    lines.append(row("IPOPT", "NMPC step", result["peers"]["ipopt"]["step_ms"]))
    if "ipopt_mhe" in result["peers"]:
        lines.append(row("IPOPT", "MHE step", result["peers"]["ipopt_mhe"]["step_ms"]))
    lines.append(f"NMPC speedup vs IPOPT (ratio of medians): {result['speedup_vs_ipopt']:.1f}x")
    if "speedup_vs_ipopt_mhe" in result:
        lines.append(f"MHE speedup vs IPOPT (ratio of medians): "
                     f"{result['speedup_vs_ipopt_mhe']:.1f}x")
    return "\n".join(lines)
