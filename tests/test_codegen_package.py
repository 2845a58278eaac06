"""The generated package: deterministic, strict C99, no heap or globals, builds without Python,
links beside another spec's package, and generated/ is up to date."""

import shutil
import subprocess
import sys

import pytest
from conftest import EXAMPLES, ROOT, write_spec

from mrsgen.codegen import compile_object, generate, write_package
from mrsgen.spec import load_spec

HEAP = {"malloc", "calloc", "realloc", "free"}


@pytest.fixture(scope="module")
def package_dir(tmp_path_factory):
    spec = load_spec(EXAMPLES / "paper_sim.yaml")
    out = tmp_path_factory.mktemp("pkg") / "paper_sim"
    write_package(generate(spec, "examples/paper_sim.yaml"), out)
    return out


def test_same_spec_gives_identical_files(tmp_path):
    spec = load_spec(EXAMPLES / "paper_sim.yaml")
    a, b = tmp_path / "a", tmp_path / "b"
    path = str(EXAMPLES / "paper_sim.yaml")
    write_package(generate(spec, path), a)
    write_package(generate(load_spec(path), path), b)
    names = sorted(p.relative_to(a).as_posix() for p in a.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(b).as_posix() for p in b.rglob("*") if p.is_file())
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), n


def test_every_source_is_strict_c99_without_heap_or_globals(package_dir, tmp_path):
    sources = sorted(package_dir.glob("*.c"))
    assert len(sources) >= 4
    for src in sources:
        obj = tmp_path / (src.stem + ".o")
        compile_object(src, obj, ("-O2", "-Werror=vla"))
        symbols = subprocess.run(["nm", str(obj)], capture_output=True, text=True).stdout
        for line in symbols.splitlines():
            parts = line.split()
            kind, name = (parts[-2], parts[-1]) if len(parts) >= 2 else ("", "")
            assert name not in HEAP, f"{src.name} uses {name}"
            if src.name != "main.c":  # the example program keeps big workspaces static
                assert kind not in ("B", "b", "D", "d", "C"), f"{src.name} has a global: {line}"
            if kind in ("T", "R") and src.name != "main.c":
                assert name.startswith("paper_sim_"), f"{src.name} exports {name}"


def test_no_recursion_in_the_call_graph(package_dir, tmp_path):
    """gcc's call graph of every source (-fcallgraph-info) has no cycle."""
    import re

    edges: dict[str, set[str]] = {}
    for src in sorted(package_dir.glob("*.c")):
        obj = tmp_path / (src.stem + ".o")
        compile_object(src, obj, ("-O0", "-fcallgraph-info"))
        text = (tmp_path / (src.stem + ".ci")).read_text()
        for a, b in re.findall(r'sourcename: "([^"]+)" targetname: "([^"]+)"', text):
            edges.setdefault(a, set()).add(b)
    assert edges, "no call graph was produced"
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:  # iterative enough for these small graphs
        state[node] = 1
        for nxt in edges.get(node, ()):
            assert state.get(nxt) != 1, f"recursion: {' -> '.join(path + [node, nxt])}"
            if nxt not in state:
                visit(nxt, path + [node])
        state[node] = 2

    for node in sorted(edges):
        if node not in state:
            visit(node, [])


