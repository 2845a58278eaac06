"""The text tables the commands print: timing (as the paper's Tables 3 and 5) and the MHE-vs-EKF
study (as its Fig. 2 in numbers)."""

from __future__ import annotations

from typing import Any


def bench_table(result: dict[str, Any]) -> str:
    """Text tables of run_bench's result (ms)."""
    head = (f"{'solver':<10}{'phase':<14}{'median':>9}{'avg':>9}{'p99':>9}{'p99.9':>9}"
            f"{'max':>9}")

    def row(solver: str, phase: str, s: dict[str, Any]) -> str:
        return (f"{solver:<10}{phase:<14}{s['median']:9.4f}{s['avg']:9.4f}{s['p99']:9.4f}"
                f"{s.get('p999', float('nan')):9.4f}{s['max']:9.4f}")

    lines = [f"{result['spec']}: times per sample measured inside C, one core (ms)", head]
    for name in ("preparation_ms", "feedback_ms", "step_ms"):
        lines.append(row("NMPC", name[:-3], result["nmpc"][name]))
    for robot, phases in result.get("mhe", {}).items():
        for name in ("preparation_ms", "feedback_ms", "step_ms"):
            lines.append(row(f"MHE {robot}", name[:-3], phases[name]))
    lines.append(row("total", "per sample", result["total_ms"]))
    b, q = result.get("budget"), result.get("quality")
    if b:
        rate = b["measured_flop_rate"]
        lines.append(f"budget {b['budget_ms']:.3g} ms a sample ({b['fraction']:g} of dt): "
                     f"{'within' if b.get('within_budget') else 'EXCEEDED'}; the QP's cap "
                     f"{b['qp_changes']} changes at {b['flop_rate']:.3g} flop/s (measured here: "
                     + (f"{rate:.3g})" if rate else "too few changes to tell)"))
    if q:
        lines.append(f"the same runs: worst steady tracking {q['worst_tracking_m']:.3f} m, "
                     f"capped samples {q['capped_samples']} (longest run "
                     f"{q['longest_capped_run']}), solver failures {q['solver_failures']}")
    lines += ["", "peers (same NLP, same process):", head]
    lines.append(row("IPOPT", "NMPC step", result["peers"]["ipopt"]["step_ms"]))
    if "ipopt_mhe" in result["peers"]:
        lines.append(row("IPOPT", "MHE step", result["peers"]["ipopt_mhe"]["step_ms"]))
    lines.append(f"NMPC speedup vs IPOPT (ratio of medians): {result['speedup_vs_ipopt']:.1f}x")
    if "speedup_vs_ipopt_mhe" in result:
        lines.append(f"MHE speedup vs IPOPT (ratio of medians): "
                     f"{result['speedup_vs_ipopt_mhe']:.1f}x")
    if result.get("workspace_bytes"):
        lines += ["", "workspace (sizeof the C struct, bytes):"]
        width = max(len(prefix) for prefix in result["workspace_bytes"])
        lines += [f"  {prefix:<{width}}{size:>12,d}"
                  for prefix, size in result["workspace_bytes"].items()]
    if result.get("footprint"):
        lines += ["", footprint_table(result["footprint"])]
    return "\n".join(lines)


def footprint_table(footprint: dict[str, Any]) -> str:
    """The package's code (text + rodata) and RAM (data + bss, one station) per target."""
    lines = ["footprint (the library and one station's workspace, bytes):",
             f"  {'target':<16}{'code':>12}{'RAM':>12}"]
    for target, f in footprint.items():
        if f["code_bytes"] is None:
            lines.append(f"  {target:<16}  not measured: {f['missing']}")
        else:
            lines.append(f"  {target:<16}{f['code_bytes']:>12,d}{f['ram_bytes']:>12,d}")
    return "\n".join(lines)


def compare_table(result: dict[str, Any]) -> str:
    """Average RMSE per noise case and estimator, steps to 1.5x the final level, and the share
    of trajectories whose heading is within 0.2 rad from 5 s to the end; the converged MHE on
    the same data (CONV) and how far the MHE is from it."""
    lines = [f"{result['spec']}: {result['runs']} runs x {result['robots']} robots per case",
             f"{'case':<6}{'est':<5}{'pos RMSE m':>11}{'head RMSE rad':>14}{'pos steps':>10}"
             f"{'head steps':>11}{'heading ok':>11}"]
    for case in result["cases"]:
        for est in (e for e in ("mhe", "ekf", "mhe_converged") if e in case):
            c = case[est]
            label = "CONV" if est == "mhe_converged" else est.upper()
            lines.append(f"{case['case']:<6}{label:<5}{c['position_rmse_avg']:11.4f}"
                         f"{c['heading_rmse_avg']:14.3f}{c['position_steps_to_1_5x_final']:10d}"
                         f"{c['heading_steps_to_1_5x_final']:11d}{c['heading_success']:11.2f}")
    for case in result["cases"]:
        if "gap_to_converged" in case:
            g = case["gap_to_converged"]
            lines.append(f"case {case['case']}: MHE - converged MHE: position "
                         f"{100 * g['position_rmse_avg']:+.1f} %, heading "
                         f"{100 * g['heading_rmse_avg']:+.1f} % (average RMSE)")
    return "\n".join(lines)
