"""The generated team NMPC from Python, and its adapter to the simulation's controller protocol.

`Nmpc` wraps one workspace of the generated `<spec>_nmpc` solver (numpy in, numpy out; all the
numerics and timing happen in C). `NmpcController` runs it as a real-time iteration: feedback on
the new state, read the first control, shift, preparation for the next sample.
`nmpc_package(spec)` builds a package holding only the NMPC (and the runtime it needs), which is
what tests and benchmarks of the controller alone use.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from .codegen import _environment, runtime_files, write_package
from .compiler import FAST_FLAGS, build_shared, cache_root
from .model import team_models
from .problems.nmpc import nmpc_problem
from .runtime import CSolver, Package, _same_files
from .spec import Spec, load_spec

#: status codes of the generated NMPC (besides the QP's 1..4 and the linear algebra's 10, 11)
NOT_PREPARED = 20
NOT_CONVERGED = 21


class _NmpcPackage(Package):
    """A package of the NMPC alone (its problem is the only one the bindings know)."""

    def __init__(self, spec: Spec, directory: Path, library: Path, problem):
        import cffi

        from .runtime import CDEF_BLOCK

        self.spec, self.directory, self.library = spec, Path(directory), Path(library)
        self.problems = {problem.prefix: problem}
        self.ffi = cffi.FFI()
        decls = [f"typedef struct {problem.prefix} {problem.prefix};"]
        for header in sorted(self.directory.glob("*.h")):
            decls += CDEF_BLOCK.findall(header.read_text(encoding="utf-8"))
        self.ffi.cdef("\n".join(decls))
        self.lib = self.ffi.dlopen(str(self.library))


def nmpc_files(spec: Spec, source: str = "spec") -> dict[str, str]:
    """The NMPC's header and source and the runtime files, as codegen renders them."""
    env = _environment()
    rt = f"{spec.name}_"
    problem = nmpc_problem(spec, team_models(spec))
    ctx = {"source": Path(source).name, "rt": rt, "RT": rt.upper(), "spec": spec,
           "p": problem, "P": problem.prefix.upper()}
    files = runtime_files(rt)
    for ext in ("h", "c"):
        files[f"{problem.prefix}.{ext}"] = env.get_template(f"nmpc.{ext}.j2").render(ctx)
    return files


def nmpc_package(spec: Spec | str | Path, flags: tuple[str, ...] = FAST_FLAGS) -> Package:
    """Generate, compile and load the NMPC of a spec alone (cached by content)."""
    source = "spec"
    if not isinstance(spec, Spec):
        source = str(spec)
        spec = load_spec(spec)
    files = nmpc_files(spec, source)
    digest = hashlib.sha256(repr(sorted(files.items())).encode()).hexdigest()[:24]
    out_dir = cache_root() / "packages" / f"{spec.name}-nmpc-{digest}"
    if not _same_files(out_dir, files):
        write_package(files, out_dir)
    problem = nmpc_problem(spec, team_models(spec))
    return _NmpcPackage(spec, out_dir, build_shared(out_dir, f"{spec.name}_nmpc", flags), problem)


