"""The measured worst case a generated header quotes: `mrsgen bench SPEC --record` writes it
beside the spec (<spec>.bench.json, with the spec's hash); a package generated from that spec
quotes it while the spec is unchanged. The record also holds the package's footprint per target
(code and RAM, mrsgen.study.footprint), which the package's README states."""

from __future__ import annotations

import hashlib
import json
import platform
from pathlib import Path
from typing import Any

RECORD_SUFFIX = ".bench.json"


def spec_digest(spec_path: str | Path) -> str:
    """The spec file's SHA-256: a record is only trusted for the very spec it was made from."""
    return hashlib.sha256(Path(spec_path).read_bytes()).hexdigest()


def record_path(spec_path: str | Path) -> Path:
    """The bench record beside a spec (<stem>.bench.json), which its header quotes."""
    path = Path(spec_path)
    return path.with_name(path.stem + RECORD_SUFFIX)


def machine_name() -> str:
    """The CPU's model name (Linux), else the architecture."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.machine() or "unknown machine"


def bench_record(result: dict[str, Any], spec_path: str | Path, runs: int) -> dict[str, Any]:
    """The figures of a bench result that decide a robot's deadline."""
    mhe = result.get("mhe", {})
    return {
        "spec_sha256": spec_digest(spec_path),
        "command": f"mrsgen bench {Path(spec_path).name} --runs {runs} --record",
        "machine": machine_name(),
        "total_ms": {k: result["total_ms"][k] for k in ("median", "max")},
        "nmpc_feedback_ms": {k: result["nmpc"]["feedback_ms"][k] for k in ("median", "max")},
        "nmpc_step_ms": {k: result["nmpc"]["step_ms"][k] for k in ("median", "max")},
        "mhe_step_ms_max": max((r["step_ms"]["max"] for r in mhe.values()), default=None),
        "budget_ms": result["budget_ms"],
        "measured_flop_rate": result["budget"]["measured_flop_rate"],
        "quality": result["quality"],
        **({"footprint": result["footprint"]} if "footprint" in result else {}),
    }


def footprint_record(footprint: dict[str, Any], spec_path: str | Path) -> dict[str, Any]:
    """The record of spec_path with this footprint: its timing kept when the record is the
    spec's (`mrsgen bench SPEC --footprint --record` measures the footprint alone)."""
    record = fresh_record(spec_path) or {"spec_sha256": spec_digest(spec_path)}
    return {**record, "footprint": footprint}


def write_record(record: dict[str, Any], spec_path: str | Path) -> Path:
    """Writes the record beside the spec (what the header quotes next time); returns its path."""
    path = record_path(spec_path)
    path.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    return path


def fresh_record(spec_path: str | Path) -> dict[str, Any] | None:
    """The record beside spec_path when it was made from this very spec, else None."""
    if not Path(spec_path).is_file():
        return None
    try:
        record = json.loads(record_path(spec_path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return record if record.get("spec_sha256") == spec_digest(spec_path) else None


def recorded_footprint(spec_path: str | Path) -> dict[str, Any] | None:
    """{TARGET: {"code_bytes", "ram_bytes"}} of the spec's fresh record, if it has one."""
    record = fresh_record(spec_path)
    return record.get("footprint") if record else None


def measured_lines(spec_path: str | Path) -> tuple[str, ...]:
    """The header's lines on the measured time: the record's, or how to make one."""
    name = Path(spec_path).name
    if not Path(spec_path).is_file():
        return ("not measured: generated from a spec without a file.",)
    record = fresh_record(spec_path)
    if record is None or "total_ms" not in record:
        return (f"not measured for this spec yet: `mrsgen bench {name} --record` writes the "
                "figures that the next build quotes here.",)
    t, f, mhe = record["total_ms"], record["nmpc_feedback_ms"], record["mhe_step_ms_max"]
    lines = (
        f"`{record['command']}` on {record['machine']}, one core: a whole sample (every "
        f"estimator, the NMPC's preparation and feedback) median {t['median']:.3f} ms, "
        f"max {t['max']:.3f} ms;",
        f"the NMPC's feedback median {f['median']:.4f} ms, max {f['max']:.3f} ms"
        + (f"; a robot's MHE step at most {mhe:.4f} ms." if mhe is not None else "."),
    )
    if "budget_ms" not in record:
        return lines
    rate, q = record["measured_flop_rate"], record["quality"]
    return lines + (
        f"the budget {record['budget_ms']:.3g} ms: the worst sample took "
        f"{100 * t['max'] / record['budget_ms']:.1f} % of it; the QP's measured rate "
        + (f"{rate:.3g} flop/s;" if rate else "not measured (too few active-set changes);"),
        f"the same runs: worst steady tracking {q['worst_tracking_m']:.3f} m, "
        f"{q['capped_samples']} capped samples, {q['solver_failures']} solver failures.",
    )
