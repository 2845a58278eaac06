"""The generated team NMPC given nonsense: every refused call returns its documented status and
leaves the workspace byte for byte as it was; after any failure the next valid call succeeds
with a finite plan within the limits; a status 0 never comes with a non-finite or out-of-box
plan. Two small ground robots (pair and observer rows), a few samples each."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from conftest import SMALL_GROUND, write_spec

from mrsgen.runtime import build
from mrsgen.runtime.csolver import SolverError

INT_MAX = 2**31 - 1
NAN, INF = float("nan"), float("inf")


@pytest.fixture(scope="module")
def pkg(tmp_path_factory):
    data = copy.deepcopy(SMALL_GROUND)
    data["name"] = "hostile"
    second = copy.deepcopy(data["observed"][0])
    second.update(name="B", initial={"x": 1.2, "y": -1.5, "phi": 0.0},
                  reference={"x": "2 + sin(0.2*t)", "y": "-1.5 + cos(0.2*t)"})
    data["observed"].append(second)
    return build(write_spec(tmp_path_factory.mktemp("hostile") / "hostile.yaml", data))


class Raw:
    """The C calls of one NMPC workspace, with the workspace's bytes at hand."""

    def __init__(self, pkg):
        self.s = pkg.nmpc()
        self.codes = pkg.status
        self.ffi, self.lib, self.ws = self.s._ffi, self.s._lib, self.s._ws
        self.p = self.s.problem
        self.size = int(self.call("sizeof"))
        self.x0 = np.array([[1.0, 1.5, 0.0], [1.2, -1.5, 0.0]]).reshape(-1)   # the spec's start

    def call(self, name, *args):
        return getattr(self.lib, f"{self.s.prefix}_{name}")(*args)

    def bytes(self) -> bytes:
        return bytes(self.ffi.buffer(self.ws, self.size))

    def vec(self, values):
        arr = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
        return self.ffi.from_buffer("double[]", arr), arr

    def refused(self, want, name, *args):
        """The call returns `want` and changes no byte of the workspace."""
        before = self.bytes()
        got = int(self.call(name, self.ws, *args))
        assert got == want, (name, got, want)
        assert self.bytes() == before, f"{name} changed the workspace"

    def started(self, t=0.0) -> None:
        ok = self.codes.OK
        assert self.s.initialize(self.x0, t) == ok
        assert self.s.preparation() == ok

    def plan_is_sane(self, factor=1.0) -> None:
        """Controls finite within the limits, states finite within the box of the reference."""
        u, x = self.s.controls, self.s.states
        lo, hi = np.array(self.p.u_min), np.array(self.p.u_max)
        assert np.all(np.isfinite(u)) and np.all(u >= lo - 1e-12) and np.all(u <= hi + 1e-12)
        assert np.all(np.isfinite(x))
        xr, _ = self.s.reference()
        err = np.abs(x - xr).reshape(self.p.N + 1, self.p.M, self.p.nx)
        pos = [i for i in range(self.p.nx) if i != self.p.heading]
        assert err[:, :, pos].max() <= factor * self.p.position_box

    def recovers(self, t=None) -> None:
        """A valid sample from where the workspace is: OK, a sane plan."""
        ok = self.codes.OK
        if t is not None:
            assert self.s.set_time(t) == ok
        assert self.s.preparation() == ok
        assert self.s.feedback(self.x0) in (ok, self.codes.CAPPED)
        self.plan_is_sane()
        assert np.isfinite(self.s.cost) and np.isfinite(self.s.kkt)


@pytest.fixture
def raw(pkg):
    return Raw(pkg)


def test_set_time_refuses_non_finite_and_far_times(raw):
    c = raw.codes
    raw.started()
    for t, want in ((NAN, c.NOT_FINITE), (INF, c.NOT_FINITE), (-INF, c.NOT_FINITE),
                    (2 * raw.p.max_time, c.OUT_OF_RANGE), (-1e300, c.OUT_OF_RANGE)):
        raw.refused(want, "set_time", t)
    raw.recovers(t=0.05)   # a resync by half a sample: no re-initialisation needed
    assert raw.s.time == pytest.approx(0.05)


@pytest.mark.parametrize("bad", [1e-310, 1e150, -1.0, 0.0, 0.4, NAN, INF])
def test_set_row_distances_refuses_outside_its_box(raw, bad):
    c = raw.codes
    raw.started()
    d = np.array(raw.p.row_distances, dtype=float)
    d[-1] = bad
    cd, _keep = raw.vec(d)
    raw.refused(c.NOT_FINITE if not np.isfinite(bad) else c.OUT_OF_RANGE, "set_row_distances", cd)
    with pytest.raises(SolverError):
        raw.s.set_row_distances(d)
    raw.recovers()
    ok_d = np.array(raw.p.row_distances) + raw.p.max_row_margin   # the box's edge is accepted
    raw.s.set_row_distances(ok_d)
    raw.recovers()


