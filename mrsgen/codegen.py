"""The C package of a spec: rendered templates, emitted CasADi functions, the copied runtime.

Output is deterministic (the same spec gives the same bytes) and written atomically: a package
directory is either the complete new one or untouched.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import jinja2

from .cfunctions import c_double, emit_function
from .model import initial_team_state
from .problems import package_problems
from .spec import Spec

RUNTIME_PREFIX = "mrs_"
RUNTIME_SUFFIXES = (".c", ".h", ".inc")


def resource_dir(name: str) -> Path:
    """templates/ or c_runtime/: inside the installed package, or at the top of a checkout."""
    here = Path(__file__).resolve().parent
    installed = here / name
    return installed if installed.is_dir() else here.parent / name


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
    return env


def runtime_files(prefix: str) -> dict[str, str]:
    """c_runtime/ with every `mrs_`/`MRS_` renamed to the package prefix, so two packages link."""
    out = {}
    for path in sorted(resource_dir("c_runtime").glob("mrs_*")):
        if path.suffix not in RUNTIME_SUFFIXES:
            continue
        text = path.read_text(encoding="utf-8")
        text = text.replace(RUNTIME_PREFIX, prefix).replace(
            RUNTIME_PREFIX.upper(), prefix.upper())
        out[prefix + path.name[len(RUNTIME_PREFIX):]] = text
    return out


def generate(spec: Spec, source: str = "spec") -> dict[str, str]:
    """File name -> content of the whole package."""
    env = _environment()
    rt = f"{spec.name}_"
    common = {"source": Path(source).name, "rt": rt, "RT": rt.upper(), "spec": spec}
    files = runtime_files(rt)
    problems = package_problems(spec)
    for p in problems:
        ctx = {**common, "p": p, "P": p.prefix.upper()}
        for suffix in (".h", ".c", "_functions.h"):
            name = f"{p.template}{suffix}.j2"
            if name in env.list_templates():
                files[f"{p.prefix}{suffix}"] = env.get_template(name).render(ctx)
    sources = sorted(n for n in files if n.endswith(".c"))
    headers = sorted(n for n in files if n.endswith(".h"))
    team_initial = initial_team_state(spec).ravel()
    ctx = {**common, "problems": problems, "sources": sources, "headers": headers,
           "name": spec.name, "team_initial": team_initial}
    for name, template in (("Makefile", "Makefile.j2"), ("CMakeLists.txt", "CMakeLists.txt.j2"),
                           ("main.c", "main.c.j2"), ("README.md", "package_readme.md.j2")):
        files[name] = env.get_template(template).render(ctx)
    return files


def write_package(files: dict[str, str], out_dir: Path) -> list[Path]:
    """Replace out_dir by exactly these files; a failure leaves the old directory as it was."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    try:
        for name, text in sorted(files.items()):
            (tmp / name).write_text(text, encoding="utf-8")
        if out_dir.exists():
            old = out_dir.with_name(f".{out_dir.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.replace(out_dir, old)
            os.replace(tmp, out_dir)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return [out_dir / n for n in sorted(files)]
