"""Where a study's independent runs execute: in this process, in local worker processes, or on
a Dask cluster (`scheduler`: its address). Every run is a pure function of its task, so the
results are the same wherever they ran; they come back in task order."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import TYPE_CHECKING, Any, cast

if TYPE_CHECKING:
    from tqdm import tqdm


def run_tasks(fn: Callable[[Any], Any], tasks: Sequence[Any], workers: int = 1,
              scheduler: str | None = None, bar: tqdm[Any] | None = None) -> list[Any]:
    """fn over tasks; `bar` (a tqdm) advances as each run ends."""
    if scheduler:
        return _on_cluster(fn, tasks, scheduler, bar)
    if workers <= 1 or len(tasks) <= 1:
        results: list[Any] = []
        for task in tasks:
            results.append(fn(task))
            _advance(bar)
        return results
    results = [None] * len(tasks)
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(fn, task): i for i, task in enumerate(tasks)}
        for done in as_completed(futures):
            results[futures[done]] = done.result()
            _advance(bar)
    return results


def _on_cluster(fn: Callable[[Any], Any], tasks: Sequence[Any], scheduler: str,
                bar: tqdm[Any] | None) -> list[Any]:
    """The runs as Dask futures on the cluster at `scheduler` (its workers must reach the
    package directory of the tasks, or build it from the spec)."""
    from distributed import Client
    from distributed import as_completed as completed

    with Client(scheduler) as client:
        futures = client.map(fn, list(tasks), pure=False)
        for _ in completed(futures):
            _advance(bar)
        return cast(list[Any], client.gather(futures))


def _advance(bar: tqdm[Any] | None) -> None:
    if bar is not None:
        bar.update()
