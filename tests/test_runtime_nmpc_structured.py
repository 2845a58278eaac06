"""The team NMPC on the structured QP (solver.qp: structured, mrs_qps.inc) against the same team
on the dense QP (mrs_qp.c): the same plans in closed loop, after a robot jumps (rows pruned at
preparation looked at again at feedback) and converged; pruning leaves out the rows no control
can meet; soft rows refuse the structured QP."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from mrsgen.model import initial_team_state
from mrsgen.runtime import build
from mrsgen.spec import SpecError, parse_spec
from mrsgen.study.bench import nmpc_closed_loop
from mrsgen.study.sweep import generated_team

M, N = 6, 10


def team(kind: str, robots: int = M, horizon: int = N):
    data = generated_team(robots, horizon)
    data["solver"]["qp"] = kind
    data["name"] += f"_{kind}"
    data["duration"] = 4.0
    return parse_spec(yaml.safe_dump(data), data["name"])


@pytest.fixture(scope="module")
def packages():
    return {kind: (team(kind), build(team(kind))) for kind in ("dense", "structured")}


def test_closed_loop_plans_equal_the_dense_qp(packages):
    loops = {k: nmpc_closed_loop(spec, package=pkg) for k, (spec, pkg) in packages.items()}
    xd = np.array([x for _, x in loops["dense"]["states"]])
    xs = np.array([x for _, x in loops["structured"]["states"]])
    assert loops["structured"]["failures"] == 0
    assert np.abs(xd - xs).max() < 1e-9   # (active-set paths may differ by rounding on ties)


def test_rows_no_control_can_meet_are_pruned(packages):
    spec, pkg = packages["structured"]
    nmpc, ok = pkg.nmpc(), pkg.status.OK
    assert nmpc.initialize(initial_team_state(spec).reshape(-1), 0.0) == ok
    assert nmpc.preparation() == ok
    assert 0 < nmpc.live_rows < nmpc.problem.nc
    dense = packages["dense"][1].nmpc()
    assert dense.live_rows == dense.problem.nc


def jumped_plans(packages, jump):
    out = {}
    for kind, (spec, pkg) in packages.items():
        nmpc = pkg.nmpc()
        x = initial_team_state(spec).reshape(-1)
        ok = pkg.status.OK
        assert nmpc.initialize(x, 0.0) == ok
        assert nmpc.preparation() == ok
        before = nmpc.live_rows
        y = x.copy()
        y[:2] += jump          # robot 0 jumps towards its neighbours
        status = nmpc.feedback(y)
        out[kind] = (status, nmpc.controls, before, nmpc.live_rows, nmpc.active_set)
    return out


@pytest.mark.parametrize("jump", [(0.3, 0.2), (-0.6, 0.4), (1.5, 0.0), (0.02, 0.0)])
def test_a_jump_at_feedback_brings_back_the_rows_it_needs(packages, jump):
    out = jumped_plans(packages, np.array(jump))
    (sd, ud, *_), (ss, us, before, after, _) = out["dense"], out["structured"]
    assert sd == ss
    assert np.abs(ud - us).max() < 1e-9
    if max(abs(v) for v in jump) > 0.05:   # beyond the allowance: rows come back in reach
        assert after > before
    else:
        assert after == before


def test_gauss_newton_steps_equal_the_dense_qp(packages):
    """20 steps of the iterated mode from the start state a second late (robots off their
    paths: many active bounds)."""
    res = {}
    for kind, (spec, pkg) in packages.items():
        nmpc = pkg.nmpc()
        res[kind] = nmpc.solve(initial_team_state(spec).reshape(-1), 1.0, max_iter=20)
    assert res["dense"]["status"] == res["structured"]["status"]
    assert res["dense"]["iterations"] == res["structured"]["iterations"]
    assert res["structured"]["cost"] == pytest.approx(res["dense"]["cost"], rel=1e-8)
    assert np.abs(res["dense"]["u"] - res["structured"]["u"]).max() < 1e-6


def test_soft_rows_refuse_the_structured_qp():
    data = generated_team(3, 10)
    data["solver"]["qp"] = "structured"
    data["controller"]["collision"]["mode"] = "soft"
    with pytest.raises(SpecError, match="solver.qp"):
        parse_spec(yaml.safe_dump(data), "soft")
    data["solver"]["qp"] = "auto"
    assert parse_spec(yaml.safe_dump(data), "soft").solver.qp == "auto"
