"""Running a batch's tasks in chunks on :class:`~.executors.Workers`: one loop for every executor.

:func:`run` triages the items (``invalid``, ``skipped`` or a :class:`Task`), then
:func:`execute` submits the tasks in chunks (:func:`chunks`) to the workers' executor, keeps at
most ``workers.in_flight`` chunks running and yields each chunk's report entries as it finishes.
:func:`build_chunk` is the call a worker runs.
"""

from __future__ import annotations

import contextlib
import os
import signal
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future
from contextlib import AbstractContextManager

from ..errors import Interrupted
from ..results import BuildResult, Status
from .executors import Workers, local_workers
from .items import BatchItem, BuildOptions, Summary, Task
from .report import result
from .stopping import StopRequest
from .task import prepare_task, triage, write_prepared

POLL_SECONDS = 0.1
"""How often a batch that can be asked to stop looks at its :class:`~.stopping.StopRequest`."""

CLOCK_SLACK_NS = 100_000_000
"""How far a file's modification time may lag :func:`time.time_ns` (Linux stamps files from a
coarse clock, a few milliseconds behind): 0.1 s."""


def default_jobs() -> int:
    """The number of CPUs this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1


WorkersOpener = Callable[[int], AbstractContextManager[Workers]]
"""``opener(count)``: a context manager of :class:`Workers` for ``count`` tasks."""


def run(
    items: Sequence[BatchItem],
    *,
    jobs: int | None = None,
    overwrite: bool = False,
    fail_fast: bool = False,
    options: BuildOptions | None = None,
    on_result: Callable[[BuildResult], None] | None = None,
    workers: Workers | WorkersOpener | None = None,
    stop: StopRequest | None = None,
) -> tuple[list[BuildResult], Summary]:
    """Build every item that needs it and report on all of them.

    Parameters
    ----------
    items : sequence of BatchItem
        From :func:`plan`; their output folder must exist.
    jobs : int, optional
        Worker processes (default: :func:`default_jobs`); with 1 the joints are built in this
        process. Ignored when ``workers`` is given.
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
    workers : Workers or callable, optional
        Where to build (see :mod:`~.executors`): open :class:`Workers` (the caller closes them),
        or ``workers(count)`` giving a context manager of them for ``count`` tasks, entered
        only when there is something to build (e.g. ``lambda _: dask_workers(address,
        outdir)``). By default :func:`~.executors.local_workers` with ``min(jobs, count)``.
    stop : StopRequest, optional
        Once set (see :func:`~.stopping.stopping_on_signals`), no more joints are started and the
        running chunks are waited for; the joints not reported are counted as ``not_run`` and
        the summary records why (:attr:`Summary.interrupted`).

    Returns
    -------
    results : list of BuildResult
        One entry per joint that was looked at (see :func:`result`), sorted by name.
    summary : Summary

    Raises
    ------
    Interrupted
        On a :class:`KeyboardInterrupt` (Ctrl-C, a second stop signal, a stop whose grace period
        ran out): the running chunks are aborted, their temporary files removed, and
        :attr:`~tubejoin.errors.Interrupted.partial` holds ``(results, summary)`` of the joints
        that finished — also those of an aborted chunk whose files were all written
        (:func:`_written`).
    """
    started, started_ns = time.perf_counter(), time.time_ns()
    notify = on_result or (lambda _: None)
    results: list[BuildResult] = []
    tasks: list[Task] = []
    for item in items:
        triaged = triage(item, overwrite=overwrite, options=options)
        if isinstance(triaged, Task):
            tasks.append(triaged)
        else:
            results.append(triaged)
            notify(triaged)
    halted = fail_fast and any(entry.status.is_problem for entry in results)
    pending = [] if halted or (stop is not None and stop.is_set()) else tasks
    chosen: Workers | None = None
    try:
        if pending:
            with _opened(workers, jobs or default_jobs(), len(pending)) as chosen:
                entries = execute(pending, chosen, fail_fast, stop=stop)
                try:
                    for entry in entries:
                        results.append(entry)
                        notify(entry)
                except BaseException:
                    chosen.abort()  # before closing the workers, which waits for running chunks
                    raise
                finally:
                    entries.close()  # after aborting: no chunk is cancelled while it runs
    except KeyboardInterrupt as error:
        if chosen is not None:
            chosen.abort()  # interrupted while closing the workers
        _remove_partial_files(pending)
        reported = {entry.name for entry in results}
        for task in pending:
            if task.name not in reported and (entry := _written(task, started_ns)) is not None:
                results.append(entry)
                notify(entry)
        signum = getattr(error, "signum", signal.SIGINT)
        summary = _summary(items, results, started, signal.Signals(signum).name)
        raise Interrupted(signum, (results, summary)) from error
    return results, _summary(items, results, started, None if stop is None else stop.reason)


def _summary(
    items: Sequence[BatchItem],
    results: list[BuildResult],
    started: float,
    interrupted: str | None,
) -> Summary:
    """Sort ``results`` by name and count them; the items without a result are ``not_run``."""
    results.sort(key=lambda entry: entry.name)
    summary = Summary(
        joints=len(items), not_run=len(items) - len(results), interrupted=interrupted
    )
    for entry in results:
        summary.counts[entry.status] += 1
        if entry.status is Status.OK:
            summary.triangles += entry.counts["triangles"] or 0
    summary.seconds = time.perf_counter() - started
    return summary


def _written(task: Task, since_ns: int) -> BuildResult | None:
    """The ``ok`` entry of a task whose every output is on disk, written by this run (after
    ``since_ns``, a :func:`time.time_ns` value), although its chunk's report was lost.

    The joints of a chunk are written one by one but reported together, so an interrupted
    chunk (the grace period ran out, a second signal) leaves finished joints behind; a joint is
    only written once it passed its check. Its triangles are counted in the first mesh file
    written; its volume and genus went with the chunk (``None``). A joint with only some of its
    outputs written is not reported (a rerun writes the rest), nor, with ``overwrite``, one
    whose outputs are older than the run.
    """
    from ..exchange.load import MESH_SUFFIXES, load_mesh

    paths = [path for _, path in task.outputs if path not in task.kept]
    try:
        stamps = [os.stat(path).st_mtime_ns for path in paths]
    except OSError:
        return None
    # without overwrite these outputs were missing when the run began; with it, they must be
    # newer than its start (less a tick of the file system's coarse clock)
    if not paths or (task.overwrite and min(stamps) < since_ns - CLOCK_SLACK_NS):
        return None
    triangles = None
    meshes = [path for path in paths if os.path.splitext(path)[1].lower() in MESH_SUFFIXES]
    with contextlib.suppress(Exception):
        triangles = len(load_mesh(meshes[0])[1])
    names = ", ".join(os.path.basename(path) for path in paths)
    message = f"wrote {names} before the batch was interrupted (its report was lost)"
    return result(
        task, Status.OK, message, outputs=[p for _, p in task.outputs], triangles=triangles
    )


def _opened(
    workers: Workers | WorkersOpener | None, jobs: int, count: int
) -> AbstractContextManager[Workers]:
    if workers is None:
        return local_workers(min(jobs, count))
    if isinstance(workers, Workers):
        return contextlib.nullcontext(workers)
    return workers(count)


def execute(
    tasks: Sequence[Task],
    workers: Workers,
    fail_fast: bool = False,
    *,
    stop: StopRequest | None = None,
) -> Iterator[BuildResult]:
    """Report entries of ``tasks``, built in chunks on ``workers``, as the chunks finish.

    Chunks are submitted in order, at most ``workers.in_flight`` (or ``workers.capacity()``) at
    a time. Submitting stops
    after a problem with ``fail_fast``, or when a lost worker leaves the workers unable to take
    more; then the chunks already running are waited for and reported, and the rest of the tasks
    are not run (and not reported). A chunk whose worker was lost reports each of its joints as
    ``error``. Once ``stop`` is set no more chunks are submitted either (it is polled every
    :data:`POLL_SECONDS`). Closing the generator early cancels the chunks not yet started; an
    exception while it waits (a :class:`KeyboardInterrupt`) aborts the running ones.

    When a chunk was lost or ``workers.died()``, the temporary files left beside the outputs of
    the submitted tasks are removed once every chunk has finished (a retried joint is written
    again in full; a file that was renamed into place is whole).

    Parameters
    ----------
    tasks : sequence of Task
        The joints to build.
    workers : Workers
        Where the chunks run (:func:`in_process`, :func:`process_pool`, a Dask cluster).
    fail_fast : bool
        Submit no more chunks after the first problem.
    stop : StopRequest or None
        Set by a signal handler to stop submitting.
    """
    from concurrent.futures import FIRST_COMPLETED, wait

    queue = chunks(tasks, workers.parallel, workers.chunk_cap)
    running: dict[Future[list[BuildResult]], Sequence[Task]] = {}
    submitted: list[Sequence[Task]] = []
    stopping = lost = False
    poll = None if stop is None else POLL_SECONDS
    try:
        while True:
            stopping = stopping or (stop is not None and stop.is_set())
            limit = workers.in_flight if workers.capacity is None else workers.capacity()
            while not stopping and len(running) < limit:
                chunk = next(queue, None)
                if chunk is None:
                    break
                try:
                    running[workers.executor.submit(build_chunk, chunk, fail_fast)] = chunk
                    submitted.append(chunk)
                except Exception as error:
                    message, stopping = _loss(workers, error)
                    yield from (
                        result(task, Status.ERROR, f"not run: {message}") for task in chunk
                    )
            if not running:
                break
            done, _ = wait(running, timeout=poll, return_when=FIRST_COMPLETED)
            for future in sorted(done, key=lambda f: running[f][0].name):
                chunk = running.pop(future)
                try:
                    entries = future.result()
                except Exception as error:
                    message, broken = _loss(workers, error)
                    entries = [result(task, Status.ERROR, message) for task in chunk]
                    stopping, lost = stopping or broken, True
                for entry in entries:
                    stopping = stopping or (fail_fast and entry.status.is_problem)
                    yield entry
    except GeneratorExit:
        raise
    except BaseException:
        workers.abort()  # interrupted while waiting: stop the running chunks first
        raise
    finally:
        for future in running:
            future.cancel()
    if lost or workers.died():
        _remove_partial_files(task for chunk in submitted for task in chunk)


def _remove_partial_files(tasks: Iterable[Task]) -> None:
    """Remove the temporary files that workers which died left beside ``tasks``' outputs."""
    from ..exchange import partial_files

    for path in partial_files(path for task in tasks for _, path in task.outputs):
        with contextlib.suppress(FileNotFoundError):
            path.unlink()


