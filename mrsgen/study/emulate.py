"""The example program on its target's machine: run on the host, under qemu-aarch64, or on QEMU's
Arm MPS2 boards (semihosting), and what it printed read back: the timing table, the figures
`mrsgen simulate` reports, the status. On a board with -icount shift=0 QEMU executes one
instruction per nanosecond of the board's time, so the board's clock (SysTick) counts
instructions: the table's milliseconds become instructions per sample.
"""

from __future__ import annotations

import re
import subprocess
import time
from dataclasses import dataclass, field
from typing import Any

from ..codegen.targets import Target

#: under -icount shift=0: instructions per millisecond of the board's time
INSTRUCTIONS_PER_MS = 1_000_000
#: the timing table's rows: a part, then median, p99 and max in ms
ROW = re.compile(r"^(estimator \S+|NMPC feedback|NMPC preparation|total sample)\s+"
                 r"(\S+)\s+(\S+)\s+(\S+)$")


@dataclass
class ExampleRun:
    """What the example program printed on a target, and how it ended."""

    target: str
    command: list[str]
    returncode: int                 # the program's exit status (QEMU passes a board's on)
    output: str
    wall_s: float
    icount: bool = False
    figures: dict[str, Any] = field(init=False)

    def __post_init__(self) -> None:
        self.figures = figures(self.output)

    def without_times(self) -> list[str]:
        """The output's lines but the timing table's numbers and the board's own lines: what
        every target must print alike."""
        return [ROW.sub(r"\1", line) for line in self.output.splitlines()
                if not line.startswith("board:")]

    def instructions_per_sample(self) -> dict[str, dict[str, int]]:
        """Per timed part, {"median", "p99", "max"} instructions (an -icount run on a board;
        to the table's 0.1 us: 100 instructions)."""
        if not self.icount:
            raise ValueError("instructions are counted by an -icount run on a board")
        return {part: {k: round(v * INSTRUCTIONS_PER_MS) for k, v in ms.items()}
                for part, ms in self.figures["times_ms"].items()}


def figures(output: str) -> dict[str, Any]:
    """The example's printed figures: per robot [tracking, heading, est. position, est.
    heading] (NaN for '-'), the closest pair and observer distances, the final true states,
    the timing table (ms), the samples run and the status line."""
    out: dict[str, Any] = {"robots": {}, "times_ms": {}, "pair": None, "observer": None,
                           "final": None, "samples": None, "status": None}
    for line in output.splitlines():
        words = line.split()
        row = ROW.match(line)
        if row:
            out["times_ms"][row[1]] = dict(zip(("median", "p99", "max"),
                                               map(float, row.groups()[1:]), strict=True))
        elif line.startswith("final true states:"):
            out["final"] = [float(v) for v in words[3:]]
        elif line.startswith("min pair distance"):
            out["pair"] = float(words[3])
        elif line.startswith("min observer distance"):
            out["observer"] = float(words[3])
        elif line.startswith("status:"):
            out["status"] = words[1]
        elif "closed loop of" in line:
            out["samples"] = int(line.split("closed loop of")[1].split()[0])
        elif len(words) == 5 and words[0] not in ("robot", "part"):
            try:
                out["robots"][words[0]] = [float("nan") if v == "-" else float(v)
                                           for v in words[1:]]
            except ValueError:
                pass
    return out


def run_example(t: Target, program: str, args: tuple[str, ...] = (), icount: bool | None = None,
                timeout: float = 900) -> ExampleRun:
    """Run the example program built for t (on a board with -icount shift=0 unless icount is
    False). A board's console is QEMU's semihosting output, which QEMU writes to stderr."""
    icount = t.bare_metal if icount is None else icount and t.bare_metal
    cmd = t.run_command(program, args, icount=icount)
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    output = done.stdout + done.stderr if t.bare_metal else done.stdout
    return ExampleRun(t.name, cmd, done.returncode, output, wall, icount)
