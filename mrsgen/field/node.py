"""The C station node in a field run (`mrsgen field --station c`, the default): the package's
`<name>_node` (node/node.c: the station on DDS with ROS 2's topics, Cyclone DDS's C library),
built by the package's own CMake, started with the handshake the Python processes use, and its
record (`--record`: a JSON line a sample) read back into what the Python station process
records, so that results.json is the same either way."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..loop import COUNTS
from ..model import team_layout, team_models

if TYPE_CHECKING:
    from ..spec import Spec

INSTALL = "apt-get install cyclonedds-dev cyclonedds-tools"
BUILD_DIR = "build-node"


class NodeUnavailableError(RuntimeError):
    """The node cannot be built here (no Cyclone DDS C library, idlc or cmake): the line says
    what to install."""


def build_node(package_dir: Path, name: str) -> Path:
    """The package's `<name>_node`, built by its CMake in package_dir/build-node (again only
    when a source changed: CMake's own dependency check)."""
    package_dir = Path(package_dir)
    if shutil.which("cmake") is None:
        raise NodeUnavailableError(f"{name}_node needs cmake and Cyclone DDS's C library "
                              f"(apt-get install cmake cyclonedds-dev cyclonedds-tools)")
    build = package_dir / BUILD_DIR
    binary = build / f"{name}_node"
    configure = subprocess.run(
        ["cmake", "-S", str(package_dir), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
         f"-D{name.upper()}_BUILD_EXAMPLE=OFF", f"-D{name.upper()}_INSTALL=OFF",
         f"-D{name.upper()}_BUILD_NODE=ON"], capture_output=True, text=True)
    if configure.returncode != 0:
        raise RuntimeError(f"{name}_node: cmake failed: {_tail(configure)}")
    if "_node not built" in configure.stdout:
        raise NodeUnavailableError(f"{name}_node needs Eclipse Cyclone DDS's C library and idlc "
                              f"({INSTALL}); or run the Python station: --station python")
    made = subprocess.run(["cmake", "--build", str(build), "--target", f"{name}_node", "-j2"],
                          capture_output=True, text=True)
    if made.returncode != 0 or not binary.exists():
        raise RuntimeError(f"{name}_node: the build failed: {_tail(made)}")
    return binary


def _tail(result: subprocess.CompletedProcess[str]) -> str:
    lines = [ln for ln in (result.stdout + result.stderr).splitlines() if ln.strip()]
    return " | ".join(lines[-3:])[:500]


def node_argv(binary: Path, config: dict[str, Any], record: Path, estimator: str) -> list[str]:
    """The node's command line in a field run (the config run.py gives every process)."""
    return [str(binary), f"--{estimator}", "--handshake", "--domain", str(config["domain"]),
            "--speed", repr(float(config["speed"])),
            "--window", repr(config["window_s"] / config["dt"]),
            "--lost-after", str(int(config["timeout_samples"])),
            "--steps", str(int(config["steps"])), "--end", repr(float(config["station_end_s"])),
            "--priority", str(int(config.get("priority", 0))),
            "--record", str(record)]


def read_record(path: Path, spec: Spec) -> dict[str, Any]:
    """The node's record as the Python station process's result (mrsgen.field.station)."""
    models = team_models(spec)
    names = [m.name for m in models]
    layout = team_layout(models)
    M, nx, nu, ny = len(models), layout.nx, layout.nu_max, layout.ny_max
    steps = spec.steps
    lines = [json.loads(ln) for ln in Path(path).read_text().splitlines() if ln.strip()]
    samples = [ln for ln in lines if "k" in ln]
    end = next((ln for ln in lines if ln.get("end")), None)
    if end is None or len(samples) != steps + 1:
        raise RuntimeError(f"the station node's record is incomplete ({len(samples)} of "
                           f"{steps + 1} samples{', no end' if end is None else ''})")
    def stack(key: str, shape: tuple[int, ...], rows: list[dict[str, Any]] = samples
              ) -> np.ndarray:
        return np.array([s[key] for s in rows], dtype=float).reshape((len(rows), *shape))

    stepped = samples[:steps]
    sources = [f"{n}/{kind}" for n in names for kind in ("odom", "range_bearing")]
    sources.append("observer/odom")
    ages: list[list[float]] = [[] for _ in sources]
    for s in samples:
        for src, age, _late in s["arrivals"]:
            ages[src].append(age)
    times = stack("times", (3,), stepped)
    result = {
        "x_est": stack("x", (M, nx)).tolist(), "P_est": stack("P", (M, nx, nx)).tolist(),
        "u": stack("u", (M, nu), stepped).tolist(), "y": stack("y", (M, ny)).tolist(),
        "plans": stack("plan", (spec.controller.horizon + 1, M * nx), stepped).tolist(),
        "estimator_status": [s["estimator_status"] for s in samples],
        "controller_status": [s["control_status"] for s in stepped],
        "timing_s": {"feedback": times[:, 0].tolist(), "preparation": times[:, 1].tolist(),
                     "total": times[:, 2].tolist(),
                     "estimator": [s["estimator_times"] for s in stepped]},
        "started_s": [s["when"][0] for s in samples], "sent_s": [s["when"][1] for s in samples],
        "finished_s": [s["when"][2] for s in samples],
        "published_s": [s["when"][3] for s in samples],
        "y_valid": [[bool(v) for v in s["y_valid"]] for s in samples],
        "odometry_valid": [[bool(v) for v in s["odometry_valid"]] for s in samples],
        "deadline_misses": end["deadline_misses"],
        **{key: end[key] for key in COUNTS},
        **{key: dict(zip(names, end[key], strict=True)) for key in ("gated", "held",
                                                                     "reacquired",
                                                                     "still_samples")},
        "lost_events": [_event(ln) for ln in lines if "event" in ln],
        "links": {**{f"{n}/cmd_vel": {"sent": c} for n, c in zip(names, end["sent_commands"],
                                                                   strict=True)},
                  **{name: {"received": end["received"][j], "late": end["late"][j],
                            "ages_s": ages[j]} for j, name in enumerate(sources)}},
    }
    return result


def _event(line: dict[str, Any]) -> dict[str, Any]:
    if line["event"] == "lost":
        return {"robot": line["robot"], "lost_at_s": line["lost_at_s"],
                "last_heard_s": line["last_heard_s"], "last_known": line["last_known"]}
    return {"robot": line["robot"], "found_at_s": line["found_at_s"]}