def _loss(workers: Workers, error: Exception) -> tuple[str, bool]:
    """``workers.lost(error)``, re-raising ``error`` when it is not a lost worker."""
    loss = workers.lost(error)
    if loss is None:
        raise error
    return loss


def build_chunk(tasks: Sequence[Task], fail_fast: bool = False) -> list[BuildResult]:
    """:func:`~.task.build_task` for each of ``tasks`` in turn, in one call.

    A writer thread writes (and flushes to disk) each joint's files while the next joint is
    built: flushing releases the GIL, and on this workload it is a fifth of a joint's time.
    With ``fail_fast`` the chunk stops after its first joint that is ``invalid`` or ``failed``
    or hits an ``error`` while building; the rest of it is not run (and not reported).

    Parameters
    ----------
    tasks : sequence of Task
        The joints of the chunk, built in this order.
    fail_fast : bool
        Stop after the first joint that is not ``ok``.
    """
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as writer:
        pending = []
        for task in tasks:
            prepared = prepare_task(task)
            pending.append(writer.submit(write_prepared, prepared))
            if fail_fast and isinstance(prepared, BuildResult) and prepared.status.is_problem:
                break
        return [future.result() for future in pending]


def chunks(tasks: Sequence[Task], parallel: int, cap: int) -> Iterator[Sequence[Task]]:
    """Consecutive slices of ``tasks`` of ``max(1, min(cap, len(tasks) // (8 * parallel)))``:
    large enough that a call's overhead costs little next to its builds, small enough that every
    worker gets several.

    Parameters
    ----------
    tasks : sequence of Task
        Everything to build.
    parallel : int
        How many chunks run at once (the workers' capacity).
    cap : int
        The largest chunk (:data:`CHUNK_TASKS` for a local pool).
    """
    size = max(1, min(cap, len(tasks) // (8 * parallel)))
    for start in range(0, len(tasks), size):
        yield tasks[start : start + size]
