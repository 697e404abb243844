"""Running a batch's tasks: in this process or a pool of worker processes, in chunks."""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from .items import PROBLEMS, BatchItem, BuildOptions, Summary, Task
from .report import result
from .task import _warm_up, prepare_task, triage, write_prepared


def default_jobs() -> int:
    """The number of CPUs this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1


def run(
    items: Sequence[BatchItem],
    *,
    jobs: int | None = None,
    overwrite: bool = False,
    fail_fast: bool = False,
    options: BuildOptions | None = None,
    on_result: Callable[[dict[str, Any]], None] | None = None,
) -> tuple[list[dict[str, Any]], Summary]:
    """Build every item that needs it and report on all of them.

    Parameters
    ----------
    items : sequence of BatchItem
        From :func:`plan`; their output folder must exist.
    jobs : int, optional
        Worker processes (default: :func:`default_jobs`); with 1 the joints are built in this
        process.
    overwrite : bool
        Rebuild and replace outputs that exist; otherwise a joint whose outputs all exist is
        ``skipped`` and one with some of them is built and only the missing ones written.
    fail_fast : bool
        After the first ``invalid``, ``failed`` or ``error`` joint, start no more builds; the
        joints not started are left out of the results and counted as ``not_run``. An invalid
        spec found while planning stops the batch before any build.
    options : BuildOptions, optional
        The vertex cap and the self-intersection switch for every joint.
    on_result : callable, optional
        Called with each result as it arrives (for a progress bar).

    Returns
    -------
    results : list of dict
        One entry per joint that was looked at (see :func:`result`), sorted by name.
    summary : Summary
    """
    started = time.perf_counter()
    notify = on_result or (lambda _: None)
    results: list[dict[str, Any]] = []
    tasks: list[Task] = []
    for item in items:
        triaged = triage(item, overwrite=overwrite, options=options)
        if isinstance(triaged, Task):
            tasks.append(triaged)
        else:
            results.append(triaged)
            notify(triaged)
    stop = fail_fast and any(entry["status"] in PROBLEMS for entry in results)
    pending = [] if stop else tasks
    jobs = min(jobs or default_jobs(), len(pending)) or 1
    for entry in _execute(pending, jobs, fail_fast):
        results.append(entry)
        notify(entry)
    results.sort(key=lambda entry: entry["name"])
    summary = Summary(joints=len(items), not_run=len(items) - len(results))
    for entry in results:
        summary.counts[entry["status"]] += 1
        if entry["status"] == "ok":
            summary.triangles += entry["triangles"]
    summary.seconds = time.perf_counter() - started
    return results, summary


def _execute(tasks: Sequence[Task], jobs: int, fail_fast: bool) -> Iterator[dict[str, Any]]:
    if jobs > 1:
        yield from _execute_pool(tasks, jobs, fail_fast)
        return
    for chunk in _chunks(tasks, 1):
        entries = build_chunk(chunk, fail_fast)
        yield from entries
        if fail_fast and any(entry["status"] in PROBLEMS for entry in entries):
            return


def build_chunk(tasks: Sequence[Task], fail_fast: bool = False) -> list[dict[str, Any]]:
    """:func:`build_task` for each of ``tasks`` in turn, in one call.

    A writer thread writes (and flushes to disk) each joint's files while the next joint is
    built: flushing releases the GIL, and on this workload it is a fifth of a joint's time.
    With ``fail_fast`` the chunk stops after its first joint that is ``invalid`` or ``failed``
    or hits an ``error`` while building; the rest of it is not run (and not reported).
    """
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as writer:
        pending = []
        for task in tasks:
            prepared = prepare_task(task)
            pending.append(writer.submit(write_prepared, prepared))
            if fail_fast and isinstance(prepared, dict) and prepared["status"] in PROBLEMS:
                break
        return [future.result() for future in pending]


CHUNK_TASKS = 16
"""Most joints sent to a worker in one call; fewer when there are few per worker."""


def _chunks(tasks: Sequence[Task], jobs: int) -> Iterator[Sequence[Task]]:
    """Consecutive slices of ``tasks``: large enough that inter-process calls cost little next
    to the builds, small enough that every worker gets several."""
    size = max(1, min(CHUNK_TASKS, len(tasks) // (8 * jobs)))
    for start in range(0, len(tasks), size):
        yield tasks[start : start + size]


def _execute_pool(tasks: Sequence[Task], jobs: int, fail_fast: bool) -> Iterator[dict[str, Any]]:
    """Run tasks in ``jobs`` spawned processes, in chunks, at most ``2 * jobs`` chunks in flight.

    Chunks are submitted in order, so a stop (``fail_fast``, or a worker process that died and
    broke the pool) leaves a suffix of the tasks not run, apart from the rest of the chunks that
    were running.
    """
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    queue = _chunks(tasks, jobs)
    running: dict[Any, Sequence[Task]] = {}
    stopping = False
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(jobs, mp_context=context, initializer=_warm_up) as pool:
        try:
            while True:
                while not stopping and len(running) < 2 * jobs:
                    chunk = next(queue, None)
                    if chunk is None:
                        break
                    try:
                        running[pool.submit(build_chunk, chunk, fail_fast)] = chunk
                    except BrokenProcessPool:
                        for task in chunk:
                            yield result(task, "error", "not run: a worker process ended abruptly")
                        stopping = True
                if not running:
                    return
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in sorted(done, key=lambda f: running[f][0].name):
                    chunk = running.pop(future)
                    try:
                        entries = future.result()
                    except BrokenProcessPool:
                        entries = [
                            result(task, "error", "a worker process ended abruptly")
                            for task in chunk
                        ]
                        stopping = True
                    for entry in entries:
                        stopping = stopping or (fail_fast and entry["status"] in PROBLEMS)
                        yield entry
        finally:
            for future in running:
                future.cancel()
