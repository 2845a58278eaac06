"""`mrsgen field`: a networked team on this machine. It builds the spec's package, starts a
process per observed robot, the sensor process and the station process (`python -m
mrsgen.field ...`) under one supervisor (field.supervisor: every process it starts has ended
when it returns, whatever happens), starts their clocks together, waits for the end, collects
what each recorded and writes results.json and the plots as `simulate` does."""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..spec import load_spec
from .supervisor import FieldError, Processes, child_file

if TYPE_CHECKING:
    from tqdm import tqdm

    from ..loop import Log
    from ..runtime.package import Package
    from ..spec import Spec

START_MARGIN_S = 0.3     # wall s between the start message and team time 0
FINISH_GRACE_S = 30.0    # wall s past the run's end before it is declared stuck
STATIONS = ("c", "python")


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
        """The options' link faults in the units field.link takes (s)."""
        return {"loss": self.loss, "delay_s": self.delay_ms / 1e3,
                "jitter_s": self.jitter_ms / 1e3}

    def domain_id(self) -> int:
        """The DDS domain: --domain, else ROS 2's ROS_DOMAIN_ID, else 0."""
        if self.domain is not None:
            return int(self.domain)
        return int(os.environ.get("ROS_DOMAIN_ID", "0") or 0)


def field_config(spec: Spec, spec_path: str | Path, package: Package, options: FieldOptions,
                 work_dir: Path) -> dict[str, Any]:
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


def check_options(spec: Spec, options: FieldOptions) -> None:
    """Refuses options that cannot make a run (one FieldError line) before any process starts."""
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
             logs: Path | None = None) -> tuple[dict[str, Any], Log]:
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


def _run(spec: Spec, spec_path: str | Path, package: Package, options: FieldOptions, work: Path,
         progress: bool) -> tuple[dict[str, Any], Log]:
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
            def tick() -> None:
                bar.n = min(spec.duration, max(0.0, (time.monotonic() - start) * options.speed))
                bar.refresh()
        try:
            procs.wait_done(start + config["robot_end_s"] / options.speed + FINISH_GRACE_S,
                            tick)
        finally:
            if bar is not None:
                bar.close()
    parts = {label: json.loads(child_file(work, label, ".json").read_text())
             for label in labels if node is None or label != "station"}
    if node is not None:
        from .node import read_record

        try:
            parts["station"] = read_record(work / "station.record", spec)
        except (OSError, RuntimeError, ValueError) as err:
            raise FieldError(f"the station node: {err}; every process was stopped") from None
    return collect(spec, options, config, parts)


def run_field(spec_path: str | Path, options: FieldOptions, out: Path | None = None,
              progress: bool = False, bag: Path | None = None) -> tuple[dict[str, Any], list[Path]]:
    """`mrsgen field`: runs the team, writes results.json and the plots in out (if given; the
    processes' logs go to out/logs when the run fails) and the run's rosbag2 in bag (if given:
    study.bag); returns results.json's object and the plots."""
    result, log = run_team(spec_path, options, progress,
                           logs=None if out is None else Path(out) / "logs")
    from ..study.closed_loop import write_run

    return result, write_run(result, log, None if out is None else Path(out), bag)


def _progress(spec: Spec, enabled: bool) -> tqdm[Any] | None:
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=spec.duration, desc=f"field {spec.name}", unit="s",
                bar_format="{desc}: {n:.1f}/{total:.1f} s team time |{bar}|", leave=False)
