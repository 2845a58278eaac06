"""The generated team NMPC: against an independent CasADi+IPOPT NLP, in the station's closed loop
with true states (Problems S and E, five robots), soft constraints, failure handling, the C
rules."""

from __future__ import annotations

import copy
import re
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from conftest import SMALL_GROUND, write_spec

from mrsgen.codegen import generate
from mrsgen.codegen.compiler import compile_object
from mrsgen.runtime import build
from mrsgen.spec import load_spec

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SIM = EXAMPLES / "paper_sim.yaml"
SIM2 = EXAMPLES / "paper_sim_case2.yaml"
EXPERIMENT = EXAMPLES / "paper_experiment.yaml"


# ---------------------------------------------------------------- an independent NLP (Problem S)
# Written from the paper (eq. 1-3, 7-12, Table 2), not from mrsgen.model / mrsgen.problems.

def _problem_s_references(t):
    """Case 1 paths of R1..R3 as CasADi expressions of t."""
    s, c = ca.sin, ca.cos
    return [(4 + 1.5 * s(0.22 * t), 1.5 * c(0.22 * t), 0.5 + 0 * t),
            (2 + 1.5 * s(0.13 * t), -1 + 1.5 * c(0.13 * t), 0.5 + 0 * t),
            (2 + 1.5 * s(0.14 * t), 0.5 + 1.5 * c(0.14 * t), 0.5 + 0 * t)]


def turn_price(v, dt=0.2):
    """The "reach" formulation's price of the turn, from its model: turning in place at the wz
    limit 0.7 for |e| / 0.7 while the reference moves on at v, then catching up at vx = 0.6 (R 25
    on vx and wz, Q 10 on the position): a1 |e| + a3 |e|^3, matched at e = pi by c |e|^3."""
    w, u, r, q = 0.7, 0.6, 25.0, 10.0
    a1 = (r * w**2 + r * v * u) / (w * dt)
    a3 = q * v**2 * u / (3 * dt * w**3 * ca.fmax(u - v, 0.1 * u))
    return a3 + a1 / np.pi**2


