"""A batch's chunks on the workers of a Dask cluster (``--scheduler``; ``pip install
'tubejoin[dask]'``).

:func:`dask_workers` connects to a scheduler (``tcp://host:8786``) or starts a ``LocalCluster``
on this machine (``"local"``), checks that every worker can write into the batch's output folder
— the same folder this machine sees, so the folder must be on a file system they share — and
yields :class:`~.executors.Workers` around ``Client.get_executor()``: the loop of
:func:`~.execute.execute` then runs unchanged. Planning stays here; tasks (specs and output
paths) go out, and only report rows come back. Workers write the files.

A worker that dies while building a chunk makes Dask run the chunk again elsewhere; its joints
written before the death are found existing and kept (writes are atomic), so each joint is
reported once, by the run that finished. A chunk whose workers died too often
(``KilledWorker``) reports its joints as ``error``. An interrupted batch cancels its chunks on
the scheduler; a chunk already running on a worker runs to its end there, and its result is
dropped (its files are whole or absent).
"""

from __future__ import annotations

import contextlib
import os
import uuid
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from ..errors import TubejoinError
from .executors import Loss, Workers

LOCAL = "local"
"""The ``--scheduler`` value that starts a ``LocalCluster`` sized to this machine."""

CLUSTER_CHUNK = 50
"""Most joints in one Dask task. An empty task costs 1-5 ms of scheduling (4.5 ms measured on a
loaded 2-core machine, ``benchmarks/cluster.py``) and a 64×32 joint 10-40 ms, so one joint a
task loses a third of the time there; 50 makes a task 0.5-2 s (overhead below 1 %, a few
hundred tasks a second even for hundreds of workers) while the idle tail at the end of a batch
and the work redone after a worker dies stay at about one chunk per worker."""

RECOUNT_SECONDS = 2.0
"""How often the batch asks the scheduler how many worker threads there are."""

WORKER_WAIT = 60.0
"""Seconds to wait for a first worker to connect to a scheduler that has none."""


class ClusterUnavailable(TubejoinError, ImportError):
    """Dask is not installed (exit code 2: the option cannot be used as installed)."""

    exit_code = 2
    message = "--scheduler needs Dask: pip install 'tubejoin[dask]'"

    def __init__(self) -> None:
        super().__init__(self.message)


class ClusterError(TubejoinError):
    """The cluster cannot run this batch: no scheduler, no workers, or an output folder that a
    worker cannot see (exit code 2: nothing was built)."""

    exit_code = 2


def require_distributed() -> Any:
    """The ``distributed`` module.

    Raises
    ------
    ClusterUnavailable
        When it is not installed.
    """
    try:
        import distributed
    except ImportError:
        raise ClusterUnavailable() from None
    return distributed


@contextlib.contextmanager
def dask_workers(
    scheduler: str,
    outdir: str | os.PathLike[str],
    *,
    jobs: int | None = None,
    wait: float = WORKER_WAIT,
) -> Iterator[Workers]:
    """The workers of a Dask cluster, checked and warmed up, for :func:`~.execute.run`.

    Parameters
    ----------
    scheduler : str
        A scheduler's address (``tcp://host:8786``), or ``"local"`` for a ``LocalCluster`` of
        ``jobs`` single-threaded worker processes on 127.0.0.1.
    outdir : path-like
        The batch's output folder; it must exist, and the tasks' output paths must be
        absolute (workers run in other folders).
    jobs : int, optional
        Workers of a local cluster (default: the CPUs of this process); only with ``"local"``.
    wait : float
        Seconds to wait for a first worker when the scheduler has none.

    Raises
    ------
    ClusterUnavailable
        Without ``distributed``.
    ClusterError
        When the scheduler cannot be reached, no worker connects within ``wait`` seconds, or
        a worker cannot run tubejoin or write into ``outdir``.
    """
    distributed = require_distributed()
    with _client(distributed, scheduler, jobs, wait) as client:
        before = _check_workers(client, Path(outdir))
        threads = max(1, sum(client.nthreads().values()))
        executor = client.get_executor(pure=False)
        yield Workers(
            executor,
            parallel=threads,
            in_flight=2 * threads,
            chunk_cap=CLUSTER_CHUNK,
            capacity=_capacity(client, 2 * threads),
            lost=_lost,
            died=lambda: _died(client, before),
            abort=lambda: executor.shutdown(wait=False),  # cancels every chunk it was given
        )


def _capacity(client: Any, start: int) -> Callable[[], int]:
    """Two chunks in flight per worker thread connected now, asked of the scheduler at most
    every :data:`RECOUNT_SECONDS`: workers that join later get work too."""
    import time

    counted = [time.monotonic(), start]

    def capacity() -> int:
        now = time.monotonic()
        if now - counted[0] >= RECOUNT_SECONDS:
            counted[:] = [now, max(2, 2 * sum(client.nthreads().values()))]
        return counted[1]

    return capacity


