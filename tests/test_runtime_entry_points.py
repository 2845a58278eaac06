"""Every public C call of a package, enumerated from its headers (the cffi declarations): with
each pointer argument NULL in turn it returns a status and crashes nothing; on a zeroed
workspace (never initialised) every call that changes a workspace refuses; a refused start keeps
a running estimator byte for byte. The calls run in a child process: a crash is a failed test,
not a lost run."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest
from conftest import small_mixed, write_spec

CHILD = textwrap.dedent('''
    import sys
    from mrsgen.runtime import build

    pkg = build(sys.argv[1])
    ffi, lib = pkg.ffi, pkg.lib
    codes = {v for _, v in pkg.status.items()}
    sizes = {p: int(getattr(lib, f"{p}_sizeof")()) for p in pkg.problems}
    BUF = 20000

    def workspace(prefix, zeroed):
        raw = ffi.new("char[]", sizes[prefix])
        ws = ffi.cast(f"{prefix} *", raw)
        if not zeroed:
            getattr(lib, f"{prefix}_init")(ws)
        return raw, ws

    def argument(ctype, prefix, zeroed, keep):
        if ctype.kind == "pointer":
            item = ctype.item
            if item.kind == "struct" or item.cname.rstrip(" const") in sizes:
                raw, ws = workspace(item.cname.replace("const ", "").strip(), zeroed)
                keep.append(raw)
                return ws
            buf = ffi.new(f"{item.cname.replace('const ', '')}[]", BUF)
            keep.append(buf)
            return buf
        if ctype.cname == "double":
            return 0.1
        return 0

    ACTIONS = {"start", "feedback", "preparation", "predict", "update", "estimate", "prepare",
               "initialize", "iterate", "shift", "restart_turns"}
    checked = refused = 0
    for name in sorted(dir(lib)):
        prefix = next((p for p in sizes if name.startswith(p + "_")), None)
        fn = getattr(lib, name)
        try:
            t = ffi.typeof(fn)
        except TypeError:
            continue
        if t.kind != "function" or prefix is None or name.endswith(("_sizeof", "_init")):
            continue
        pointers = [i for i, a in enumerate(t.args) if a.kind == "pointer"]
        for null in pointers:                      # each pointer NULL in turn
            keep = []
            args = [ffi.NULL if i == null else argument(a, prefix, False, keep)
                    for i, a in enumerate(t.args)]
            result = fn(*args)
            if t.result.cname == "int":
                assert result in codes or result == 0, (name, null, result)
            elif t.result.kind == "pointer":
                assert result == ffi.NULL, (name, null)
            checked += 1
        verb = name[len(prefix) + 1:]
        action = verb in ACTIONS or verb.startswith(("set_", "step", "solve"))
        if action and t.result.cname == "int":   # a call that changes a workspace
            keep = []
            args = [argument(a, prefix, i == 0, keep) for i, a in enumerate(t.args)]
            result = fn(*args)
            assert result == pkg.status.NOT_INITIALIZED, (name, "zeroed", result)
            refused += 1
    print("ok", checked, refused)
''')


@pytest.fixture(scope="module")
def trio_spec(tmp_path_factory):
    return write_spec(tmp_path_factory.mktemp("trio") / "trio.yaml", small_mixed())


def test_every_call_survives_null_pointers_and_refuses_a_zeroed_workspace(trio_spec):
    run = subprocess.run([sys.executable, "-c", CHILD, str(trio_spec)], capture_output=True,
                         text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    status, checked, refused = run.stdout.split()[-3:]
    assert status == "ok" and int(checked) > 150 and int(refused) > 40, run.stdout


def test_a_refused_start_keeps_a_running_estimator(trio_spec):
    import numpy as np

    from mrsgen.runtime import build

    pkg = build(trio_spec)
    est = pkg.estimator("A")
    assert est.start(np.array([1.8, 0.9])) == pkg.status.OK
    before = bytes(pkg.ffi.buffer(est._ws, est._fn("sizeof")()))
    for bad in (np.array([np.nan, 0.9]), np.array([-1.0, 0.9]), np.array([1e9, 0.0])):
        assert est.start(bad) != pkg.status.OK
        assert bytes(pkg.ffi.buffer(est._ws, est._fn("sizeof")())) == before
    assert est._fn("start")(est._ws, pkg.ffi.NULL) == pkg.status.NULL_ARGUMENT
    assert bytes(pkg.ffi.buffer(est._ws, est._fn("sizeof")())) == before