class IndependentNlp:
    """Problem S case 1 (observer xi = [0.1, 0, 0]) as a multiple-shooting NLP for IPOPT;
    reach=True adds the turn's price at the last stage and saturates the tangent's rate in the
    reference at the 0.7 rad/s turn limit (rate / (1 + (rate / 0.7)^4)^(1/4)). The heading
    errors are measured from the reference headings made continuous over the horizon, moved by
    the whole turns between x0's headings and the first ones (a plan pays for the long way)."""

    def __init__(self, N=20, dt=0.2, reach=False):
        self.N, self.dt, self.M = N, dt, 3
        vb = 0.1
        t = ca.SX.sym("t")
        refs = []
        for xr, yr, zr in _problem_s_references(t):
            cx = ca.jacobian(xr, t) + vb
            cy = ca.jacobian(yr, t)
            phir = ca.atan2(cy, cx)
            rate = ca.jacobian(phir, t)
            if reach:
                rate = rate / (1 + (rate / 0.7) ** 4) ** 0.25
            state = ca.vertcat(xr, yr, zr, phir)
            speeds = ca.vertcat(ca.sqrt(cx**2 + cy**2), ca.jacobian(zr, t), rate)
            refs.append(ca.Function("ref", [t], [state, speeds]))
        self.refs = refs

        def step(x, u):
            return ca.vertcat(x[0] + dt * (u[0] * ca.cos(x[3]) - vb),
                              x[1] + dt * (u[0] * ca.sin(x[3])),
                              x[2] + dt * u[1],
                              x[3] + dt * u[2])
        self.step = step
        Q = np.array([10.0, 10, 10, 0.1])
        R = np.array([25.0, 25, 25])
        P = 5 * Q
        X = ca.SX.sym("X", 12, N + 1)
        U = ca.SX.sym("U", 9, N)
        par = ca.SX.sym("p", 12 + 12 * (N + 1) + 9 * N)
        x0, Xr, Ur = par[:12], ca.reshape(par[12:12 + 12 * (N + 1)], 12, N + 1), \
            ca.reshape(par[12 + 12 * (N + 1):], 9, N)
        J, g, lbg, ubg = 0, [X[:, 0] - x0], [0.0] * 12, [0.0] * 12
        for k in range(N):
            for i in range(3):
                eu = U[3 * i:3 * i + 3, k] - Ur[3 * i:3 * i + 3, k]
                J += ca.dot(R * eu, eu)
                g.append(step(X[4 * i:4 * i + 4, k], U[3 * i:3 * i + 3, k])
                         - X[4 * i:4 * i + 4, k + 1])
                lbg += [0.0] * 4
                ubg += [0.0] * 4
        for k in range(1, N + 1):
            W = P if k == N else Q
            for i in range(3):
                e = X[4 * i:4 * i + 4, k] - Xr[4 * i:4 * i + 4, k]
                J += ca.dot(W * e, e)
                if reach and k == N:
                    J += turn_price(Ur[3 * i, N - 1], dt) * ca.fabs(e[3]) ** 3
            pos = [X[4 * i:4 * i + 3, k] for i in range(3)]
            for a, b in ((0, 1), (0, 2), (1, 2)):
                d = pos[a] - pos[b]
                g.append(1 - ca.dot(d, d) / (4 * 0.225**2))
                lbg.append(-np.inf)
                ubg.append(0.0)
            for a in range(3):
                g.append(1 - ca.dot(pos[a], pos[a]) / (0.225 + 0.3) ** 2)
                lbg.append(-np.inf)
                ubg.append(0.0)
        nlp = {"x": ca.vertcat(ca.vec(X), ca.vec(U)), "f": J, "g": ca.vertcat(*g), "p": par}
        self.solver = ca.nlpsol("independent", "ipopt", nlp, {
            "print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes",
            "ipopt.tol": 1e-12, "ipopt.acceptable_tol": 1e-12,
            "ipopt.bound_relax_factor": 0.0, "ipopt.max_iter": 1000})
        self.lbg, self.ubg = lbg, ubg
        self.lo = np.tile([-0.25, -0.25, -0.7], 3)
        self.hi = np.tile([0.6, 0.6, 0.7], 3)
        self.cost = ca.Function("J", [nlp["x"], par], [J])

    def solve(self, x0, t, U_init=None):
        N, dt = self.N, self.dt
        Xr = np.zeros((12, N + 1))
        Ur = np.zeros((9, N))
        for k in range(N + 1):
            for i, ref in enumerate(self.refs):
                xr, ur = ref(t + k * dt)
                Xr[4 * i:4 * i + 4, k] = np.array(xr).ravel()
                if k < N:
                    Ur[3 * i:3 * i + 3, k] = np.array(ur).ravel()
        for i in range(3):   # headings continuous, on the branch of x0's
            h = np.unwrap(Xr[4 * i + 3])
            Xr[4 * i + 3] = h + 2 * np.pi * np.round((x0[4 * i + 3] - h[0]) / (2 * np.pi))
        # initial guess: reference speeds (clipped), the states they produce from x0
        U0 = np.clip(Ur, self.lo[:, None], self.hi[:, None]) if U_init is None else U_init.T
        X0 = np.zeros((12, N + 1))
        X0[:, 0] = x0
        for k in range(N):
            for i in range(3):
                X0[4 * i:4 * i + 4, k + 1] = np.array(
                    self.step(X0[4 * i:4 * i + 4, k], U0[3 * i:3 * i + 3, k])).ravel()
        nX = 12 * (N + 1)
        lbx = np.concatenate([np.full(nX, -np.inf), np.tile(self.lo, N)])
        ubx = np.concatenate([np.full(nX, np.inf), np.tile(self.hi, N)])
        p = np.concatenate([x0, Xr.ravel(order="F"), Ur.ravel(order="F")])
        sol = self.solver(x0=np.concatenate([X0.ravel(order="F"), U0.ravel(order="F")]),
                          p=p, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg)
        assert self.solver.stats()["success"], self.solver.stats()["return_status"]
        w = np.array(sol["x"]).ravel()
        U = w[nX:].reshape((9, N), order="F").T
        return U, float(sol["f"])


