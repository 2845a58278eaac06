"""Durations as the benchmarks report them, and timing on one core."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def summary_ms(seconds: ArrayLike) -> dict[str, Any]:
    """median, avg, p99, p999 (99.9th percentile), max of durations in seconds, in ms: the tail
    is what misses a deadline, so it is reported beside the median."""
    a = np.asarray(seconds, dtype=float) * 1e3
    if a.size == 0:
        return {key: float("nan") for key in ("median", "avg", "p99", "p999", "max")}
    return {"median": float(np.median(a)), "avg": float(a.mean()),
            "p99": float(np.percentile(a, 99)), "p999": float(np.percentile(a, 99.9)),
            "max": float(a.max())}


@contextmanager
def one_core() -> Iterator[int | None]:
    """Pin this process to one CPU while timing (restored afterwards), where the OS allows."""
    if not hasattr(os, "sched_getaffinity"):
        yield None
        return
    before = os.sched_getaffinity(0)
    cpu = max(before)
    try:
        os.sched_setaffinity(0, {cpu})
        yield cpu
    finally:
        os.sched_setaffinity(0, before)