@pytest.mark.parametrize("value", [1e300, 1e6, 1e15, -1e9, NAN, INF])
def test_states_outside_the_box_are_refused_by_every_call(raw, value):
    c = raw.codes
    want = c.OUT_OF_RANGE if np.isfinite(value) else c.NOT_FINITE
    bad = raw.x0.copy()
    bad[3] = value   # robot B's x
    cb, _keep = raw.vec(bad)
    u, _u = raw.vec(np.zeros(raw.p.M * raw.p.nu))
    xn, _x = raw.vec(np.zeros(raw.p.M * raw.p.nx))
    raw.call("init", raw.ws)
    raw.refused(want, "initialize", cb, 0.0)
    raw.refused(want, "solve_to", cb, 0.0, 10, 1e-6)
    raw.refused(want, "solve", cb, 0.0)
    raw.started()
    raw.refused(want, "feedback", cb)
    raw.refused(want, "iterate", cb)
    before = _x.copy()
    assert raw.call("simulate", raw.ws, cb, u, 0.0, xn) == want
    assert np.array_equal(_x, before)   # the output untouched
    raw.recovers()   # the same preparation serves the valid state


def test_headings_need_only_be_finite_and_near_their_turns(raw):
    c = raw.codes
    bad = raw.x0.copy()
    bad[2] = NAN
    raw.call("init", raw.ws)
    raw.refused(c.NOT_FINITE, "initialize", raw.vec(bad)[0], 0.0)
    bad[2] = 20.0 * np.pi   # ten turns: a valid heading
    assert raw.s.initialize(bad, 0.0) == c.OK


def test_a_controller_used_before_initialize_is_refused(raw):
    c = raw.codes
    raw.call("init", raw.ws)
    cx, _keep = raw.vec(raw.x0)
    raw.refused(c.NOT_INITIALIZED, "preparation")
    raw.refused(c.NOT_INITIALIZED, "feedback", cx)
    raw.refused(c.NOT_INITIALIZED, "iterate", cx)
    raw.refused(c.NOT_INITIALIZED, "shift")
    raw.refused(c.NOT_INITIALIZED, "set_time", 1.0)
    raw.started()
    raw.recovers()


def test_iteration_limits_and_tolerances_are_checked(raw):
    c = raw.codes
    raw.call("init", raw.ws)
    cx, _keep = raw.vec(raw.x0)
    for max_iter, tol in ((INT_MAX, 1e-6), (0, 1e-6), (-5, 1e-6),
                          (raw.p.max_solve_iter + 1, 1e-6), (10, NAN), (10, 0.0), (10, -1.0),
                          (10, INF)):
        raw.refused(c.BAD_ARGUMENT, "solve_to", cx, 0.0, max_iter, tol)
    for it, tol, cap in ((0, 1e-4, 0), (101, 1e-4, 0), (1, NAN, 0), (1, 0.0, 0), (1, INF, 0),
                         (1, 1e-4, -1), (1, 1e-4, raw.p.max_qp_cap + 1)):
        raw.refused(c.BAD_ARGUMENT, "set_options", it, tol, cap)
    iterations = raw.s.iterations
    with pytest.raises(SolverError):
        raw.s.set_options(iterations=0)
    assert raw.s.iterations == iterations   # the wrapper's copy unchanged too
    res = raw.s.solve(raw.x0, 0.0, max_iter=raw.p.max_solve_iter, tol=1e-8)
    assert res["status"] == c.OK and np.all(np.isfinite(res["u"]))
    raw.s.set_options(iterations=3, kkt_tolerance=1e-6, qp_cap=50)
    raw.started()
    raw.recovers()


def test_null_pointers_are_a_status_not_a_crash(raw):
    c, NULL = raw.codes, raw.ffi.NULL
    cx, _keep = raw.vec(raw.x0)
    out, _o = raw.vec(np.zeros((raw.p.N + 1) * raw.p.M * raw.p.nx))
    for name, args in (("initialize", (cx, 0.0)), ("preparation", ()), ("feedback", (cx,)),
                       ("iterate", (cx,)), ("solve", (cx, 0.0)), ("solve_to", (cx, 0.0, 5, 1e-6)),
                       ("set_time", (0.0,)), ("set_options", (1, 1e-4, 0)), ("shift", ()),
                       ("set_row_distances", (cx,))):
        assert raw.call(name, NULL, *args) == c.NULL_ARGUMENT, name
    raw.call("init", NULL)
    raw.call("get", NULL, out, out, out)
    raw.call("get_reference", NULL, out, out)
    assert raw.call("status", NULL) == c.NULL_ARGUMENT
    assert np.isnan(raw.call("time", NULL)) and np.isnan(raw.call("cost", NULL))
    assert raw.call("active_set", NULL, NULL) == 0
    raw.call("init", raw.ws)
    raw.refused(c.NULL_ARGUMENT, "initialize", NULL, 0.0)
    raw.refused(c.NULL_ARGUMENT, "solve_to", NULL, 0.0, 5, 1e-6)
    raw.refused(c.NULL_ARGUMENT, "set_row_distances", NULL)
    raw.started()
    raw.refused(c.NULL_ARGUMENT, "feedback", NULL)
    raw.refused(c.NULL_ARGUMENT, "plan_state", 0, NULL)
    assert raw.call("simulate", raw.ws, cx, NULL, 0.0, out) == c.NULL_ARGUMENT
    raw.call("get", raw.ws, NULL, NULL, NULL)   # the getters' outputs may be NULL
    raw.recovers()


