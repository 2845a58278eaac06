"""Timing of the generated solvers, measured inside C (clock_gettime), per phase.

bench_nmpc: the station's NMPC as a real-time iteration in closed loop with true state feedback
(the plant is the solver's own model), the times of preparation and feedback of every step (a
replan's work included); and CasADi + IPOPT (mrsgen.peers.ipopt_nmpc, the same NLP) solving from
states along that loop, warm started from its previous solution shifted. total_per_sample: the
station's step and prepare in seeded noisy closed loops with the spec's estimator.
workspace_bytes: the size of every solver's workspace struct, from the compiled library.
footprint: the package's code and RAM on every target (study.footprint).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..loop import Log, simulate
from ..model import initial_team_state
from ..problems.budget import measured_flop_rate
from ..runtime import build
from ..spec import Spec, load_spec
from .bench_mhe import bench_mhe
from .footprint import footprint
from .metrics import results
from .timing import one_core, summary_ms

if TYPE_CHECKING:
    from ..runtime.package import Package


def nmpc_closed_loop(spec: Spec, runs: int = 1, package: Package | None = None,
                     repeats: int = 1) -> dict[str, Any]:
    """RTI closed loop(s) of the station with true state feedback; per-step C times and the
    visited states.

    The step of sample k is the preparation done for it (after sample k-1) plus the station's
    control (a replan's initialise and preparation, then the NMPC's feedback); "feedback" is the
    NMPC's feedback alone (the latency after the state arrives), "preparation" the rest. The
    loop is deterministic, so with repeats > 1 each run is repeated and the fastest repeat of
    every step is kept (against the noise of a shared machine)."""
    pkg = package or build(spec)
    prep: Any   # seconds per step: a list while the runs append, then an array
    feedback: Any
    prep, feedback, states, failures, qp_iter, working = [], [], [], 0, [], []
    for _ in range(max(1, runs)):
        best_prep: np.ndarray | None
        best_fb: np.ndarray | None
        best_prep = best_fb = None
        for rep in range(max(1, repeats)):
            station = pkg.station(estimate="external")
            solver = station.nmpc
            solver.set_options(iterations=1)
            x = initial_team_state(spec)
            preps, fbs, last_prep = [], [], 0.0
            for k in range(spec.steps):
                t = k * spec.dt
                if rep == 0:
                    states.append((t, x.reshape(-1).copy()))
                u = station.step_with_states(t, x)
                fbs.append(solver.feedback_time)
                preps.append(last_prep + station.control_time - solver.feedback_time)
                if rep == 0:
                    qp_iter.append(solver.qp_iterations)
                    working.append(solver.active_set.size)
                station.prepare()
                last_prep = station.nmpc_preparation_time
                x = solver.simulate(x.reshape(-1), solver.pack(u), t).reshape(x.shape)
            failures += station.control_failures if rep == 0 else 0
            if best_prep is None:
                best_prep, best_fb = np.array(preps), np.array(fbs)
            else:
                assert best_fb is not None
                best_prep, best_fb = np.minimum(best_prep, preps), np.minimum(best_fb, fbs)
        assert best_prep is not None and best_fb is not None   # repeats >= 1
        prep += list(best_prep)
        feedback += list(best_fb)
    prep, feedback = np.array(prep), np.array(feedback)
    return {"preparation_s": prep, "feedback_s": feedback, "step_s": prep + feedback,
            "states": states[:spec.steps], "failures": failures,
            "qp_iterations": np.array(qp_iter), "working_set": np.array(working),
            "budget": pkg.problems[f"{spec.name}_nmpc"].budget}


def bench_nmpc(spec: Spec | str | Path, runs: int = 1, ipopt_states: int = 25,
               ipopt: bool = True, repeats: int = 1) -> dict[str, Any]:
    """C-measured NMPC times per RTI step (preparation + feedback of one sample) and IPOPT's
    time on every k-th state of the same loop (k chosen to give `ipopt_states` states)."""
    if not isinstance(spec, Spec):
        spec = load_spec(spec)
    with one_core() as cpu:
        out = _bench_nmpc(spec, runs, ipopt_states, ipopt, repeats)
    out["cpu"] = cpu
    return out


def _bench_nmpc(spec: Spec, runs: int, ipopt_states: int, ipopt: bool,
                repeats: int) -> dict[str, Any]:
    loop = nmpc_closed_loop(spec, runs, repeats=repeats)
    budget = loop["budget"]
    rate = measured_flop_rate(budget.size, loop["feedback_s"], loop["qp_iterations"],
                              loop["working_set"])
    out: dict[str, Any] = {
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
        "budget": {"fraction": budget.fraction, "budget_ms": budget.seconds * 1e3,
                   "qp_changes": budget.qp_changes, "change_flops": budget.change_flops,
                   "flop_rate": budget.flop_rate, "measured_flop_rate": rate,
                   "qp_ms_at_measured_rate": (budget.qp_changes * budget.change_flops / rate
                                              * 1e3 if rate else None)},
        "peers": {},
        "speedup_vs_ipopt": None,
    }
    if ipopt:
        from ..peers.ipopt_nmpc import IpoptNmpc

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


def run_bench(spec: Spec | str | Path, spec_path: str | Path | None = None, runs: int = 5,
              repeats: int = 3, solver_runs: int = 1, total_repeats: int = 5) -> dict[str, Any]:
    """Everything `mrsgen bench` reports: the NMPC and, when the spec's estimator is the MHE,
    the MHE of each robot (study.bench_mhe), each against CasADi+IPOPT in the same process,
    the total per sample of Algorithm 1 (estimators plus NMPC) over `runs` seeded noisy closed
    loops (the loop a robot runs: its tail is what misses a deadline), and the workspace size
    of every solver (the memory a robot must set aside) and the package's footprint (code and
    RAM of the library with one station) on every target.

    The solvers' own benchmarks take `solver_runs` runs of `repeats` repeats: the NMPC's
    true-state loop is deterministic, so more runs of it would only repeat the same samples.
    Each closed loop of the total runs `total_repeats` times (its max is the figure that decides
    a deadline: more repeats strip more of the shared machine's interruptions from it)."""
    if not isinstance(spec, Spec):
        spec_path = spec_path or spec
        spec = load_spec(spec)
    nmpc = bench_nmpc(spec, runs=solver_runs, repeats=repeats)
    result = {"spec": spec.name, "source": str(spec_path) if spec_path else None,
              "budget_ms": nmpc["budget"]["budget_ms"], "budget": nmpc["budget"],
              "nmpc": nmpc["nmpc"], "peers": dict(nmpc["peers"]),
              "speedup_vs_ipopt": nmpc["speedup_vs_ipopt"],
              "details": {"nmpc": {k: v for k, v in nmpc.items()
                                   if k not in ("nmpc", "peers", "speedup_vs_ipopt",
                                                "budget")}}}
    if spec.estimator.kind == "mhe":
        mhe = bench_mhe(spec, runs=solver_runs, repeats=repeats)
        result["mhe"] = mhe["mhe"]
        result["peers"]["ipopt_mhe"] = mhe["peers"]["ipopt_mhe"]
        result["speedup_vs_ipopt_mhe"] = mhe["speedup_vs_ipopt_mhe"]
        result["details"]["mhe"] = mhe.get("config", {})
    result["total_ms"], single, quality = total_per_sample(spec, runs, total_repeats)
    result["quality"] = quality
    result["details"]["total"] = {"runs": int(max(1, runs)), "seeds": list(range(max(1, runs))),
                                  "estimator": spec.estimator.kind, "repeats": total_repeats,
                                  "samples": int(max(1, runs) * spec.steps),
                                  "figure": "each sample's fastest of the repeats",
                                  "single_pass_ms": single}
    result["budget"]["within_budget"] = bool(result["total_ms"]["max"] <= result["budget_ms"])
    result["workspace_bytes"] = workspace_bytes(build(spec))
    result["footprint"] = footprint(spec, spec_path or "spec")
    return result


def workspace_bytes(package: Package) -> dict[str, int]:
    """sizeof of each solver's C workspace struct, by prefix, as the generated library reports
    it (`<prefix>_sizeof()`): what a robot's program must hold, e.g. statically."""
    return {prefix: int(getattr(package.lib, f"{prefix}_sizeof")())
            for prefix in package.problems}


def total_per_sample(spec: Spec, runs: int = 5,
                     repeats: int = 3) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """C-measured time per sample of Algorithm 1 with the spec's estimator in the loop: the
    station's step and prepare over `runs` seeded noisy closed loops (seeds 0..runs-1), on one
    core: the samples a robot would run, start-up and avoidance included.

    Each seeded loop is deterministic, so it is run `repeats` times (every seed once, then again,
    so that one loop's repeats lie apart in time) and every sample's fastest repeat is the
    figure: the solver's work, without the shared machine's interruptions. The
    first pass alone is returned too (its spikes include the machine's), and the quality of the
    loops (run_quality)."""
    package = build(spec)
    seeds = range(max(1, runs))
    passes: list[list[np.ndarray]] = [[] for _ in seeds]
    logs = []
    with one_core():
        for rep in range(max(1, repeats)):  # repeats apart in time: a slow spell spoils one
            for run in seeds:
                log = simulate(spec, package, estimator=spec.estimator.kind, seed=run)
                passes[run].append(log.timing_s["total"])
                if rep == 0:
                    logs.append(log)
    best = [np.min(p, axis=0) for p in passes]
    return (summary_ms(np.concatenate(best)), summary_ms(np.concatenate([p[0] for p in passes])),
            run_quality(logs))


def run_quality(logs: list[Log]) -> dict[str, Any]:
    """The quality of the closed loops a time was measured on (principle 6: never one without
    the other): the worst steady tracking, the closest distances, capped samples and failures."""
    figures = [results(log) for log in logs]
    return {
        "worst_tracking_m": max(r["tracking_error_steady_m"] for f in figures
                                for r in f["robots"].values()),
        "min_pair_distance_m": min((f["min_pair_distance_m"] for f in figures
                                    if f["min_pair_distance_m"] is not None), default=None),
        "min_observer_distance_m": min(f["min_observer_distance_m"] for f in figures),
        "capped_samples": sum(f["capped_samples"] for f in figures),
        "longest_capped_run": max(f["longest_capped_run"] for f in figures),
        "solver_failures": sum(f["solver_failures"] for f in figures),
        "estimator_failures": sum(f["estimator_failures"] for f in figures),
    }
