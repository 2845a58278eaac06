"""The target table (mrsgen/codegen/targets.py) and what the package renders from it: the flags
the issue names, the boards' memory maps as QEMU has them, the Makefile's targets and its one
line for an unknown one, the tools a target needs."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest
from conftest import write_spec

from mrsgen.codegen import generate, write_package
from mrsgen.codegen.targets import (
    TARGETS,
    TargetError,
    compile_flags,
    missing_tools,
    target,
)
from mrsgen.spec import load_spec


def test_the_four_targets_and_their_machine_flags():
    assert list(TARGETS) == ["host", "aarch64-linux", "cortex-m7", "cortex-m4f"]
    assert target("cortex-m7").machine_flags == ("-mcpu=cortex-m7", "-mfpu=fpv5-d16",
                                                  "-mfloat-abi=hard", "-mthumb")
    assert target("cortex-m4f").machine_flags == ("-mcpu=cortex-m4", "-mfpu=fpv4-sp-d16",
                                                   "-mfloat-abi=hard", "-mthumb")
    assert compile_flags(target("host")) == () and target("aarch64-linux").cc == \
        "aarch64-linux-gnu-gcc"
    assert "-ffunction-sections" in compile_flags(target("cortex-m4f"))
    assert [t.example("team") for t in TARGETS.values()] == [
        "team_example", "team_example", "team_example.elf", "team_example.elf"]


def test_an_unknown_target_is_named_with_the_known_ones():
    with pytest.raises(TargetError) as err:
        target("riscv")
    assert str(err.value) == ("--target: expected one of host, aarch64-linux, cortex-m7, "
                              "cortex-m4f, found 'riscv'")


def test_run_commands():
    assert target("host").run_command("./x", ("--steps", "3")) == ["./x", "--steps", "3"]
    assert target("aarch64-linux").run_command("x") == ["qemu-aarch64", "-L",
                                                        "/usr/aarch64-linux-gnu", "x"]
    assert target("cortex-m7").run_command("x.elf", ("--steps", "3"), icount=True) == [
        "qemu-system-arm", "-M", "mps2-an500", "-nographic", "-semihosting", "-kernel", "x.elf",
        "-icount", "shift=0", "-append", "--steps 3"]
    assert target("cortex-m4f").run_command("x.elf")[2] == "mps2-an386"


def test_missing_tools_name_the_packages(tmp_path, monkeypatch):
    true = shutil.which("true")
    monkeypatch.setenv("PATH", str(tmp_path))
    assert missing_tools(target("aarch64-linux")) == (
        "target aarch64-linux needs aarch64-linux-gnu-gcc: apt-get install "
        "gcc-aarch64-linux-gnu libc6-dev-arm64-cross")
    (tmp_path / "cc").symlink_to(true)
    assert missing_tools(target("host")) == "target host needs make: apt-get install make"


def test_the_boards_memory_maps_are_qemus():
    """qemu-system-arm -M mps2-an500 / mps2-an386 (`info mtree`): SSRAM1 4 MB at 0, SSRAM2&3
    4 MB at 0x20000000, the 16 MB PSRAM at 0x60000000 (AN500) or 0x21000000 (AN386)."""
    m7, m4 = target("cortex-m7").board, target("cortex-m4f").board
    assert (m7.machine, m4.machine) == ("mps2-an500", "mps2-an386")
    for board, psram in ((m7, 0x6000_0000), (m4, 0x2100_0000)):
        assert (board.code.origin, board.code.length) == (0, 4 << 20)
        assert (board.stack.origin, board.stack.length) == (0x2000_0000, 4 << 20)
        assert (board.ram.origin, board.ram.length) == (psram, 16 << 20)


def test_the_package_renders_every_target(tmp_path, small_spec_data):
    files = generate(load_spec(write_spec(tmp_path / "tiny.yaml", small_spec_data)), "tiny.yaml")
    assert {"board/cortex-m7.ld", "board/cortex-m4f.ld", "cmake/aarch64-linux.cmake",
            "cmake/cortex-m7.cmake", "cmake/cortex-m4f.cmake", "board/board.h",
            "board/board_format.c"} <= set(files)
    script = files["board/cortex-m4f.ld"]
    assert re.search(r"PSRAM +\(rwx\) : ORIGIN = 0x21000000, LENGTH = 16M", script)
    assert "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb" in \
        files["cmake/cortex-m7.cmake"]
    for name in TARGETS:
        assert f"ifeq ($(TARGET),{name})" in files["Makefile"]
    assert "MRSGEN_TARGET MATCHES" in files["CMakeLists.txt"]
    if shutil.which("make"):
        out = tmp_path / "pkg"
        write_package(files, out)
        done = subprocess.run(["make", "-n", "TARGET=riscv"], cwd=out, capture_output=True,
                              text=True)
        assert done.returncode != 0
        assert ("TARGET=riscv: expected one of host, aarch64-linux, cortex-m7, cortex-m4f"
                in done.stderr)
