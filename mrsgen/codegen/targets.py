"""The machines a package builds for: the host, 64-bit Arm Linux, and two bare-metal Arm Cortex-M
boards as QEMU models them, with Debian's cross compilers. One table: the package's Makefile,
its CMake toolchain files and linker scripts are rendered from it, and `mrsgen build --target`,
the footprint and the tests read it, so that every build of a target uses the same flags.
"""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass

#: the clock of the MPS2 boards' processor (QEMU: SYSCLK 25 MHz), what SysTick counts there
MPS2_CLOCK_HZ = 25_000_000


@dataclass(frozen=True)
class Region:
    """A block of a board's memory the linker script places sections in."""

    name: str
    origin: int
    length: int
    what: str


@dataclass(frozen=True)
class Board:
    """A bare-metal board: the QEMU machine and its memory map."""

    machine: str              # qemu-system-arm -M
    description: str
    code: Region              # the vector table, code, constants and .data's load image
    ram: Region               # .data and .bss (the workspaces are large: the largest block)
    stack: Region             # the stack, at the top of its own block
    stack_bytes: int
    clock_hz: int = MPS2_CLOCK_HZ


MIB = 1 << 20
SSRAM1 = Region("SSRAM1", 0x0000_0000, 4 * MIB, "ZBT SSRAM1: code, constants, .data's image")
SSRAM23 = Region("SSRAM23", 0x2000_0000, 4 * MIB, "ZBT SSRAM2&3: the stack")


@dataclass(frozen=True)
class Target:
    """How to build a package for one machine and how to run its example there."""

    name: str
    description: str
    cross: str                      # the tools' prefix ("" for the host's cc, ar, size)
    machine_flags: tuple[str, ...]  # in every compile and link: the CPU and its ABI
    packages: tuple[str, ...]       # Debian's packages with the compiler and its C library
    board: Board | None = None      # None: a hosted (Linux) target
    cmake_system: str = "Linux"
    cmake_processor: str = ""
    runner_packages: tuple[str, ...] = ()

    @property
    def bare_metal(self) -> bool:
        """A board target (newlib, QEMU system emulation) rather than a hosted one."""
        return self.board is not None

    @property
    def cc(self) -> str:
        """The target's C compiler (the cross gcc, or the host's cc)."""
        return f"{self.cross}gcc" if self.cross else "cc"

    @property
    def size_tool(self) -> str:
        """The binutils `size` that reads this target's objects (the footprint)."""
        return f"{self.cross}size"

    def example(self, name: str) -> str:
        """The example program's file name in the package directory."""
        return f"{name}_example.elf" if self.bare_metal else f"{name}_example"

    def run_command(self, program: str, args: tuple[str, ...] = (),
                    icount: bool = False) -> list[str]:
        """The command that runs the example program here (the host, or QEMU). With icount,
        QEMU executes one instruction per nanosecond of the board's time (-icount shift=0), so
        the board's clock counts instructions."""
        if self.name == "host":
            return [program, *args]
        if not self.bare_metal:
            return ["qemu-aarch64", "-L", f"/usr/{self.cross.rstrip('-')}", program, *args]
        assert self.board is not None   # a bare-metal target has its board
        cmd = ["qemu-system-arm", "-M", self.board.machine, "-nographic", "-semihosting",
               "-kernel", program]
        if icount:
            cmd += ["-icount", "shift=0"]
        return cmd + (["-append", " ".join(args)] if args else [])

    def runner(self) -> str | None:
        """The program that runs the target's binaries here (QEMU), None for the host."""
        return None if self.name == "host" else self.run_command("x")[0]


