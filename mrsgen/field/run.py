"""`mrsgen field`: a networked team on this machine. It builds the spec's package, starts a
process per observed robot, the sensor process and the station process (`python -m
mrsgen.field ...`), starts their clocks together, waits for the end, collects what each
recorded and writes results.json and the plots as `simulate` does.

Every process it starts has ended when it returns, whatever happens: the children live in a
process group of their own, stopped together (SIGTERM, then SIGKILL after a grace) when the run
ends, fails (a child that exits with an error stops the run), is interrupted (Ctrl-C, SIGTERM,
SIGHUP) or when the interpreter exits (atexit); and each child dies with its parent (Linux's
parent-death signal, and a check of its parent in its loop), so even a SIGKILL of this process
leaves nothing behind."""

from __future__ import annotations

import atexit
import json
import os
import selectors
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..spec import load_spec

START_MARGIN_S = 0.3     # wall s between the start message and team time 0
READY_TIMEOUT_S = 180.0  # wall s for every process to load and find its DDS peers
FINISH_GRACE_S = 30.0    # wall s past the run's end before it is declared stuck
STOP_GRACE_S = 3.0       # wall s between SIGTERM and SIGKILL
POLL_S = 0.05
STATIONS = ("c", "python")


class FieldError(RuntimeError):
    """A field run could not finish (a process failed, or did not start or end in time)."""


@dataclass(frozen=True)
class FieldOptions:
    """speed: team time / wall time; loss, delay_ms, jitter_ms: the faults of every message
    (team ms); silent: robot -> team time it stops answering; window: the fraction of a sample
    the station waits for its data; station: "c" (the package's <name>_node, Cyclone DDS's C
    library) or "python" (the Python station process); timeout_samples: a robot's command
    watchdog and the station's lost timeout, in samples; domain: the DDS domain (default
    $ROS_DOMAIN_ID or 0); priority: the processes' real-time priority (SCHED_FIFO: the station
    as a robot's control loop runs, the robots and the sensor as the physics they stand for;
    0: normal scheduling; refused without the privilege)."""

    speed: float = 1.0
    loss: float = 0.0
    delay_ms: float = 0.0
    jitter_ms: float = 0.0
    silent: dict[str, float] = field(default_factory=dict)
    seed: int = 0
    window: float = 0.5
    timeout_samples: int = 5
    station: str = "c"
    priority: int = 20
    domain: int | None = None

    def link_faults(self) -> dict[str, float]:
        return {"loss": self.loss, "delay_s": self.delay_ms / 1e3,
                "jitter_s": self.jitter_ms / 1e3}

    def domain_id(self) -> int:
        if self.domain is not None:
            return int(self.domain)
        return int(os.environ.get("ROS_DOMAIN_ID", "0") or 0)


def field_config(spec, spec_path: str | Path, package, options: FieldOptions,
                 work_dir: Path) -> dict:
    """What every process is told: the spec, the package, the clock, the faults, the ends."""
    dt, steps = spec.dt, spec.steps
    window, timeout = options.window * dt, options.timeout_samples * dt
    worst = (options.delay_ms + options.jitter_ms) / 1e3
    station_end = steps * dt + window + worst + dt / 2
    return {
        "spec_path": str(Path(spec_path).resolve()), "package_dir": str(package.directory),
        "library": str(package.library), "speed": options.speed, "seed": options.seed,
        "domain": options.domain_id(), "faults": options.link_faults(),
        "silent": dict(options.silent), "dt": dt, "steps": steps, "window_s": window,
        "timeout_s": timeout, "timeout_samples": options.timeout_samples,
        "priority": options.priority,
        "station_end_s": station_end,
        "sensor_end_s": steps * dt + worst + dt / 2, "robot_end_s": station_end + dt / 2,
        "work_dir": str(work_dir), "parent_pid": os.getpid(),
    }


class Processes:
    """The children of a run, in one process group of their own; a context manager that stops
    them all on the way out, whatever the way."""

    def __init__(self, work_dir: Path):
        self.work_dir = Path(work_dir)
        self.children: list[tuple[str, subprocess.Popen]] = []
        self.pgid: int | None = None
        self._handlers: dict[int, object] = {}
        self._ok: dict[int, tuple[int, ...]] = {}

    # --- lifetime
    def __enter__(self) -> Processes:
        atexit.register(self.stop)
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGTERM, signal.SIGHUP):
                self._handlers[sig] = signal.signal(sig, _raise_exit)
        return self

    def __exit__(self, *exc) -> None:
        self.stop()
        atexit.unregister(self.stop)
        for sig, handler in self._handlers.items():
            signal.signal(sig, handler)
        self._handlers.clear()

    def start(self, label: str, argv: list[str], ok: tuple[int, ...] = (0,)) -> subprocess.Popen:
        """Starts a child; `ok`: the exit statuses that are a good end (the C node ends with 1
        when a solver failed: the run records it)."""
        log = open(self.work_dir / f"{label.replace(' ', '_')}.log", "wb")  # noqa: SIM115
        kwargs: dict = {"stdin": subprocess.PIPE, "stdout": subprocess.PIPE, "stderr": log,
                        "close_fds": True}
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
    def _failure(self, label: str, proc: subprocess.Popen, what: str) -> FieldError:
        tail = _last_line(self.work_dir / f"{label.replace(' ', '_')}.log")
        return FieldError(f"the {label} process {what} (status {proc.returncode})"
                          + (f": {tail}" if tail else "")
                          + f"; every process was stopped (logs: {self.work_dir})")

    def wait_ready(self, timeout: float = READY_TIMEOUT_S) -> None:
        """Until every child has said `ready`."""
        sel = selectors.DefaultSelector()
        for label, p in self.children:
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
        for label, p in self.children:
            try:
                p.stdin.write(f"start {start_wall!r}\n".encode())
                p.stdin.flush()
            except OSError as err:
                raise self._failure(label, p, f"could not be started ({err})") from err

    def wait_done(self, deadline_wall: float, tick=None) -> None:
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