def test_package_builds_with_its_own_makefile_without_python(package_dir, tmp_path):
    work = tmp_path / "copy"
    shutil.copytree(package_dir, work)
    env = {"PATH": "/usr/bin:/bin"}
    result = subprocess.run(["make", "-s"], cwd=work, env=env, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert (work / "libpaper_sim.a").exists()
    run = subprocess.run(["./paper_sim_example"], cwd=work, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    # the whole closed loop with the spec's estimator and the example's own noise generator
    assert "paper_sim: closed loop of 375 samples of 0.2 s (75 s), estimator mhe" in run.stdout
    assert "status: ok" in run.stdout, run.stdout


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_package_builds_with_cmake(package_dir, tmp_path):
    build = tmp_path / "build"
    env = {"PATH": "/usr/bin:/bin"}
    for cmd in (["cmake", "-S", str(package_dir), "-B", str(build)],
                ["cmake", "--build", str(build)]):
        result = subprocess.run(cmd, env=env, capture_output=True, text=True)
        assert result.returncode == 0, result.stdout + result.stderr


def test_two_specs_link_into_one_program(package_dir, tmp_path, small_spec_data):
    tiny_dir = tmp_path / "tiny"
    write_package(generate(load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data)),
                           "tiny.yaml"), tiny_dir)
    main = tmp_path / "both.c"
    main.write_text(
        '#include <stdio.h>\n#include "paper_sim_R1_ekf.h"\n#include "tiny_A_ekf.h"\n'
        "int main(void) {\n  paper_sim_R1_ekf a; tiny_A_ekf b;\n"
        "  const double ya[3] = {2.0, 0.1, 0.1}, yb[2] = {1.0, 0.2};\n"
        "  paper_sim_R1_ekf_init(&a); tiny_A_ekf_init(&b);\n"
        "  printf(\"%d %d\\n\", paper_sim_R1_ekf_start(&a, ya), tiny_A_ekf_start(&b, yb));\n"
        "  return 0;\n}\n")
    sources = [s for d in (package_dir, tiny_dir) for s in d.glob("*.c") if s.name != "main.c"]
    exe = tmp_path / "both"
    cmd = ["cc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-I", str(package_dir),
           "-I", str(tiny_dir), str(main), *map(str, sources), "-lm", "-o", str(exe)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert subprocess.run([str(exe)], capture_output=True, text=True).stdout.strip() == "0 0"


@pytest.mark.parametrize("example", sorted(p.stem for p in EXAMPLES.glob("*.yaml")))
def test_generated_directory_is_up_to_date(example):
    spec = load_spec(EXAMPLES / f"{example}.yaml")
    files = generate(spec, f"examples/{example}.yaml")
    committed = ROOT / "generated" / spec.name
    assert committed.is_dir(), "run `make regen`"
    present = {p.relative_to(committed).as_posix() for p in committed.rglob("*")
               if p.is_file() and p.suffix in (".c", ".h", ".inc", ".txt", ".md", ".ld", ".idl",
                                               ".cmake", "")
               and not p.name.endswith((".o", ".a", "_example"))
               and p.relative_to(committed).parts[0] != "build"}
    assert present == set(files), "generated/ is stale: run `make regen`"
    for name, text in files.items():
        assert (committed / name).read_text() == text, f"{name} is stale: run `make regen`"


def test_installed_package_finds_templates_and_runtime(tmp_path):
    """A non-editable install carries templates/ and c_runtime/."""
    target = tmp_path / "site"
    result = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                             "--target", str(target), str(ROOT)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    code = ("import mrsgen.codegen as c, sys; from mrsgen.codegen.package import resource_dir;"
            "from mrsgen.spec import load_spec;"
            f"files = c.generate(load_spec(r'{EXAMPLES / 'paper_sim.yaml'}'));"
            "print(resource_dir('templates')); print(len(files));"
            "print('board/board_format.c' in files and 'board/cortex-m7.ld' in files)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"},
                         cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    where, count, board = out.stdout.split()
    assert where.startswith(str(target)) and int(count) > 5
    assert board == "True"   # c_runtime/board/ and the targets' templates are installed too


def test_every_header_starts_with_its_usage_block(package_dir):
    headers = sorted(package_dir.glob("*.h"))
    assert len(headers) >= 20
    for header in headers:
        text = header.read_text()
        assert text.startswith("/*"), header.name
        assert "Usage" in text[:text.index("*/")], f"{header.name}: no usage block at the top"
        if not header.name.endswith("_functions.h"):
            assert 'extern "C"' in text, header.name


@pytest.mark.skipif(shutil.which("c++") is None, reason="no C++ compiler")
def test_every_header_compiles_in_cpp_and_links_from_a_cpp_program(package_dir, tmp_path):
    """Each header alone in a C++ translation unit (the functions headers' static functions
    are unused there, so that warning is off), and a C++ program linking the C library."""
    cxx = ["c++", "-std=c++11", "-Wall", "-Wextra", "-pedantic", "-Werror", "-I",
           str(package_dir)]
    for header in sorted(package_dir.glob("*.h")):
        unit = tmp_path / f"{header.stem}.cpp"
        unit.write_text(f'#include "{header.name}"\nint main() {{ return 0; }}\n')
        result = subprocess.run([*cxx, "-Wno-unused-function", "-fsyntax-only", str(unit)],
                                capture_output=True, text=True)
        assert result.returncode == 0, f"{header.name}:\n{result.stderr}"
    objects = []
    for src in sorted(package_dir.glob("*.c")):
        if src.name == "main.c":
            continue
        obj = tmp_path / f"{src.stem}.o"
        compile_object(src, obj, ("-O1",))
        objects.append(str(obj))
    program = tmp_path / "robot.cpp"
    program.write_text(
        '#include <cstdio>\n#include "paper_sim_station.h"\n'
        "static paper_sim_station station;\n"
        "int main() {\n"
        "  double x[PAPER_SIM_STATION_M * PAPER_SIM_STATION_NX] = {1, 2.5, 0, 0, 1, -2.5, 0, 0,"
        " 3, 0, 0, 3.14};\n"
        "  double u[PAPER_SIM_STATION_M * PAPER_SIM_STATION_NU];\n"
        "  paper_sim_station_init(&station);\n"
        "  paper_sim_station_set_modes(&station, PAPER_SIM_ESTIMATE_EXTERNAL, "
        "PAPER_SIM_CONTROL_NMPC);\n"
        "  paper_sim_nmpc_set_options(paper_sim_station_nmpc(&station), 1, 1e-4, 1000);\n"
        "  int status = paper_sim_station_step_with_states(&station, 0.0, x, 0, u);\n"
        '  std::printf("%s\\n", paper_sim_status_string(status));\n'
        "  return status;\n}\n")
    exe = tmp_path / "robot"
    result = subprocess.run([*cxx, str(program), *objects, "-lm", "-o", str(exe)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True)
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stdout + run.stderr
