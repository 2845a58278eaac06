"""Emitted C functions evaluate exactly like CasADi."""

import casadi as ca
import cffi
import numpy as np

from mrsgen.codegen.cfunctions import emit_function
from mrsgen.codegen.compiler import STRICT_FLAGS, compiler


def test_emitted_function_matches_casadi(tmp_path):
    x = ca.SX.sym("x", 3)
    u = ca.SX.sym("u", 2)
    e = ca.vertcat(x[0] * ca.sin(x[2]) + u[0] ** 2, ca.atan2(x[1], x[0]) / ca.sqrt(1 + x[2] ** 2),
                   ca.exp(-u[1]) * ca.fabs(x[1]) - ca.tan(0.3 * x[0]) + ca.log(2 + x[0] ** 2))
    f = ca.Function("f", [x, u], [e, ca.jacobian(e, x), ca.jacobian(e, u)])
    src = tmp_path / "f.c"
    code = emit_function(f, "f", ["x", "u"], ["e", "J", "Ju"])
    src.write_text("#include <math.h>\n" + code.replace("static void", "void", 1))
    lib = tmp_path / "libf.so"
    import subprocess
    r = subprocess.run([compiler(), *STRICT_FLAGS, "-O2", "-fPIC", "-shared", str(src), "-lm",
                        "-o", str(lib)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    ffi = cffi.FFI()
    ffi.cdef("void f(const double *x, const double *u, double *e, double *J, double *Ju);")
    c = ffi.dlopen(str(lib))
    rng = np.random.default_rng(0)
    for _ in range(5):
        xv, uv = rng.normal(size=3), rng.normal(size=2)
        outs = [np.zeros(3), np.zeros(9), np.zeros(6)]
        c.f(ffi.from_buffer("double[]", xv), ffi.from_buffer("double[]", uv),
            *(ffi.from_buffer("double[]", o) for o in outs))
        ref = [np.array(v) for v in f(xv, uv)]
        np.testing.assert_allclose(outs[0], ref[0].ravel(), rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(outs[1].reshape(3, 3), ref[1], rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(outs[2].reshape(3, 2), ref[2], rtol=1e-14, atol=1e-14)