# ---------------------------------------------------------------- helpers

def _initial(spec):
    return np.array([[r.initial[n] for n in _states(spec)] for r in spec.observed])


def _states(spec):
    return ("x", "y", "z", "phi") if spec.observed[0].kind == "aerial" else ("x", "y", "phi")


def _plant(spec):
    """Exact Euler plant of eq. 1-3 (independent of the generated code), team state (M, nx)."""
    obs = spec.observer.speeds
    vb = [float(obs.get(n, 0.0)) for n in ("vx", "vy", "vz", "wz")]
    aerial = spec.observed[0].kind == "aerial"
    dt = spec.dt

    def step(X, U):
        X = X.copy()
        if aerial:
            x, y, z, ph = X.T
            vx, vz, wz = U.T
        else:
            x, y, ph = X.T
            vx, wz = U.T
            z = vz = None
        nx_ = x + dt * (vx * np.cos(ph) - vb[0] + y * vb[3])
        ny_ = y + dt * (vx * np.sin(ph) - vb[1] - x * vb[3])
        nph = ph + dt * (wz - vb[3])
        if aerial:
            return np.stack([nx_, ny_, z + dt * (vz - vb[2]), nph], axis=1)
        return np.stack([nx_, ny_, nph], axis=1)
    return step


class TrueStateLoop:
    """The station's RTI with true state feedback; the plant is _plant (independent)."""

    def __init__(self, pkg, spec, iterations=1, qp_cap=None):
        self.station = pkg.station(estimate="external")
        self.solver = self.station.nmpc
        self.solver.set_options(iterations=iterations, qp_cap=qp_cap)
        self.step = _plant(spec)
        self.qp_iter, self.gn_iter = [], []

    def control(self, X, t):
        U = self.station.step_with_states(t, X)
        self.qp_iter.append(self.solver.qp_iterations)
        self.gn_iter.append(self.solver.gn_iterations)
        self.station.prepare()
        return U


