"""Where a batch's chunks of joints run: a :class:`concurrent.futures.Executor` and how to feed it.

:func:`~.execute.run` knows one interface, :class:`Workers`: an ``Executor`` that runs
``build_chunk(chunk, fail_fast)`` calls, how many of them it runs at once, how many to keep in
flight, the largest chunk, and which exceptions of a call mean that its worker was lost. Each
way of running a batch is one function opening a :class:`Workers`:

``in_process()``
    Each chunk runs in the calling process as it is submitted (``-j 1``).
``process_pool(jobs)``
    ``jobs`` worker processes (:class:`~concurrent.futures.ProcessPoolExecutor`), forked from a
    fork server that imported the heavy modules once.
``dask_workers(scheduler, outdir)``
    The workers of a Dask cluster (:mod:`~.cluster`, ``tubejoin[dask]``).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from typing import Any

CHUNK_TASKS = 16
"""Most joints sent to a local worker process in one call; fewer when there are few per
worker."""

Loss = tuple[str, bool]
"""Why a chunk's joints were not built: the message for each of them, and whether the workers
can take no more chunks (the batch stops submitting)."""


def _nothing_lost(error: BaseException) -> Loss | None:
    return None


def _none_died() -> bool:
    return False


@dataclass(frozen=True)
class Workers:
    """An executor for a batch's chunks, and how :func:`~.execute.run` feeds it.

    Attributes
    ----------
    executor : Executor
        Runs ``build_chunk(chunk, fail_fast)`` calls and returns their futures.
    parallel : int
        How many chunks it runs at the same time (processes, worker threads); chunks are sized
        so that each of them gets several.
    in_flight : int
        Most chunks submitted and not yet finished: bounds memory, and how much work is already
        started when the batch stops submitting (``--fail-fast``, a lost worker).
    chunk_cap : int
        Most joints in one chunk.
    capacity : callable, optional
        ``capacity()``, when given, replaces ``in_flight`` and is asked again as chunks finish:
        for workers that come and go (a cluster that grows while the batch runs).
    lost : callable
        ``lost(error)`` for an exception raised by ``submit`` or a future's ``result``: a
        :data:`Loss` when it means the chunk's worker was lost, ``None`` for any other error
        (which propagates).
    died : callable
        ``died()`` after the last chunk: whether a worker process ended while the batch ran,
        even one whose chunks were retried elsewhere; its temporary files are then removed.
    abort : callable
        ``abort()`` stops the chunks that are running, at once, and returns when they have
        stopped (the batch was interrupted; their joints are not run). Temporary files they
        leave are removed by the caller. The default does nothing: an in-process chunk is
        stopped by the exception that interrupts it.
    """

    executor: Executor
    parallel: int = 1
    in_flight: int = 1
    chunk_cap: int = CHUNK_TASKS
    capacity: Callable[[], int] | None = None
    lost: Callable[[BaseException], Loss | None] = _nothing_lost
    died: Callable[[], bool] = _none_died
    abort: Callable[[], None] = lambda: None


class InProcessExecutor(Executor):
    """Runs each submitted call at once, in the calling thread; its future is done on return.

    Exceptions (``Exception``) are kept in the future, as a pool would; ``KeyboardInterrupt``
    and other ``BaseException`` propagate from ``submit``.
    """

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        """Call ``fn(*args, **kwargs)`` now and return its finished future.

        Parameters
        ----------
        fn : callable
            The call to run.
        *args, **kwargs
            Its arguments.

        Returns
        -------
        concurrent.futures.Future
            Done: its result, or the ``Exception`` the call raised.
        """
        future: Future[Any] = Future()
        future.set_running_or_notify_cancel()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as error:
            future.set_exception(error)
        return future


@contextlib.contextmanager
def in_process() -> Iterator[Workers]:
    """Chunks built one at a time in this process (the writer thread of each chunk aside)."""
    yield Workers(InProcessExecutor())


def _pool_lost(error: BaseException) -> Loss | None:
    from concurrent.futures.process import BrokenProcessPool

    if isinstance(error, BrokenProcessPool):
        return "a worker process ended abruptly", True
    return None


def _context() -> Any:
    """The way worker processes start: forked from a fork server that imported
    :data:`~.task.WORKER_MODULES` once (a worker is ready in milliseconds, and N workers cost one
    import, not N), else (no fork server on this platform) spawned, each importing them."""
    import multiprocessing

    from .task import WORKER_MODULES

    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(list(WORKER_MODULES))
    return context


@contextlib.contextmanager
def process_pool(jobs: int, *, start: bool = False) -> Iterator[Workers]:
    """``jobs`` worker processes, at most ``2 * jobs`` chunks in flight. A process that dies
    breaks the pool: its chunk's joints are ``error`` and no more chunks are submitted.

    Parameters
    ----------
    jobs : int
        The number of worker processes.
    start : bool
        Start importing what the workers need at once, not at the first chunk, so that it
        happens while the caller goes on (plans the batch): the fork server (which forks the
        workers at the first chunk), or where there is none the spawned workers themselves
        (which are ended rather than waited for when no chunk was submitted).
    """
    from concurrent.futures import ProcessPoolExecutor

    context = _context()
    forked = context.get_start_method() == "forkserver"
    if start and forked:
        from multiprocessing import forkserver

        forkserver.ensure_running()
    with ProcessPoolExecutor(jobs, mp_context=context, initializer=_start_worker) as pool:
        spawned = start and not forked
        for _ in range(jobs if spawned else 0):  # each call spawns a worker while none is idle
            pool.submit(int)
        try:
            yield Workers(
                pool,
                parallel=jobs,
                in_flight=2 * jobs,
                lost=_pool_lost,
                abort=lambda: _kill_workers(pool),
            )
        finally:
            # the pool numbers its calls (private; when it is missing, close as usual)
            if spawned and getattr(pool, "_queue_count", jobs + 1) <= jobs:
                _kill_workers(pool)


def _start_worker() -> None:
    """A pool worker leaves SIGINT and SIGTERM to the main process, which decides when to stop
    (a terminal's Ctrl-C and systemd signal every process of the group), then imports the heavy
    modules once."""
    import signal

    from .task import _warm_up

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    _warm_up()


def _kill_workers(pool: Any) -> None:
    """SIGKILL every worker process of ``pool`` (they ignore SIGTERM) and wait until they have
    ended and the pool has failed their chunks' futures, so that no file is written after this
    returns and no future is left for a later ``cancel()`` to race with."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for process in processes:
        with contextlib.suppress(Exception):
            process.kill()
    for process in processes:
        with contextlib.suppress(Exception):
            process.join(5.0)
    manager = getattr(pool, "_executor_manager_thread", None)
    if manager is not None:
        manager.join(5.0)


def local_workers(jobs: int) -> contextlib.AbstractContextManager[Workers]:
    """:func:`process_pool` for more than one job, else :func:`in_process`.

    Parameters
    ----------
    jobs : int
        The number of worker processes (1: this process).
    """
    return process_pool(jobs) if jobs > 1 else in_process()
