"""The IPOPT peer (mrsgen.ipopt_nmpc) solves the same NLP as the generated NMPC, and bench_nmpc."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import small_mixed, write_spec

from mrsgen.model import initial_team_state
from mrsgen.peers.ipopt_nmpc import IpoptNmpc
from mrsgen.runtime import build
from mrsgen.spec import load_spec
from mrsgen.study.bench import bench_nmpc

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _variant(tmp_path, name, *replacements):
    text = (EXAMPLES / name).read_text()
    for old, new in replacements:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / f"variant_{len(replacements)}_{name}"
    path.write_text(text)
    return load_spec(path)


@pytest.mark.parametrize("variant", ["experiment", "sim_rk4", "sim_soft", "mixed", "trio"])
def test_same_nlp_as_generated_solver(tmp_path, variant):
    """The converged NMPC equals IPOPT on the same NLP (mixed: each robot its own speeds)."""
    if variant == "experiment":
        spec = load_spec(EXAMPLES / "paper_experiment.yaml")
    elif variant == "sim_rk4":
        spec = _variant(tmp_path, "paper_sim.yaml", ("integrator: euler", "integrator: rk4"))
    elif variant == "sim_soft":
        spec = _variant(tmp_path, "paper_sim.yaml", ("mode: hard", "mode: soft"))
    elif variant == "mixed":
        spec = load_spec(EXAMPLES / "mixed_team.yaml")
    else:
        spec = load_spec(write_spec(tmp_path / "trio.yaml", small_mixed()))
    solver = build(spec).nmpc()
    x0 = initial_team_state(spec).reshape(-1)
    res = solver.solve(x0, 0.0, max_iter=300, tol=1e-10)
    assert res["status"] == solver.status_codes.OK and res["kkt"] < 1e-8
    peer = IpoptNmpc(spec, tol=1e-12)
    ref = peer.solve(x0, 0.0, warm=False)
    assert ref["success"]
    assert abs(res["cost"] - ref["cost"]) < 1e-6 * max(1.0, ref["cost"])
    assert res["u"].shape == ref["u"].shape == (spec.controller.horizon, solver.mnu)
    assert np.abs(res["u"] - ref["u"]).max() < 1e-5
    assert np.abs(res["x"] - ref["x"]).max() < 1e-5
    # warm start from the shifted solution converges too
    again = peer.solve(x0, 0.0, warm=True, shift=1)
    assert again["success"]


def test_bench_nmpc_reports_phases_and_peer():
    result = bench_nmpc(EXAMPLES / "paper_experiment.yaml", runs=1, ipopt_states=3)
    for phase in ("step_ms", "preparation_ms", "feedback_ms"):
        stats = result["nmpc"][phase]
        assert set(stats) == {"median", "avg", "p99", "p999", "max"}
        assert 0 < stats["median"] <= stats["max"]
    assert result["nmpc"]["failures"] == 0
    ipopt = result["peers"]["ipopt"]
    assert ipopt["states"] == 3 and ipopt["step_ms"]["median"] > 0
    assert result["speedup_vs_ipopt"] > 1
