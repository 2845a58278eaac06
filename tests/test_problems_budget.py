"""The per-sample budget (mrsgen/problems/budget.py): the QP's cap from the sample time, the
bound of one change, the rate a bench measures, and what the headers state."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import EXAMPLES, write_spec

from mrsgen.codegen import generate
from mrsgen.problems import package_problems
from mrsgen.problems.budget import (
    QP_SHARE,
    QpSize,
    change_flops,
    measured_flop_rate,
    qp_budget,
)
from mrsgen.problems.nmpc import WORKING_SET_MAX, working_capacity
from mrsgen.spec import SpecError, load_spec

SIZE = QpSize(structured=True, nq=300, n_rows=250, n_stages=25, nx=4, nu=3, block=75,
              working=224)


def test_the_cap_is_the_qp_share_of_the_budget_over_a_change_bound():
    b = qp_budget(0.1, 0.2, 5e9, SIZE)
    assert b.seconds == pytest.approx(0.02)
    assert b.qp_changes == math.floor(QP_SHARE * 0.02 * 5e9 / change_flops(SIZE))
    assert b.qp_seconds <= QP_SHARE * b.seconds   # at the stated rate the cap keeps its share
    # twice the sample time or twice the rate: about twice the changes
    assert abs(qp_budget(0.1, 0.4, 5e9, SIZE).qp_changes - 2 * b.qp_changes) <= 1
    assert abs(qp_budget(0.1, 0.2, 1e10, SIZE).qp_changes - 2 * b.qp_changes) <= 1
    assert not b.given


def test_a_change_costs_more_with_a_fuller_working_set_and_the_bound_is_the_full_one():
    assert change_flops(SIZE, 10) < change_flops(SIZE, 100) < change_flops(SIZE)
    assert change_flops(SIZE, 10_000) == change_flops(SIZE)
    dense = QpSize(structured=False, nq=120, n_rows=90, n_stages=30, nx=3, nu=2, block=60,
                   working=120)
    assert change_flops(dense) == 6 * 120**2 + 2 * 120 * 90


def test_a_cap_given_in_the_spec_is_kept():
    b = qp_budget(0.1, 0.2, 5e9, SIZE, given=64)
    assert b.qp_changes == 64 and b.given
    assert "solver.active_set_changes" in b.lines()[1]


def test_a_measured_rate_recovers_the_rate_of_synthetic_feedbacks():
    rng = np.random.default_rng(0)
    changes = rng.integers(0, 80, 300)
    working = rng.integers(0, 150, 300)
    flops = np.array([c * change_flops(SIZE, w) for c, w in zip(changes, working,
                                                                strict=True)])
    seconds = 2e-5 + flops / 3e9 + rng.normal(0.0, 1e-7, flops.size)
    assert measured_flop_rate(SIZE, seconds, changes, working) == pytest.approx(3e9, rel=0.03)
    # too few samples that changed the working set: no figure
    few = np.zeros(300, dtype=int)
    few[:3] = 5
    assert measured_flop_rate(SIZE, seconds, few, working) is None


def test_the_examples_caps_let_the_qp_finish():
    """The QP needed at most 75-213 changes in the examples' closed loops (the issue's and our
    measurements): every shipped example's cap is above that, and within its share."""
    for name in ("paper_sim", "paper_experiment", "four_turning", "mixed_team"):
        spec = load_spec(EXAMPLES / f"{name}.yaml")
        nmpc = next(p for p in package_problems(spec) if p.template == "nmpc")
        assert nmpc.qp_cap >= 300, name
        assert nmpc.budget.qp_seconds <= QP_SHARE * spec.solver.budget * spec.dt


def test_the_budget_is_at_most_a_fifth_of_the_sample(tmp_path, small_spec_data):
    for bad in (0.0, 0.25):
        small_spec_data["solver"] = {"budget": bad}
        with pytest.raises(SpecError, match="solver.budget"):
            load_spec(write_spec(tmp_path / "bad.yaml", small_spec_data))


def test_the_headers_state_the_budget_and_the_cap(tmp_path, small_spec_data):
    small_spec_data["solver"] = {"budget": 0.05, "flop_rate": 1e9}
    spec = load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data))
    files = generate(spec)
    nmpc = next(p for p in package_problems(spec) if p.template == "nmpc")
    for header in ("tiny_nmpc.h", "tiny_station.h"):
        text = " ".join(files[header].replace("*", " ").split())
        assert "budget: 0.05 of the 100 ms sample" in text, header
        assert f"at most {nmpc.qp_cap} active-set changes" in text, header
    assert f"#define DEFAULT_QP_CAP {nmpc.qp_cap}" in files["tiny_nmpc.c"]



def test_the_working_set_capacity_is_what_can_be_independent(tmp_path, small_spec_data):
    """The structured QP's working set holds linearly independent constraints: no more than the
    variables, than the bounds and rows there are, than WORKING_SET_MAX. The header states it,
    and the bound of one change (the cap's) is taken at it."""
    assert working_capacity(300, 40, 20) == 60
    assert working_capacity(100, 100, 50) == 100
    assert working_capacity(1200, 1200, 4200) == WORKING_SET_MAX
    for name, nw in (("paper_experiment", 120), ("paper_sim", 180), ("four_turning", 224)):
        spec = load_spec(EXAMPLES / f"{name}.yaml")
        nmpc = next(p for p in package_problems(spec) if p.template == "nmpc")
        assert nmpc.working_capacity == nmpc.budget.size.working == nw, name
    # a turn rate without limit (a bound beyond the QP's infinity is none) and no rows
    small_spec_data["observed"][0]["limits"]["wz"] = [-1e30, 1e30]
    small_spec_data["controller"]["collision"] = None
    spec = load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data))
    nmpc = next(p for p in package_problems(spec) if p.template == "nmpc")
    assert (nmpc.nv, nmpc.working_capacity) == (20, 10)
    assert "#define TINY_NMPC_NW 10 " in generate(spec)["tiny_nmpc.h"]
    size = nmpc.budget.size
    assert change_flops(size) == change_flops(size, 10) < change_flops(
        QpSize(**{**size.__dict__, "working": 20}))