def _raise_exit(signum, _frame) -> None:
    raise _Terminated(128 + signum)


def _last_line(path: Path) -> str:
    try:
        lines = [ln for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return ""
    return lines[-1].strip()[:300] if lines else ""


def check_options(spec, options: FieldOptions) -> None:
    from .topics import OBSERVER

    names = [r.name for r in spec.observed]
    if OBSERVER in names:
        raise FieldError(f"a robot may not be called {OBSERVER!r} in a field run (the "
                         f"observing robot's topics are rt/{OBSERVER}/...)")
    for name, t in options.silent.items():
        if name not in names:
            raise FieldError(f"--silent {name}@{t}: no robot {name!r} (robots: "
                             f"{', '.join(names)})")
    if options.speed <= 0:
        raise FieldError(f"--speed must be > 0, got {options.speed}")
    if options.station not in STATIONS:
        raise FieldError(f"--station must be one of {', '.join(STATIONS)}, got {options.station!r}")
    if not 0 <= options.priority <= 99:
        raise FieldError(f"--priority must be in 0..99, got {options.priority}")
    if not 0 < options.window < 1:
        raise FieldError(f"the window must be a fraction of a sample in (0, 1), got "
                         f"{options.window}")


def run_team(spec_path: str | Path, options: FieldOptions, progress: bool = False,
             logs: Path | None = None) -> tuple[dict, object]:
    """Runs the networked team; returns results.json's object and the run's Log. The processes
    work in a temporary directory, removed on the way out; when the run fails, their logs are
    copied to `logs` first (if given)."""
    from ..runtime import build

    spec = load_spec(spec_path)
    check_options(spec, options)
    package = build(spec)
    work = Path(tempfile.mkdtemp(prefix="mrsgen-field-"))
    try:
        return _run(spec, spec_path, package, options, work, progress)
    except FieldError as err:
        where = ""
        if logs is not None:
            logs = Path(logs)
            logs.mkdir(parents=True, exist_ok=True)
            for log in work.glob("*.log"):
                shutil.copy(log, logs / log.name)
            where = f" (logs: {logs})"
        raise FieldError(str(err).replace(f" (logs: {work})", where)) from None
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _run(spec, spec_path, package, options: FieldOptions, work: Path, progress: bool):
    from .record import collect

    node = None
    if options.station == "c":
        from .node import NodeUnavailableError, build_node

        try:
            node = build_node(package.directory, spec.name)
        except NodeUnavailableError as err:
            raise FieldError(str(err)) from None
    config = field_config(spec, spec_path, package, options, work)
    config_path = work / "config.json"
    config_path.write_text(json.dumps(config, indent=1))
    me = [sys.executable, "-m", "mrsgen.field"]
    labels = [f"robot {r.name}" for r in spec.observed] + ["sensor", "station"]
    with Processes(work) as procs:
        for r in spec.observed:
            procs.start(f"robot {r.name}", [*me, "robot", str(config_path), r.name])
        procs.start("sensor", [*me, "sensor", str(config_path)])
        if node is None:
            procs.start("station", [*me, "station", str(config_path)])
        else:
            from .node import node_argv

            procs.start("station", node_argv(node, config, work / "station.record",
                                             spec.estimator.kind), ok=(0, 1))
        procs.wait_ready()
        start = time.monotonic() + START_MARGIN_S
        procs.start_clocks(start)
        bar = _progress(spec, progress)
        tick = None
        if bar is not None:
            def tick():
                bar.n = min(spec.duration, max(0.0, (time.monotonic() - start) * options.speed))
                bar.refresh()
        try:
            procs.wait_done(start + config["robot_end_s"] / options.speed + FINISH_GRACE_S,
                            tick)
        finally:
            if bar is not None:
                bar.close()
    parts = {label: json.loads((work / f"{label.replace(' ', '_')}.json").read_text())
             for label in labels if node is None or label != "station"}
    if node is not None:
        from .node import read_record

        try:
            parts["station"] = read_record(work / "station.record", spec)
        except (OSError, RuntimeError, ValueError) as err:
            raise FieldError(f"the station node: {err}; every process was stopped") from None
    return collect(spec, options, config, parts)


def run_field(spec_path: str | Path, options: FieldOptions, out: Path | None = None,
              progress: bool = False, bag: Path | None = None) -> tuple[dict, list[Path]]:
    """`mrsgen field`: runs the team, writes results.json and the plots in out (if given; the
    processes' logs go to out/logs when the run fails) and the run's rosbag2 in bag (if given:
    study.bag); returns results.json's object and the plots."""
    result, log = run_team(spec_path, options, progress,
                           logs=None if out is None else Path(out) / "logs")
    plots: list[Path] = []
    if out is not None:
        from ..study.plots import plot_run

        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps(result, indent=1) + "\n")
        plots = plot_run(log, out)
    if bag is not None:
        from ..study.bag import write_bag

        write_bag(log, bag)
    return result, plots


def _progress(spec, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=spec.duration, desc=f"field {spec.name}", unit="s",
                bar_format="{desc}: {n:.1f}/{total:.1f} s team time |{bar}|", leave=False)