def _closed_loop(pkg, spec, steps=None, iterations=1):
    """RTI with true state feedback. Returns min pair distance, min observer distance,
    mean position error over the last third, failures and the loop (its `qp_iter`: the QP
    iterations of every step)."""
    loop = TrueStateLoop(pkg, spec, iterations)
    solver = loop.solver
    X = _initial(spec)
    npos = 3 if spec.observed[0].kind == "aerial" else 2
    M = len(spec.observed)
    steps = steps or spec.steps
    dmin, omin, errors = np.inf, np.inf, []
    lo = np.array(solver.problem.u_min).reshape(M, -1)
    hi = np.array(solver.problem.u_max).reshape(M, -1)
    for k in range(steps):
        t = k * spec.dt
        U = loop.control(X, t)
        assert np.all(np.isfinite(U)) and np.all(U >= lo - 1e-12) and np.all(U <= hi + 1e-12)
        X = loop.step(X, U)
        P = X[:, :npos]
        for a in range(M):
            for b in range(a + 1, M):
                dmin = min(dmin, np.linalg.norm(P[a] - P[b]))
        omin = min(omin, np.linalg.norm(P, axis=1).min())
        # the solver's plan time is now t + dt: stage 0 of its reference is the reference at t+dt
        xr, _ = solver.reference()
        R = xr[0].reshape(M, -1)[:, :npos]
        errors.append(np.linalg.norm(P - R, axis=1).mean())
    errors = np.array(errors)
    return dmin, omin, errors[2 * len(errors) // 3:].mean(), loop.station.control_failures, loop


@pytest.fixture(scope="module")
def sim_pkg():
    return build(SIM)


# ---------------------------------------------------------------- 1. against IPOPT

@pytest.mark.parametrize("formulation", ["paper", "reach"])
def test_iterated_matches_independent_ipopt(sim_pkg, tmp_path, formulation):
    """Converged, the generated NMPC equals IPOPT on the paper's NLP (formulation "paper") and
    on the NLP with the turn's price (the default), written independently here."""
    if formulation == "paper":
        path = tmp_path / "paper.yaml"
        path.write_text(SIM.read_text().replace("  terminal_scale: 5 ",
                                                "  formulation: paper\n  terminal_scale: 5 "))
        sim_pkg = build(path)
        assert sim_pkg.nmpc().problem.turn_price == ((0.0,) * 4,) * 3
    spec = sim_pkg.spec
    ref = IndependentNlp(spec.controller.horizon, spec.dt, reach=formulation == "reach")
    loop = TrueStateLoop(sim_pkg, spec, qp_cap=10_000)  # the states of the RTI loop, uncapped
    exact = sim_pkg.nmpc()
    ok = sim_pkg.status.OK
    nq = exact.problem.nq
    X = _initial(spec)
    checked, pair_active = [], False
    # the initial state, two on the way, and five around the R1-R2 / R1-R3 meetings (pair
    # constraints active, robots head-on at z = 0.5: the z -> 1 - z symmetric optima)
    for k in range(96):
        t = k * spec.dt
        if k in (0, 10, 40, 75, 77, 81, 93, 95):
            res = exact.solve(X.reshape(-1), t, max_iter=300, tol=1e-10)
            assert res["status"] == ok, (k, res["status"])
            assert res["kkt"] < spec.solver.kkt_tolerance
            U_ip, cost_ip = ref.solve(X.reshape(-1), t)
            err = np.abs(res["u"] - U_ip).max()
            if err > 1e-5:
                # z -> 1 - z symmetry (robots meeting at z ~ 0.5): two optima of equal cost.
                # Same cost, and IPOPT started from ours stays at ours (a local optimum).
                assert abs(res["cost"] - cost_ip) < 1e-6 * max(1.0, cost_ip)
                assert np.abs(res["u"][:, 1::3] + U_ip[:, 1::3]).max() < 1e-2  # mirrored vz
                U_ip, cost_ip = ref.solve(X.reshape(-1), t, U_init=res["u"])
                err = np.abs(res["u"] - U_ip).max()
            assert err < 1e-5, (k, err)
            assert abs(res["cost"] - cost_ip) < 1e-6 * max(1.0, cost_ip)
            rows = [c - 2 * nq for c in exact.active_set if c >= 2 * nq]
            pair_active |= any(r % exact.problem.nc_stage < 3 for r in rows)
            checked.append(k)
        U = loop.control(X, t)
        X = loop.step(X, U)
    assert len(checked) == 8
    assert pair_active, "no checked instance had an active pair constraint"


# ---------------------------------------------------------------- 2. closed loops

@pytest.mark.parametrize("path", [SIM, SIM2], ids=["case1", "case2"])
def test_closed_loop_problem_s(path):
    spec = load_spec(path)
    pkg = build(spec)
    dmin, omin, steady, failures, loop = _closed_loop(pkg, spec)
    assert failures == 0
    assert dmin >= 0.45 - 1e-3
    assert omin >= 0.525 - 1e-3
    assert steady < 0.05
    # warm start from the shifted active set: most samples need no QP iteration at all
    assert np.median(loop.qp_iter) <= 1


def test_iterated_mode_controller(sim_pkg):
    """solver.iterations = 10: Gauss-Newton steps per sample until the KKT residual is small."""
    spec = sim_pkg.spec
    dmin, omin, steady, failures, loop = _closed_loop(sim_pkg, spec, iterations=10)
    assert failures == 0
    assert dmin >= 0.45 - 1e-3 and omin >= 0.525 - 1e-3
    assert max(loop.gn_iter) <= 10 and np.median(loop.gn_iter) <= 3
    assert steady < 0.05
    assert loop.solver.kkt < spec.solver.kkt_tolerance


def test_closed_loop_problem_e():
    spec = load_spec(EXPERIMENT)
    pkg = build(spec)
    dmin, omin, steady, failures, _ = _closed_loop(pkg, spec)
    assert failures == 0
    assert dmin >= 1.0 - 1e-3
    assert omin >= 0.8 - 1e-3
    assert steady < 0.05


FIVE = """
name: five
dt: 0.2
duration: 40.0
observer: {{kind: aerial, holonomic: false, speeds: {{vx: 0.1, vz: 0.0, wz: 0.0}}}}
observed:
{robots}
sensors:
  range_sigma: 0.0167
  bearing_sigma: 0.0175
  elevation_sigma: 0.0175
  odometry_sigma: {{vx: 0.01, vz: 0.01, wz: 0.0873}}
  observer_odometry_sigma: {{vx: 0.01, vz: 0.01, wz: 0.0873}}
controller:
  horizon: 15
  Q: [10, 10, 10, 0.1]
  R: [25, 25, 25]
  terminal_scale: 5
  collision: {{robot_radius: 0.225, observer_radius: 0.3, mode: {mode}}}
solver: {{integrator: {integrator}, iterations: 1, kkt_tolerance: 1.0e-4}}
"""


def _five_spec(tmp_path, mode="hard", integrator="euler"):
    robots = []
    for i in range(5):
        a = 2 * np.pi * i / 5
        cx, cy = 3 + 0.8 * np.cos(a), 0.8 * np.sin(a)
        w = 0.1 + 0.02 * i
        robots.append(
            f"  - name: R{i + 1}\n    kind: aerial\n    holonomic: false\n"
            f"    initial: {{x: {2.5 + 0.6 * np.cos(a):.3f}, y: {0.6 * np.sin(a):.3f}, "
            f"z: 0.0, phi: 0.0}}\n"
            f"    reference: {{x: \"{cx:.3f} + 1.2*sin({w}*t)\", "
            f"y: \"{cy:.3f} + 1.2*cos({w}*t)\", z: \"0.5\"}}\n"
            f"    limits: {{vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}}")
    path = tmp_path / f"five_{mode}_{integrator}.yaml"
    path.write_text(FIVE.format(robots="\n".join(robots), mode=mode, integrator=integrator))
    return load_spec(path)


def test_five_robots_collision_free(tmp_path):
    spec = _five_spec(tmp_path)
    pkg = build(spec)
    assert pkg.nmpc().problem.M == 5
    dmin, omin, _, failures, _ = _closed_loop(pkg, spec)
    assert failures == 0
    assert dmin >= 0.45 - 1e-3
    assert omin >= 0.525 - 1e-3


@pytest.mark.parametrize("formulation", ["reach", "paper"])
def test_any_start_heading_reaches_the_path(tmp_path, formulation):
    """Two ground robots, NC = 10 (2 s: shorter than a U-turn and the catch-up), started at 4
    headings over the circle, true states fed back. With the turn's price (the default) each
    robot reaches and tracks its path from every start; the paper's NLP leaves a robot that
    started facing away driving along its path backwards or circling."""
    from mrsgen.study.campaign import campaign

    data = copy.deepcopy(SMALL_GROUND)
    data.update(dt=0.2, duration=40.0)
    data["controller"].update(horizon=10, formulation=formulation)
    second = copy.deepcopy(data["observed"][0])
    second.update(name="B", initial={"x": 1.2, "y": -1.5, "phi": 0.0},
                  reference={"x": "2 + sin(0.2*t)", "y": "-1.5 + cos(0.2*t)"})
    data["observed"].append(second)
    spec = write_spec(tmp_path / "anystart.yaml", data)
    report = campaign(spec, 1, headings=4, workers=1, estimator="truth", out_dir=tmp_path / "c",
                      progress=False)
    worst = [run["worst_tracking_m"] for run in report["runs"]]
    assert report["summary"]["solver_failures"] == 0
    assert report["summary"]["min_pair_distance_m"] >= 2 * 0.3 - 1e-3
    if formulation == "reach":
        assert max(worst) <= 0.1, worst
    else:
        assert max(worst) > 0.5, worst


@pytest.fixture(scope="module")
def lone_pkgs(tmp_path_factory):
    """One ground nonholonomic robot (NC = 10), in both formulations."""
    out = {}
    for formulation in ("reach", "paper"):
        data = copy.deepcopy(SMALL_GROUND)
        data.update(name=f"lone_{formulation}", dt=0.2)
        data["controller"].update(formulation=formulation)
        out[formulation] = build(write_spec(tmp_path_factory.mktemp(formulation) / "lone.yaml",
                                            data))
    return out


def _on_path_facing_away(pkg, t=0.0):
    xr, _ = pkg.nmpc().reference_at(t)
    x = xr.copy()
    x[2] += np.pi
    return x


def test_a_robot_facing_away_starts_with_a_turn(lone_pkgs):
    """initialize prices the turn in place against the reference speeds on the problem's own
    cost: on its path but facing away, the robot turns first (formulation reach); the paper's
    NLP starts from the reference speeds as before."""
    pkg = lone_pkgs["reach"]
    s = pkg.nmpc()
    assert s.initialize(_on_path_facing_away(pkg), 0.0) == pkg.status.OK
    vx, wz = s.controls[0]
    assert vx == 0.0 and abs(wz) == pytest.approx(0.7)
    paper = lone_pkgs["paper"]
    s = paper.nmpc()
    s.initialize(_on_path_facing_away(paper), 0.0)
    _, ur = s.reference_at(0.0)
    np.testing.assert_allclose(s.controls[0], np.clip(ur, [-0.25, -0.7], [0.6, 0.7]))


def test_a_plan_that_defers_its_turn_is_restarted_with_one(lone_pkgs):
    """A plan made for a robot facing its path, fed a state facing away (an estimate that
    settled in the other basin), drives it backwards and defers the turn to the horizon's tail
    each sample; restart_turns replaces it by a turn in place, once, and drops the working set."""
    pkg = lone_pkgs["reach"]
    s = pkg.nmpc()
    xr, _ = s.reference_at(0.0)
    assert s.initialize(xr, 0.0) == pkg.status.OK
    assert s.restart_turns() == 0                 # facing its path: nothing to restart
    s.preparation()
    s.feedback(_on_path_facing_away(pkg))
    s.shift()
    assert s.restart_turns() == 1
    vx, wz = s.controls[0]
    assert vx == 0.0 and abs(wz) == pytest.approx(0.7)
    assert s.active_set.size == 0
    assert s.restart_turns() == 0                 # the turn is the plan now
    assert s.preparation() == pkg.status.OK


def test_a_heading_is_an_angle_and_a_plan_pays_for_the_long_way_round(lone_pkgs):
    """Whole turns of the state's heading change nothing (the errors are measured on its
    branch); a heading error is measured continuously along the plan, so the converged plan
    from 0.1 rad off turns back by 0.1 rad, not on around by 2 pi - 0.1."""
    pkg = lone_pkgs["reach"]
    xr, _ = pkg.nmpc().reference_at(1.0)
    x = xr.copy()
    x[2] += 0.1
    a = pkg.nmpc().solve(x, 1.0)
    x[2] += 6 * np.pi
    b = pkg.nmpc().solve(x, 1.0)
    np.testing.assert_allclose(b["u"], a["u"], atol=1e-9)
    np.testing.assert_allclose(b["x"][:, 2] - 6 * np.pi, a["x"][:, 2], atol=1e-9)
    assert np.all(np.abs(a["x"][:, 2] - xr[2]) < 0.2)   # it never turned the long way


# ---------------------------------------------------------------- 3. soft mode and failures

def test_soft_mode_runs_and_relaxes(tmp_path):
    text = SIM.read_text().replace("mode: hard", "mode: soft, soft_weight: 1000")
    path = tmp_path / "soft.yaml"
    path.write_text(text)
    spec = load_spec(path)
    pkg = build(spec)
    assert pkg.nmpc().problem.soft
    dmin, omin, steady, failures, _ = _closed_loop(pkg, spec, steps=150)
    assert failures == 0
    assert dmin >= 0.45 - 5e-3 and omin >= 0.525 - 5e-3
    # robots on top of each other: hard constraints cannot hold, the soft QP still solves
    s = pkg.nmpc(qp_cap=10_000)
    X = _initial(spec)
    X[1, :3] = X[0, :3] + [0.05, 0.0, 0.0]
    s.initialize(X.reshape(-1), 0.0)
    assert s.preparation() == pkg.status.OK
    assert s.feedback(X.reshape(-1)) == pkg.status.OK
    assert np.all(np.isfinite(s.controls))


def _jump_next_to_r1(s, spec):
    """A prepared solver, and a team state where R2 jumped next to R1: no control keeps them
    2 rc apart within one step."""
    X = _initial(spec)
    ok = s.status_codes.OK
    s.initialize(X.reshape(-1), 0.0)
    assert s.preparation() == ok
    assert s.feedback(X.reshape(-1)) == ok
    s.shift()
    assert s.preparation() == ok
    X[1, :3] = X[0, :3] + [0.05, 0.0, 0.0]
    return X


def test_unreachable_rows_are_relaxed_in_one_qp(sim_pkg):
    """R2 jumped next to R1: no control keeps them 2 rc apart within one step. One feedback
    (the rows no control can meet asked for part of what the controls can do, then, with rows
    that cannot be met together, no worse than the plan): the plan does not bring them closer
    and separates them over the horizon."""
    spec = sim_pkg.spec
    s = sim_pkg.nmpc(iterations=1, qp_cap=10_000)
    X = _jump_next_to_r1(s, spec)
    assert s.relaxations == 0
    assert s.feedback(X.reshape(-1)) == sim_pkg.status.OK
    assert s.relaxations == 1
    d = lambda x: np.linalg.norm(x[0:3] - x[4:7])  # noqa: E731
    assert d(s.states[1]) >= d(X.reshape(-1)) - 1e-9
    assert d(s.states[-1]) > 2 * d(X.reshape(-1))
    u = s.controls.reshape(-1, 3, 3)
    assert np.all(u >= np.array(s.problem.u_min).reshape(3, 3) - 1e-9)
    assert np.all(u <= np.array(s.problem.u_max).reshape(3, 3) + 1e-9)


def _violation(states, spec):
    """Summed collision violation max(0, h) of a plan's stages 1..N (eq. 11-12)."""
    col = spec.controller.collision
    p = states[1:].reshape(states.shape[0] - 1, 3, 4)[:, :, :3]
    v = 0.0
    for a, b in ((0, 1), (0, 2), (1, 2)):
        v += np.maximum(0.0, 1 - np.sum((p[:, a] - p[:, b]) ** 2, axis=1)
                        / (4 * col.robot_radius**2)).sum()
    for a in range(3):
        v += np.maximum(0.0, 1 - np.sum(p[:, a] ** 2, axis=1)
                        / (col.robot_radius + col.observer_radius) ** 2).sum()
    return v


def _rollout(s, x0, controls, t):
    """The states the controls (N, M*nu) produce from x0, by the solver's own model."""
    xs = [np.asarray(x0, float).reshape(-1)]
    for k, u in enumerate(controls):
        xs.append(s.simulate(xs[-1], u, t + k * s.problem.dt))
    return np.array(xs)


def test_the_cap_bounds_a_feedback_and_answers_safely(sim_pkg):
    """At most `cap` active-set changes: CAPPED (not a failure), the plan no worse than the
    shifted one."""
    spec = sim_pkg.spec
    codes = sim_pkg.status
    s = sim_pkg.nmpc(iterations=1, qp_cap=10_000)
    X = _jump_next_to_r1(s, spec)
    s.set_options(iterations=1, qp_cap=2)
    plan = s.controls.copy()
    shifted = _rollout(s, X, plan, s.time)
    assert s.feedback(X.reshape(-1)) == codes.CAPPED
    assert s.qp_iterations <= 2 and s.capped == 1
    assert np.allclose(s.states[0], X.reshape(-1)) and np.all(np.isfinite(s.states))
    if np.array_equal(s.controls, plan):  # the shifted plan, simulated from X
        np.testing.assert_allclose(s.states, shifted, rtol=0, atol=1e-12)
    else:  # the iterate: its controls, simulated from X, violate the rows no more
        mine = _rollout(s, X, s.controls.reshape(plan.shape), s.time)
        assert _violation(mine, spec) <= _violation(shifted, spec)
    # a state that is not finite is a failure: a status, the plan stays finite
    s.shift()
    assert s.preparation() == codes.OK
    bad = X.reshape(-1).copy()
    bad[0] = np.nan
    assert s.feedback(bad) == codes.NOT_FINITE
    assert np.all(np.isfinite(s.controls)) and np.all(np.isfinite(s.states))


def test_a_capped_loop_goes_on_and_a_failure_is_counted(sim_pkg):
    """The working set a capped QP reached goes on to the next sample: with 8 changes a
    feedback the loop converges within the transient; a failure is counted, capping is not."""
    spec = sim_pkg.spec
    codes = sim_pkg.status
    loop = TrueStateLoop(sim_pkg, spec, qp_cap=8)
    X = _initial(spec)
    statuses = []
    for k in range(60):
        X = loop.step(X, loop.control(X, k * spec.dt))
        statuses.append(loop.station.control_status)
    assert max(loop.qp_iter) <= 8
    assert codes.CAPPED in statuses[:5] and statuses[-30:] == [codes.OK] * 30
    assert loop.station.control_failures == 0 and loop.solver.capped == statuses.count(codes.CAPPED)
    bad = X.copy()
    bad[2, 0] = np.inf
    u = loop.station.step_with_states(60 * spec.dt, bad)
    assert loop.station.control_status == codes.NOT_FINITE and loop.station.control_failures == 1
    assert np.all(np.isfinite(u))
    assert np.all(u >= np.array(loop.solver.problem.u_min).reshape(3, 3) - 1e-12)
    assert np.all(u <= np.array(loop.solver.problem.u_max).reshape(3, 3) + 1e-12)


# ---------------------------------------------------------------- 4. the C rules

def _variant_text(name):
    """Spec texts covering the template's branches: hard/soft, Euler/RK4, aerial/ground,
    one robot with and without collision rows."""
    base = SIM.read_text()
    one = re.sub(r"  - name: R2.*?(?=\nsensors:)", "", base, flags=re.S)
    return {
        "sim": base,
        "soft_rk4": base.replace("mode: hard", "mode: soft").replace("euler", "rk4"),
        "experiment": EXPERIMENT.read_text(),
        "one_robot": one,
        "no_collision": one.replace("  collision: {robot_radius: 0.225, observer_radius: 0.3, "
                                    "mode: hard}\n", ""),
    }[name]


@pytest.mark.parametrize("variant", ["sim", "soft_rk4", "experiment", "one_robot",
                                     "no_collision"])
def test_generated_c_strict_and_allocation_free(tmp_path, variant):
    path = tmp_path / f"{variant}.yaml"
    path.write_text(_variant_text(variant))
    spec = load_spec(path)
    files = generate(spec, str(path))
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)   # board/, cmake/
        (tmp_path / name).write_text(text)
    prefix = f"{spec.name}_nmpc"
    src = tmp_path / f"{prefix}.c"
    obj = tmp_path / "nmpc.o"
    compile_object(src, obj, flags=("-O2",))
    out = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout
    undefined = {line.split()[-1] for line in out.splitlines() if " U " in line}
    assert not undefined & {"malloc", "free", "calloc", "realloc"}
    exported = [line.split()[-1] for line in out.splitlines() if " T " in line]
    assert exported and all(n.startswith(prefix + "_") for n in exported)
    assert not [line for line in out.splitlines() if " D " in line or " B " in line]  # no globals
    assert "printf" not in files[f"{prefix}.c"]
    assert generate(spec, str(path)) == files  # deterministic
