"""The layout rules: the Python package flows one way by pipeline stage without import cycles,
and status codes exist once, in the generated <name>_status.h (c_runtime/mrs_status.h)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from conftest import ROOT

PACKAGE = ROOT / "mrsgen"
#: each folder (or top-level module) and its stage: a module imports only from its stage or
#: earlier ones; peers (reference solvers, off the pipeline) only from the model and the IR
STAGES = {"expressions": 1, "spec": 1, "model": 1, "problems": 2, "codegen": 3, "runtime": 4,
          "loop": 5, "peers": 5, "study": 6, "field": 7, "cli": 8, "__init__": 0,
          "__main__": 9}
PEER_STAGES = {0, 1, 2}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports(path: Path) -> set[str]:
    """Every mrsgen module this file imports, anywhere in it (module level or in functions)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("mrsgen")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("mrsgen"):
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                found.add(sub if _exists(sub) else target)
    return found


def _exists(module: str) -> bool:
    path = ROOT.joinpath(*module.split("."))
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def graph() -> dict[str, set[str]]:
    return {module_name(p): imports(p) for p in PACKAGE.rglob("*.py")}


def stage(module: str) -> int:
    parts = module.split(".")
    return STAGES[parts[1] if len(parts) > 1 else "__init__"]


def test_the_import_graph_has_no_cycle():
    edges = graph()
    state: dict[str, int] = {}
    cycles = []

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                cycles.append(" -> ".join(path[path.index(nxt):] + [nxt]) if nxt in path
                              else f"{node} -> {nxt}")
            elif nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = 2

    for node in sorted(edges):
        if node not in state:
            visit(node, [node])
    assert not cycles, cycles
    assert len(edges) > 30 and "mrsgen.runtime.station" in edges


def test_each_stage_imports_only_earlier_ones():
    wrong = []
    for module, targets in graph().items():
        for target in targets:
            allowed = (stage(target) in PEER_STAGES if module.startswith("mrsgen.peers")
                       else stage(target) <= stage(module))
            if not allowed:
                wrong.append(f"{module} -> {target}")
    assert not wrong, wrong


def status_names() -> list[str]:
    text = (ROOT / "c_runtime" / "mrs_status.h").read_text()
    return re.findall(r"^\s*MRS_(\w+)\s*=", text, re.M)


#: a status-returning call or a status variable, compared with or listed among integers
STATUSY = r"(?:status\w*|\bst\b|\.preparation\(\)|\.prepare\(\)|\.feedback\(|\.start\(|" \
          r"\.iterate\(|\.predict\(|\.update\(|\.step\(|_call\(|\.solve\w*\()"
COMPARED = [re.compile(STATUSY + r"[^#]*?(?:==|!=|<=|>=|<|>)\s*-?\d+\b"),
            re.compile(r"(?:==|!=)\s*-?\d+\b[^#]*status"),
            re.compile(STATUSY + r"[^#]*?\bin\s*[(\[{]\s*-?\d+")]


def test_no_status_number_outside_the_status_header():
    """Python reads every code from the package (runtime.package.Statuses); nothing in mrsgen/
    or tests/ spells one out: no constant of a status's name, no comparison of a status with a
    number."""
    names = status_names()
    assert {"OK", "NOT_CONVERGED", "QP_INFEASIBLE"} <= set(names)
    constant = re.compile(r"\b(" + "|".join(names) + r")\s*=\s*-?\d")
    found = []
    for path in sorted([*PACKAGE.rglob("*.py"), *(ROOT / "tests").rglob("*.py")]):
        if path.name == "test_architecture.py":
            continue
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            clauses = re.split(r"\band\b|\bor\b", line.split("#")[0])
            if constant.search(line) or any(p.search(c) for c in clauses for p in COMPARED):
                found.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not found, "\n".join(found)