def _tracking_loop(raw, steps, hostile_at=()):
    """RTI with the solver's own model as the plant, hostile calls at the samples given.
    Returns the mean position error of the first sample and over the last quarter."""
    c, s, p = raw.codes, raw.s, raw.p
    x, dt = raw.x0.copy(), p.dt
    raw.started()
    errors = []
    for k in range(steps):
        t = k * dt
        if k in hostile_at:
            raw.refused(c.NOT_FINITE, "set_time", NAN)
            raw.refused(c.OUT_OF_RANGE, "set_row_distances", raw.vec(np.full(p.nc_stage, 1e150))[0])
            raw.refused(c.OUT_OF_RANGE, "feedback", raw.vec(x + 1e6)[0])
        assert c.succeeded(s.feedback(x))
        u = s.u0
        assert np.all(np.isfinite(u))
        x = s.simulate(x, u, t)
        assert s.shift() == c.OK and s.preparation() == c.OK
        xr, _ = s.reference_at(t + dt)
        e = (x - xr).reshape(p.M, p.nx)[:, :2]
        errors.append(np.linalg.norm(e, axis=1).mean())
    return errors[0], float(np.mean(errors[-steps // 4:]))


def test_the_loop_tracks_after_rejected_inputs(raw):
    first, clean = _tracking_loop(raw, 80)
    _, hostile = _tracking_loop(Raw(raw.s.package), 80, hostile_at=(5, 6, 20, 50))
    assert hostile == clean   # the refusals changed nothing: the same loop to the last bit
    assert clean < 0.4 * first   # and it tracks (this spec's heavy R makes it slow)


def test_random_hostile_call_sequence(raw):
    """A fixed-seed mix of valid and hostile calls (NaN, inf, huge, negative, NULL, wrong
    order): a refusal changes no byte, a status 0 never comes with an insane plan, and valid
    calls afterwards succeed."""
    c, s, p, ffi = raw.codes, raw.s, raw.p, raw.ffi
    rng = np.random.default_rng(20240611)
    refusals = {c.NOT_FINITE, c.OUT_OF_RANGE, c.BAD_ARGUMENT, c.NULL_ARGUMENT,
                c.NOT_INITIALIZED, c.NOT_PREPARED}
    hostile = [NAN, INF, -INF, 1e300, -1e15, 1e6, 1e-310, 0.0, -1.0]
    mnx = p.M * p.nx
    keep = []   # the buffers cffi points into

    def ptr(values):
        if rng.random() < 0.05:
            return ffi.NULL
        cv, arr = raw.vec(values)
        keep.append(arr)
        return cv

    def state():
        x = raw.x0 + rng.normal(0.0, 0.3, mnx)
        if rng.random() < 0.4:
            x[rng.integers(mnx)] = hostile[rng.integers(len(hostile))]
        return ptr(x)

    def number(valid):
        return hostile[rng.integers(len(hostile))] if rng.random() < 0.4 else valid

    t = 0.0
    calls = {
        "initialize": lambda: (state(), number(t)),
        "preparation": lambda: (),
        "feedback": lambda: (state(),),
        "iterate": lambda: (state(),),
        "shift": lambda: (),
        "set_time": lambda: (number(t + rng.normal(0, 0.05)),),
        "set_row_distances": lambda: (ptr([number(d + 0.1) for d in p.row_distances]),),
        "set_options": lambda: (int(rng.choice([0, 1, 2, 101, -3, INT_MAX])),
                                number(1e-4), int(rng.choice([0, 5, -1, 50]))),
        "solve_to": lambda: (state(), number(t), int(rng.choice([1, 5, 0, -1, INT_MAX])),
                             number(1e-4)),
    }
    names = sorted(calls)
    seen = set()
    raw.call("init", raw.ws)
    for _ in range(400):
        name = names[rng.integers(len(names))]
        args = calls[name]()
        before = raw.bytes()
        status = int(raw.call(name, raw.ws, *args))
        seen.add(status)
        if status in refusals:
            assert raw.bytes() == before, (name, status)
        elif c.succeeded(status) and name in ("initialize", "feedback", "iterate", "solve_to"):
            raw.plan_is_sane(factor=2.0)
        t = s.time if np.isfinite(s.time) else 0.0
        keep.clear()
    assert {c.OK, c.NOT_FINITE, c.OUT_OF_RANGE, c.BAD_ARGUMENT, c.NULL_ARGUMENT} <= seen
    # valid data afterwards: a plan without re-initialisation, then a clean loop
    if s.set_time(0.0) == c.NOT_INITIALIZED:   # never initialised in the sequence
        assert s.initialize(raw.x0, 0.0) == c.OK
    raw.recovers(t=0.0)   # no re-initialisation: a resync and a sample suffice
    assert raw.call("set_options", raw.ws, 1, p.kkt_tolerance, 0) == c.OK
    first, last = _tracking_loop(raw, 80)
    assert last < 0.4 * first