TARGETS: dict[str, Target] = {t.name: t for t in (
    Target("host", "this machine, with its cc", "", (), ("gcc",)),
    Target("aarch64-linux", "64-bit Arm Linux (Jetson, Raspberry Pi)", "aarch64-linux-gnu-", (),
           ("gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross"), cmake_processor="aarch64",
           runner_packages=("qemu-user",)),
    Target("cortex-m7", "bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)",
           "arm-none-eabi-", ("-mcpu=cortex-m7", "-mfpu=fpv5-d16", "-mfloat-abi=hard",
                              "-mthumb"),
           ("gcc-arm-none-eabi", "libnewlib-arm-none-eabi"),
           Board("mps2-an500", "Arm MPS2+ with the AN500 image (Cortex-M7)", SSRAM1,
                 Region("PSRAM", 0x6000_0000, 16 * MIB, "PSRAM: .data, .bss"), SSRAM23,
                 256 * 1024),
           cmake_system="Generic", cmake_processor="arm", runner_packages=("qemu-system-arm",)),
    Target("cortex-m4f", "bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software "
           "(STM32F4 class)", "arm-none-eabi-",
           ("-mcpu=cortex-m4", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard", "-mthumb"),
           ("gcc-arm-none-eabi", "libnewlib-arm-none-eabi"),
           Board("mps2-an386", "Arm MPS2 with the AN386 image (Cortex-M4)", SSRAM1,
                 Region("PSRAM", 0x2100_0000, 16 * MIB, "PSRAM: .data, .bss"), SSRAM23,
                 256 * 1024),
           cmake_system="Generic", cmake_processor="arm", runner_packages=("qemu-system-arm",)),
)}

#: the package's default CFLAGS (its Makefile's; the target's machine flags come on top)
DEFAULT_CFLAGS = ("-std=c99", "-Wall", "-Wextra", "-pedantic", "-O2")
#: what every compile of a bare-metal target adds: sections the link can drop one by one
BARE_METAL_FLAGS = ("-ffunction-sections", "-fdata-sections")
#: the example's link on a bare-metal target: the package's own start-up and linker script, no
#: system calls (so nothing can reach malloc: there is no _sbrk)
BARE_METAL_LINK = ("-nostartfiles", "-Wl,--gc-sections")
#: the board support the bare-metal example links (c_runtime/board/, copied into board/)
BOARD_SOURCES = ("board/board_cortexm.c", "board/board_semihosting.c", "board/board_format.c")


class TargetError(ValueError):
    """An unknown target, or one whose tools are not installed."""


def target(name: str) -> Target:
    """The target called name; a TargetError naming the known ones otherwise."""
    try:
        return TARGETS[name]
    except KeyError:
        raise TargetError(f"--target: expected one of {', '.join(TARGETS)}, found "
                          f"{name!r}") from None


def compile_flags(t: Target) -> tuple[str, ...]:
    """The machine's flags of every compile (the package's CFLAGS come on top)."""
    return t.machine_flags + (BARE_METAL_FLAGS if t.bare_metal else ())


def timer_macro(t: Target, prefix: str) -> str | None:
    """The -D that chooses the solvers' clock (<prefix>timer.h): SysTick on the boards."""
    return f"{prefix.upper()}TIMER_SYSTICK" if t.bare_metal else None


def missing_tools(t: Target, run: bool = False) -> str | None:
    """None when the target's compiler, C library, make and size (with run also what runs its
    programs) are installed; else one line naming what to install."""
    install = f"apt-get install {' '.join(t.packages)}"
    if shutil.which(t.cc) is None:
        return f"target {t.name} needs {t.cc}: {install}"
    if t.cross:
        library = "libc.a" if t.bare_metal else "libc.so"
        found = subprocess.run([t.cc, *t.machine_flags, f"-print-file-name={library}"],
                               capture_output=True, text=True).stdout.strip()
        if found in ("", library):
            return f"target {t.name} needs the C library of {t.cc}: {install}"
    tools = [("make", "make"), (t.size_tool, "binutils" if not t.cross else t.packages[0])]
    if run and (runner := t.runner()):
        tools.append((runner, " ".join(t.runner_packages)))
    for tool, package in tools:
        if shutil.which(tool) is None:
            return f"target {t.name} needs {tool}: apt-get install {package}"
    return None
