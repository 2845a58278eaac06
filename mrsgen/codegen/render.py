"""The C package of a spec: templates rendered from the solver IR, with CasADi's functions
emitted into each solver's functions header, and the runtime. Deterministic: the same spec gives
the same bytes."""

from __future__ import annotations

from pathlib import Path

import jinja2

from ..problems import package_problems
from ..problems.example import example_problem
from ..problems.node import node_problem
from ..spec import Spec
from .cfunctions import c_double, emit_function
from .measured import measured_lines, recorded_footprint
from .package import board_files, resource_dir, runtime_files
from .targets import BARE_METAL_LINK, BOARD_SOURCES, DEFAULT_CFLAGS, TARGETS, compile_flags

#: the files each solver's template may render, by suffix of the solver's prefix
SOLVER_FILES = (".h", ".c", "_functions.h")
#: the package-level files and their templates
PACKAGE_FILES = (("Makefile", "Makefile.j2"), ("CMakeLists.txt", "CMakeLists.txt.j2"),
                 ("main.c", "main.c.j2"), ("README.md", "package_readme.md.j2"),
                 ("node/node.c", "node.c.j2"), ("node/ros2_msgs.idl", "ros2_msgs.idl.j2"))


def _environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(resource_dir("templates"))),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        autoescape=False,
    )
    env.filters["cdoubles"] = lambda xs: ", ".join(c_double(x) for x in xs)
    env.filters["cints"] = lambda xs: ", ".join(str(int(x)) for x in xs)
    env.filters["cfunction"] = lambda f: emit_function(f.function, f.c_name, list(f.args),
                                                      list(f.results))
    env.globals["P_of"] = lambda p: p.prefix.upper()
    env.globals["compile_flags"] = compile_flags
    env.globals["zip"] = zip
    return env


def generate(spec: Spec, source: str = "spec") -> dict[str, str]:
    """File name -> content of the whole package."""
    env = _environment()
    rt = f"{spec.name}_"
    common = {"source": Path(source).name, "rt": rt, "RT": rt.upper(), "spec": spec,
              "measured": measured_lines(source), "footprint": recorded_footprint(source)}
    files = runtime_files(rt)
    problems = package_problems(spec)
    templates = set(env.list_templates())
    for p in problems:
        ctx = {**common, "p": p, "P": p.prefix.upper()}
        for suffix in SOLVER_FILES:
            name = f"{p.template}{suffix}.j2"
            if name in templates:
                files[f"{p.prefix}{suffix}"] = env.get_template(name).render(ctx)
    sources = sorted(n for n in files if n.endswith(".c"))
    headers = sorted(n for n in files if n.endswith(".h"))
    # what an install puts beside the headers: the workspace layouts they include
    installed = headers + sorted(n for n in files if n.endswith("_workspace.inc"))
    targets = list(TARGETS.values())
    ctx = {**common, "problems": problems, "sources": sources, "headers": headers,
           "installed_headers": installed, "name": spec.name, "ex": example_problem(spec),
           "n": node_problem(spec),
           "targets": targets, "board_sources": BOARD_SOURCES,
           "bare_metal_link": BARE_METAL_LINK, "default_cflags": DEFAULT_CFLAGS}
    for name, template in PACKAGE_FILES:
        files[name] = env.get_template(template).render(ctx)
    files.update(board_files())
    for t in targets:   # per target: its linker script (a board), its CMake toolchain file
        if t.bare_metal:
            files[f"board/{t.name}.ld"] = env.get_template("board.ld.j2").render({**ctx, "t": t})
        if t.cross:
            files[f"cmake/{t.name}.cmake"] = env.get_template("toolchain.cmake.j2").render(
                {**ctx, "t": t, "flags": compile_flags(t)})
    return files