class Nmpc(CSolver):
    """The generated team NMPC. Team vectors: robot-major (M*nx states, M*nu controls)."""

    def __init__(self, package: Package, prefix: str, iterations: int | None = None,
                 kkt_tolerance: float | None = None, qp_max_iter: int | None = None):
        super().__init__(package, prefix)
        self._fn("init")(self._ws)
        p = self.problem
        self.M, self.nx, self.nu, self.N = p.M, p.nx, p.nu, p.N
        self.mnx, self.mnu = p.M * p.nx, p.M * p.nu
        self.iterations = p.iterations if iterations is None else int(iterations)
        self.kkt_tolerance = p.kkt_tolerance if kkt_tolerance is None else float(kkt_tolerance)
        self._fn("set_options")(self._ws, self.iterations, self.kkt_tolerance,
                                int(qp_max_iter or 0))
        # buffers reused every call (no allocation per step)
        self._x0 = np.zeros(self.mnx)
        self._cx0 = self._ffi.from_buffer("double[]", self._x0)
        self._u0 = np.zeros(self.mnu)
        self._cu0 = self._ffi.from_buffer("double[]", self._u0)
        self._feedback = self._fn("feedback")
        self._iterate = self._fn("iterate")
        self._prep = self._fn("preparation")
        self._shift = self._fn("shift")
        self._get = self._fn("get")

    def _set_x0(self, x_team) -> None:
        self._x0[:] = np.asarray(x_team, dtype=np.float64).reshape(-1)

    # --- the RTI phases
    def initialize(self, x_team, t: float) -> int:
        self._set_x0(x_team)
        return int(self._fn("initialize")(self._ws, self._cx0, float(t)))

    def preparation(self) -> int:
        return int(self._prep(self._ws))

    def feedback(self, x_team) -> int:
        """One QP (RTI) or, with iterations > 1, up to that many Gauss-Newton steps."""
        self._set_x0(x_team)
        fn = self._iterate if self.iterations > 1 else self._feedback
        return int(fn(self._ws, self._cx0))

    def shift(self) -> None:
        self._shift(self._ws)

    def set_time(self, t: float) -> None:
        self._fn("set_time")(self._ws, float(t))

    # --- iterated to convergence
    def solve(self, x_team, t: float, max_iter: int = 200, tol: float | None = None) -> dict:
        """Iterated to convergence from scratch (KKT residual < tol, default the spec's)."""
        self._set_x0(x_team)
        tol = self.kkt_tolerance if tol is None else float(tol)
        status = int(self._fn("solve_to")(self._ws, self._cx0, float(t), int(max_iter), tol))
        return {"u": self.controls, "x": self.states, "cost": self.cost, "kkt": self.kkt,
                "status": status, "iterations": self.gn_iterations,
                "qp_iterations": self.qp_iterations}

    # --- results
    @property
    def u0(self) -> np.ndarray:
        self._get(self._ws, self._ffi.NULL, self._ffi.NULL, self._cu0)
        return self._u0.copy()

    @property
    def controls(self) -> np.ndarray:
        cu, u = self._out(self.N * self.mnu)
        self._get(self._ws, cu, self._ffi.NULL, self._ffi.NULL)
        return u.reshape(self.N, self.mnu)

    @property
    def states(self) -> np.ndarray:
        cx, x = self._out((self.N + 1) * self.mnx)
        self._get(self._ws, self._ffi.NULL, cx, self._ffi.NULL)
        return x.reshape(self.N + 1, self.mnx)

    def reference(self) -> tuple[np.ndarray, np.ndarray]:
        cx, x = self._out((self.N + 1) * self.mnx)
        cu, u = self._out(self.N * self.mnu)
        self._fn("get_reference")(self._ws, cx, cu)
        return x.reshape(self.N + 1, self.mnx), u.reshape(self.N, self.mnu)

    def simulate(self, x_team, u_team, t: float) -> np.ndarray:
        """One step of the team model (the plant of a simulation with the solver's model)."""
        cx, _a = self._vec(x_team, self.mnx)
        cu, _b = self._vec(u_team, self.mnu)
        cn, xn = self._out(self.mnx)
        self._fn("simulate")(self._ws, cx, cu, float(t), cn)
        return xn

    @property
    def active_set(self) -> np.ndarray:
        p = self.problem
        codes = self._ffi.new("int[]", 2 * p.nq + max(p.nc, 1))
        n = int(self._fn("active_set")(self._ws, codes))
        return np.array([codes[i] for i in range(n)], dtype=int)

    @property
    def time(self) -> float:
        return float(self._fn("time")(self._ws))

    @property
    def cost(self) -> float:
        return float(self._fn("cost")(self._ws))

    @property
    def kkt(self) -> float:
        return float(self._fn("kkt")(self._ws))

    @property
    def status(self) -> int:
        return int(self._fn("status")(self._ws))

    @property
    def qp_iterations(self) -> int:
        return int(self._fn("qp_iterations")(self._ws))

    @property
    def gn_iterations(self) -> int:
        return int(self._fn("gn_iterations")(self._ws))

    @property
    def preparation_time(self) -> float:
        return float(self._fn("preparation_time")(self._ws))

    @property
    def feedback_time(self) -> float:
        return float(self._fn("feedback_time")(self._ws))


class NmpcController:
    """The controller protocol of mrsgen.sim over the generated NMPC (real-time iteration).

    reset(x_team, t0): initialise (reference speeds, forward simulation) and prepare.
    control(x_team, t) -> u (M, nu): feedback on the state, first control, shift, preparation.
    A failed feedback still returns the solver's fallback (the shifted previous plan), clipped to
    the limits, and is counted in `failures`.
    """

    def __init__(self, package_or_solver, **options):
        self.solver = (package_or_solver if isinstance(package_or_solver, Nmpc)
                       else package_or_solver.nmpc(**options))
        p = self.solver.problem
        self.M, self.nu, self.dt = p.M, p.nu, p.dt
        self._lo = np.array(p.u_min).reshape(p.M, p.nu)
        self._hi = np.array(p.u_max).reshape(p.M, p.nu)
        self.status = 0
        self.failures = 0
        self.last_feedback_s = 0.0
        self.last_preparation_s = 0.0

    def reset(self, x_team, t0: float) -> None:
        s = self.solver
        s.initialize(x_team, t0)
        self.status = s.preparation()
        self.failures = 0
        self.last_feedback_s = 0.0
        self.last_preparation_s = s.preparation_time

    def control(self, x_team, t: float) -> np.ndarray:
        s = self.solver
        drift = abs(s.time - t)
        if drift > 0.5 * self.dt:
            # out of step with the plan (e.g. a missed sample): start again at this time
            s.initialize(x_team, t)
            s.preparation()
        elif drift > 1e-9 * max(1.0, abs(t)):
            s.set_time(t)
            s.preparation()
        self.status = s.feedback(x_team)
        if self.status != 0:
            self.failures += 1
        u = np.clip(s.u0.reshape(self.M, self.nu), self._lo, self._hi)
        self.last_feedback_s = s.feedback_time
        s.shift()
        s.preparation()
        self.last_preparation_s = s.preparation_time
        return u
