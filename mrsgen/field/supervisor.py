"""The children of a field run, supervised: one process group of their own, the handshake
(each says `ready` on its stdout, then gets `start <t0>` on its stdin), the wait for their end,
and their files (field.process writes the child's side of them).

Every child has ended when the supervisor's context ends, whatever happens: stopped together
(SIGTERM, then SIGKILL after a grace) when the run ends, fails (a child that exits with an error
stops the run), is interrupted (Ctrl-C, SIGTERM, SIGHUP) or when the interpreter exits
(atexit); and each child dies with its parent (field.process: Linux's parent-death signal, and
a check of its parent in its loop), so even a SIGKILL of the parent leaves nothing behind."""

from __future__ import annotations

import atexit
import os
import selectors
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from types import FrameType
from typing import Any

#: what signal.signal takes and gives back
_Handler = Callable[[int, FrameType | None], Any] | int | signal.Handlers | None

READY_TIMEOUT_S = 180.0  # wall s for every process to load and find its DDS peers
STOP_GRACE_S = 3.0       # wall s between SIGTERM and SIGKILL
POLL_S = 0.05


class FieldError(RuntimeError):
    """A field run could not finish (a process failed, or did not start or end in time)."""


def child_file(work_dir: str | Path, label: str, suffix: str) -> Path:
    """A child's file in the run's work directory: its log (".log", its stderr) or its result
    (".json"), by its label ("robot A", "sensor", "station")."""
    return Path(work_dir) / f"{label.replace(' ', '_')}{suffix}"


class Processes:
    """The children of a run, in one process group of their own; a context manager that stops
    them all on the way out, whatever the way."""

    def __init__(self, work_dir: Path) -> None:
        self.work_dir = Path(work_dir)
        self.children: list[tuple[str, subprocess.Popen[bytes]]] = []
        self.pgid: int | None = None
        self._handlers: dict[int, _Handler] = {}
        self._ok: dict[int, tuple[int, ...]] = {}

    # --- lifetime
    def __enter__(self) -> Processes:
        atexit.register(self.stop)
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGTERM, signal.SIGHUP):
                self._handlers[sig] = signal.signal(sig, _raise_exit)
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
        atexit.unregister(self.stop)
        for sig, handler in self._handlers.items():
            signal.signal(sig, handler)
        self._handlers.clear()

    def start(self, label: str, argv: list[str],
              ok: tuple[int, ...] = (0,)) -> subprocess.Popen[bytes]:
        """Starts a child; `ok`: the exit statuses that are a good end (the C node ends with 1
        when a solver failed: the run records it)."""
        log = open(child_file(self.work_dir, label, ".log"), "wb")  # noqa: SIM115
        kwargs: dict[str, Any] = {"stdin": subprocess.PIPE, "stdout": subprocess.PIPE,
                                  "stderr": log, "close_fds": True}
        group = 0 if self.pgid is None else self.pgid
        if sys.version_info >= (3, 11):
            kwargs["process_group"] = group
        else:  # pragma: no cover (Python 3.10)
            kwargs["preexec_fn"] = lambda: os.setpgid(0, group)
        try:
            proc = subprocess.Popen(argv, **kwargs)
        finally:
            log.close()
        if self.pgid is None:
            self.pgid = proc.pid
        self.children.append((label, proc))
        self._ok[proc.pid] = ok
        return proc

    @property
    def pids(self) -> list[int]:
        """The children's process ids."""
        return [p.pid for _, p in self.children]

    def stop(self) -> None:
        """Every child ended: SIGTERM to the group, SIGKILL after STOP_GRACE_S, all reaped."""
        if not self.children:
            return
        alive = [p for _, p in self.children if p.poll() is None]
        if alive:
            self._signal_group(signal.SIGTERM)
            deadline = time.monotonic() + STOP_GRACE_S
            for p in alive:
                try:
                    p.wait(timeout=max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
        self._signal_group(signal.SIGKILL)  # also any grandchild left in the group
        for _, p in self.children:
            try:
                p.wait(timeout=STOP_GRACE_S)
            except subprocess.TimeoutExpired:  # pragma: no cover
                p.kill()
                p.wait()
            for pipe in (p.stdin, p.stdout):
                if pipe is not None:
                    try:
                        pipe.close()
                    except OSError:
                        pass

    def _signal_group(self, sig: int) -> None:
        if self.pgid is None:
            return
        try:
            os.killpg(self.pgid, sig)
        except (ProcessLookupError, PermissionError):
            for _, p in self.children:
                if p.poll() is None:
                    p.send_signal(sig)

    # --- the run
    def _failure(self, label: str, proc: subprocess.Popen[bytes], what: str) -> FieldError:
        tail = _last_line(child_file(self.work_dir, label, ".log"))
        return FieldError(f"the {label} process {what} (status {proc.returncode})"
                          + (f": {tail}" if tail else "")
                          + f"; every process was stopped (logs: {self.work_dir})")

    def wait_ready(self, timeout: float = READY_TIMEOUT_S) -> None:
        """Until every child has said `ready`."""
        sel = selectors.DefaultSelector()
        for label, p in self.children:
            assert p.stdout is not None   # started with pipes
            sel.register(p.stdout, selectors.EVENT_READ, (label, p))
        waiting = {label for label, _ in self.children}
        deadline = time.monotonic() + timeout
        try:
            while waiting:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise FieldError(f"processes not ready after {timeout:.0f} s: "
                                     f"{', '.join(sorted(waiting))}; every process was stopped")
                for key, _ in sel.select(timeout=min(left, POLL_S * 4)):
                    label, p = key.data
                    line = p.stdout.readline()
                    if line.strip() == b"ready":
                        waiting.discard(label)
                        sel.unregister(p.stdout)
                    elif not line:
                        p.wait(timeout=STOP_GRACE_S)
                        raise self._failure(label, p, "ended before it was ready")
                for label, p in self.children:
                    if p.poll() is not None and label in waiting:
                        raise self._failure(label, p, "ended before it was ready")
        finally:
            sel.close()

    def start_clocks(self, start_wall: float) -> None:
        """Tells every child the wall-clock instant team time 0 starts; a child that cannot be
        told fails the run."""
        for label, p in self.children:
            assert p.stdin is not None   # started with pipes
            try:
                p.stdin.write(f"start {start_wall!r}\n".encode())
                p.stdin.flush()
            except OSError as err:
                raise self._failure(label, p, f"could not be started ({err})") from err

    def wait_done(self, deadline_wall: float, tick: Callable[[], None] | None = None) -> None:
        """Until every child has ended well; a child that fails stops the run."""
        while True:
            running = 0
            for label, p in self.children:
                rc = p.poll()
                if rc is None:
                    running += 1
                elif rc not in self._ok.get(p.pid, (0,)):
                    raise self._failure(label, p, "failed")
            if not running:
                return
            if time.monotonic() > deadline_wall:
                raise FieldError(f"the run did not end in time; every process was stopped "
                                 f"(logs: {self.work_dir})")
            if tick is not None:
                tick()
            time.sleep(POLL_S)


class _Terminated(SystemExit):
    pass


def _raise_exit(signum: int, _frame: FrameType | None) -> None:
    raise _Terminated(128 + signum)


def _last_line(path: Path) -> str:
    try:
        lines = [ln for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return ""
    return lines[-1].strip()[:300] if lines else ""