#: a comparison that accepts OK and CAPPED one by one instead of asking <NAME>_SUCCEEDED
SUCCESS_BY_HAND = re.compile(r"(?:[!=]=|\bin\b)[^;]*(?:\b|_)OK\b[^;]*(?:\b|_)CAPPED\b|"
                             r"(?:[!=]=|\bin\b)[^;]*(?:\b|_)CAPPED\b[^;]*(?:\b|_)OK\b")


def test_a_safe_answer_is_asked_of_succeeded():
    """CAPPED and DEGRADED are successes that are not OK: C asks MRS_SUCCEEDED (SUCCEEDED in the
    fuzz targets), Python `Statuses.succeeded`; no code line lists the successes itself."""
    roots = [ROOT / "c_runtime", ROOT / "templates", ROOT / "tests", PACKAGE]
    found = []
    for path in sorted(p for r in roots for p in r.rglob("*") if p.is_file()):
        rel = path.relative_to(ROOT).as_posix()
        if path.suffix not in {".c", ".h", ".inc", ".j2", ".py"} \
                or rel in {"c_runtime/mrs_status.h", "tests/test_architecture.py"}:
            continue
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            code = line.split("#")[0] if path.suffix == ".py" else line
            if not code.lstrip().startswith(("*", "/*")) and SUCCESS_BY_HAND.search(code):
                found.append(f"{rel}:{i}: {line.strip()}")
    assert not found, "\n".join(found)


#: the package's programs: their C is c_runtime's (compiled and tested where it lives, tests/c/),
#: their templates render the spec's numbers and include it
PROGRAM_TEMPLATES = {"main.c.j2": "example.inc", "node.c.j2": "node.inc"}
C_BODY = re.compile(r"^\s*\{\s*$|\)\s*\{\s*$|^\s*(?:if|for|while|return)\b")


def test_the_programs_templates_hold_no_c_code():
    """main.c.j2 and node.c.j2 define numbers and tables, then include their runtime program:
    no function body, statement or header include of their own."""
    for template, program in PROGRAM_TEMPLATES.items():
        text = (ROOT / "templates" / template).read_text(encoding="utf-8")
        code = re.sub(r"/\*.*?\*/", "", text, flags=re.S)   # comments aside
        bodies = [ln for ln in code.splitlines() if C_BODY.search(ln)]
        assert not bodies, f"{template}: {len(bodies)} lines of C code, as {bodies[:3]}"
        includes = re.findall(r'^#include "([^"]+)"', code, flags=re.M)
        assert includes[-1] == "{{ rt }}" + program, (template, includes)
        assert (ROOT / "c_runtime" / f"mrs_{program}").is_file()
        assert (ROOT / "tests" / "c" / f"test_{program.split('.')[0]}.c").is_file()


#: the NMPC's files that run whatever its QP back-end (the generated source includes them in
#: this order, the back-end after the first)
NMPC_COMMON = ("mrs_nmpc_problem.inc", "mrs_condense.inc", "mrs_nmpc.inc", "mrs_nmpc_converged.inc")
#: the QP back-ends, one file each, behind the same qp_* functions
QP_BACKENDS = ("mrs_qp_dense.inc", "mrs_qp_structured.inc")
#: the files of the NMPC's feedback path: its real-time files, the back-ends and their QPs
FEEDBACK_PATH = ("mrs_nmpc_problem.inc", *QP_BACKENDS, "mrs_condense.inc", "mrs_nmpc.inc",
                 "mrs_qps.inc", "mrs_qp.c")
#: a preprocessor condition naming the back-end selector (or a back-end's own parameters)
BACKEND_CONDITION = re.compile(r"^\s*#\s*(?:if|ifdef|ifndef|elif)\b.*"
                               r"\b(?:\w*STRUCTURED|QS_\w+|NR|NW)\b")
#: a function definition's first line: at column 0, a name and "(", not a declaration
C_DEFINITION = re.compile(r"^(?!static\s+const\b)[A-Za-z_][\w\s\*]*?\b(\w+(?:\(\w+\))?)\s*\([^;]*$")