@contextlib.contextmanager
def _client(distributed: Any, scheduler: str, jobs: int | None, wait: float) -> Iterator[Any]:
    import logging

    if scheduler == LOCAL:
        from .execute import default_jobs

        try:
            cluster = distributed.LocalCluster(
                n_workers=jobs or default_jobs(),
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=":0",  # any free port: 8787 may be taken
                silence_logs=logging.ERROR,
            )
        except (OSError, RuntimeError) as error:
            raise ClusterError(f"cannot start a local Dask cluster: {error}") from None
        # the quiet stack is left last, once the client and the cluster have closed
        with contextlib.ExitStack() as quiet, cluster, distributed.Client(cluster) as client:
            try:
                yield client
            finally:
                with contextlib.suppress(Exception):
                    client.run(silence_shutdown_logs)
                quiet.enter_context(_quiet_logs())
        return
    if jobs is not None:
        raise ClusterError(f"-j/--jobs sets the workers of --scheduler {LOCAL} only")
    try:
        client = distributed.Client(scheduler)
    except (OSError, distributed.TimeoutError, ValueError, TypeError) as error:
        raise ClusterError(f"cannot reach the Dask scheduler at {scheduler}: {error}") from None
    with client:
        try:
            if not client.nthreads():
                client.wait_for_workers(1, timeout=wait)
        except (OSError, distributed.TimeoutError) as error:
            message = f"no Dask worker connected to {scheduler} within {wait:g} s"
            raise ClusterError(message) from error
        yield client


SHUTDOWN_LOGGERS = ("distributed", "tornado", "asyncio")
"""Loggers that a closing local cluster writes to: the scheduler's, nannies' and workers' (e.g. a
worker's heartbeat meeting the closed scheduler, ``CommClosedError`` with its traceback, once in
a few runs), tornado's callbacks and asyncio's tasks."""


def silence_shutdown_logs() -> None:
    """On a worker of a local cluster about to be closed: log nothing more (its stderr is the
    batch's; the process ends with the cluster)."""
    import logging

    for name in SHUTDOWN_LOGGERS:
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)


@contextlib.contextmanager
def _quiet_logs() -> Iterator[None]:
    """:data:`SHUTDOWN_LOGGERS` of this process silenced for the block, their levels restored
    after it."""
    import logging

    loggers = [logging.getLogger(name) for name in SHUTDOWN_LOGGERS]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels, strict=True):
            logger.setLevel(level)


def _check_workers(client: Any, outdir: Path) -> dict[str, int]:
    """Have every worker stat ``outdir`` and a marker file written into it from here.

    Returns
    -------
    dict
        Each worker's address → its process id (to notice workers that die later).

    Raises
    ------
    ClusterError
        Naming the first worker that cannot run tubejoin, sees no such folder, sees another
        folder by that name, cannot write into it, or runs another version of tubejoin.
    """
    from .._version import __version__

    marker = outdir / f".tubejoin-probe-{uuid.uuid4().hex}"
    marker.touch(exist_ok=False)
    try:
        replies = client.run(probe_folder, os.fspath(outdir), marker.name, on_error="return")
    finally:
        marker.unlink()
    pids = {}
    for address, reply in sorted(replies.items()):
        if isinstance(reply, BaseException):
            raise ClusterError(
                f"worker {address} cannot run tubejoin ({type(reply).__name__}: {reply}); "
                f"install tubejoin {__version__} on every worker"
            )
        where = f"worker {address} (host {reply['host']})"
        if reply["problem"]:
            raise ClusterError(
                f"output folder {outdir} {reply['problem']} on {where}; --scheduler needs an "
                "output folder that every worker sees at the same path (a shared file system)"
            )
        if reply["version"] != __version__:
            raise ClusterError(
                f"{where} runs tubejoin {reply['version']}, this machine {__version__}; "
                "install the same version everywhere"
            )
        pids[address] = reply["pid"]
    return pids


def probe_folder(outdir: str, marker: str) -> dict[str, Any]:
    """On a worker: whether ``outdir`` is there, writable and holds ``marker``; the worker's
    host, process id and tubejoin version. Imports the heavy modules for the builds to come.

    Returns
    -------
    dict
        ``host, pid, version, problem`` with ``problem`` ``""`` when the folder is usable, else
        what is wrong (``"does not exist"``, ``"is another folder"``, ``"is not writable"``).
    """
    import socket

    from .._version import __version__
    from .task import _warm_up

    _warm_up()
    if not os.path.isdir(outdir):
        problem = "does not exist"
    elif not os.path.exists(os.path.join(outdir, marker)):
        problem = "is another folder (a file written there from this machine is missing)"
    elif not os.access(outdir, os.W_OK | os.X_OK):
        problem = "is not writable"
    else:
        problem = ""
    host = socket.gethostname()
    return {"host": host, "pid": os.getpid(), "version": __version__, "problem": problem}


def _lost(error: BaseException) -> Loss | None:
    from concurrent.futures import CancelledError

    from distributed import KilledWorker

    if isinstance(error, KilledWorker):
        return "the Dask workers running it died too often (KilledWorker)", False
    if isinstance(error, CancelledError):
        return "cancelled by the Dask scheduler", True
    return None


def _died(client: Any, before: Mapping[str, int]) -> bool:
    """Whether a worker that was there at the start has gone or is another process now."""
    try:
        now: dict[str, Any] = client.run(os.getpid, on_error="return")
    except OSError:  # the scheduler is gone: assume the worst
        return True
    return any(now.get(address) != pid for address, pid in before.items())