def c_functions(text: str) -> list[tuple[str, int]]:
    """(name, lines from signature to closing brace) of each function of a C file, parsed
    crudely: a definition starts at column 0 and ends at the next "}" at column 0."""
    found, start, name = [], None, ""
    for i, line in enumerate(text.splitlines()):
        if start is None:
            m = C_DEFINITION.match(line)
            if m and not line.startswith(("typedef", "struct", "union", "enum", "#")):
                start, name = i, m.group(1)
        elif line.startswith("}"):
            found.append((name, i - start + 1))
            start = None
    return found


def test_c_functions_parses_what_it_must():
    text = ("static int f(int a)\n{\n    return a;\n}\n\nint NMPC_FN(g)(NMPC *ws,\n"
            "               int b)\n{\n    if (b) {\n        return 1;\n    }\n    return 0;\n}\n"
            "static int h(int);\nstatic const int t[2] = { 1,\n 2 };\n")
    assert c_functions(text) == [("f", 4), ("NMPC_FN(g)", 8)]


def test_no_common_nmpc_file_chooses_the_qp_backend():
    """The generated source includes the one back-end the IR names (NmpcProblem.qp_backend);
    no other file of the NMPC asks which it is."""
    found = []
    for name in NMPC_COMMON:
        for i, line in enumerate((ROOT / "c_runtime" / name).read_text().splitlines(), 1):
            if BACKEND_CONDITION.match(line):
                found.append(f"{name}:{i}: {line.strip()}")
    assert not found, "\n".join(found)
    assert BACKEND_CONDITION.match("#if STRUCTURED")
    assert BACKEND_CONDITION.match("#if SOFT && !STRUCTURED")
    assert not BACKEND_CONDITION.match("#if NCS > 0")


def test_the_qp_backends_give_the_same_interface():
    """Each back-end defines the same qp_* functions, and the common files call no other
    back-end function (no qs_, mrs_qp_ call outside the back-ends)."""
    defined = re.compile(r"^static [\w\s\*]*?\b(qp_\w+)\(", re.M)
    names = [set(defined.findall((ROOT / "c_runtime" / b).read_text())) for b in QP_BACKENDS]
    assert names[0] == names[1] and len(names[0]) >= 12, names
    for name in NMPC_COMMON:
        text = (ROOT / "c_runtime" / name).read_text()
        assert not re.search(r"\b(?:qs_\w+|mrs_qp_\w+)\(|->qs\.|->qp\.", text), name
    template = (ROOT / "templates" / "nmpc.c.j2").read_text()
    assert '#include "{{ rt }}{{ p.qp_backend }}"' in template


def test_the_feedback_path_has_no_long_function():
    """The largest C function of the NMPC's feedback path's files is under 80 lines."""
    sizes = [(n, f, size) for f in FEEDBACK_PATH
             for n, size in c_functions((ROOT / "c_runtime" / f).read_text())]
    assert len(sizes) > 100
    name, file, size = max(sizes, key=lambda s: s[2])
    assert size < 80, f"{file}: {name} has {size} lines"


def test_the_nmpc_source_includes_headers_before_its_defines():
    """The generated NMPC source includes every header before it defines a bare parameter
    (M, N, NB, DT ...), and the files it includes after them include no system header."""
    lines = (ROOT / "templates" / "nmpc.c.j2").read_text().splitlines()
    first_define = next(i for i, line in enumerate(lines) if line.startswith("#define"))
    headers = [i for i, line in enumerate(lines) if re.match(r'#include [<"].*\.h[>"]', line)]
    assert headers and max(headers) < first_define
    for name in (*NMPC_COMMON, *QP_BACKENDS, "mrs_qps.inc"):
        assert not re.search(r"^#\s*include\s*<", (ROOT / "c_runtime" / name).read_text(),
                             re.M), name
